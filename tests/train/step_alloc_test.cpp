// A steady-state training step calls the heap zero times (docs/memory.md "Allocation-free steady
// state"): inside a core::RecyclingScope the first step fills the recycled free lists, and the
// second step -- zero_grad, train-mode forward with dropout, Gumbel noise and per-sample
// clustering, backward, clipping, Adam -- finds every block it needs there. Heap calls (malloc
// family and operator new/delete, on every thread) are counted by support/heap_calls.hpp. Also:
// recycling changes no number (blocks are reused, never read before they are written), and the
// fused ops give the composite path's numbers over whole steps.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <vector>

#include "autodiff/var.hpp"
#include "core/recycler.hpp"
#include "core/rng.hpp"
#include "core/thread_pool.hpp"
#include "model/reschunk.hpp"
#include "nn/optim.hpp"
#include "support/heap_calls.hpp"
#include "train/trainer.hpp"

namespace rc::train {
namespace {

model::Config small_model() {
  model::Config c;
  c.num_joints = 4, c.t_in = c.t_out = 8, c.hidden = 6, c.encoder_hidden = 5, c.encoder_mlp_hidden = 4;
  c.n_chunks = 3;  // dropout stays on (0.3 in the encoder and the GCN): its masks are part of the step
  return c;
}

core::Tensor ramp(int64_t B, int64_t K, int64_t T, uint64_t seed) {
  core::Rng rng(seed);
  core::Tensor t({B, K, T});
  for (int64_t i = 0; i < t.numel(); ++i) t[i] = rng.uniform() - 0.5f;
  return t;
}

struct StepRun {
  std::vector<long> heap_calls;  // per step
  std::vector<float> losses;
  std::vector<float> params;     // every parameter after the last step, concatenated
};

// `steps` training steps of the small model as `reschunk bench train` runs them.
StepRun run_steps(int steps, bool recycle, int threads, nn::LayerPath path) {
  core::ScopedThreads scoped(threads);
  const model::Config cfg = small_model();
  model::ResChunk m(cfg, 11);
  m.set_layer_path(path);
  std::vector<ad::Var> params;
  for (auto& [name, p] : m.named_parameters()) params.push_back(p);
  nn::Adam adam(params);
  const int64_t B = 5;
  const core::Tensor x = ramp(B, cfg.nodes(), cfg.t_in, 1), y = ramp(B, cfg.nodes(), cfg.t_out, 2);
  core::Rng rng(4);
  StepRun r;
  std::optional<core::RecyclingScope> scope;
  if (recycle) scope.emplace();
  for (int s = 0; s < steps; ++s) {
    testing::start_heap_count();
    float loss = 0.0f;
    {
      adam.zero_grad();
      model::ResChunk::Output o = m.forward(x, &y, true, rng);
      ad::backward(o.loss);
      nn::clip_grad_value(params, 0.25f);
      adam.step();
      loss = o.loss.value()[0];
    }
    r.heap_calls.push_back(testing::stop_heap_count());
    r.losses.push_back(loss);
  }
  for (const ad::Var& p : params) r.params.insert(r.params.end(), p.value().data(), p.value().data() + p.numel());
  return r;
}

TEST(StepAllocations, SecondModelStepMakesNoHeapCall) {
#if defined(RC_SANITIZED)
  GTEST_SKIP() << "the sanitizer runtime owns malloc and operator new; counted in the plain builds";
#else
  for (int threads : {1, 3})
    for (nn::LayerPath path : {nn::LayerPath::Fused, nn::LayerPath::Composite}) {
      const StepRun r = run_steps(3, /*recycle=*/true, threads, path);
      const char* name = path == nn::LayerPath::Fused ? "fused" : "composite";
      EXPECT_GT(r.heap_calls[0], 100) << "the first step must be counted (it fills the lists)";
      EXPECT_EQ(r.heap_calls[1], 0) << "second step, " << name << ", " << threads << " threads";
      EXPECT_EQ(r.heap_calls[2], 0) << "third step, " << name << ", " << threads << " threads";
    }
#endif
}

TEST(StepAllocations, WithoutRecyclingEveryStepCallsTheHeap) {
#if defined(RC_SANITIZED)
  GTEST_SKIP() << "the sanitizer runtime owns malloc and operator new; counted in the plain builds";
#else
  const StepRun r = run_steps(2, /*recycle=*/false, 1, nn::LayerPath::Fused);
  EXPECT_GT(r.heap_calls[1], 100);  // the counter sees what the recycler saves
#endif
}

// Every step's loss and the final parameters, bit for bit.
void expect_same_numbers(const StepRun& a, const StepRun& b) {
  ASSERT_EQ(a.losses.size(), b.losses.size());
  for (size_t s = 0; s < a.losses.size(); ++s)
    EXPECT_EQ(std::memcmp(&a.losses[s], &b.losses[s], sizeof(float)), 0) << "loss of step " << s + 1;
  ASSERT_EQ(a.params.size(), b.params.size());
  EXPECT_EQ(std::memcmp(a.params.data(), b.params.data(), sizeof(float) * a.params.size()), 0);
}

TEST(StepAllocations, RecyclingChangesNoNumber) {
  expect_same_numbers(run_steps(3, false, 2, nn::LayerPath::Fused), run_steps(3, true, 2, nn::LayerPath::Fused));
}

// Three whole steps (forward with dropout, backward, Adam) on the fused ops (GC blocks, the
// encoder's node2edge + Linear + ELU) and on their composite twins: the same losses and
// parameters bit for bit.
TEST(StepAllocations, FusedAndCompositeStepsAgreeBitForBit) {
  expect_same_numbers(run_steps(3, true, 2, nn::LayerPath::Fused), run_steps(3, true, 2, nn::LayerPath::Composite));
}

// The whole Trainer step of `reschunk train` (window sampling included) on synthetic data.
TEST(StepAllocations, SecondTrainerStepMakesNoHeapCall) {
#if defined(RC_SANITIZED)
  GTEST_SKIP() << "the sanitizer runtime owns malloc and operator new; counted in the plain builds";
#else
  run::RunConfig c = run::default_run_config("synthetic");
  c.model.hidden = 8, c.model.encoder_hidden = 8, c.model.encoder_mlp_hidden = 8;
  c.train.batch = 8, c.train.seed = 3;
  c.train.synthetic_train = 6, c.train.synthetic_val = 2, c.train.synthetic_frames = 100;
  c.train.steps_per_epoch = 50;
  const TrainData data = load_train_data(c, "");
  Trainer tr(c, data);
  testing::start_heap_count();
  tr.step();
  const long first = testing::stop_heap_count();
  testing::start_heap_count();
  tr.step();
  const long second = testing::stop_heap_count();
  EXPECT_GT(first, 100);
  EXPECT_EQ(second, 0);
#endif
}

}  // namespace
}  // namespace rc::train

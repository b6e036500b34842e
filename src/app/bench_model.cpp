// `reschunk bench train` and `reschunk bench infer`: wall-clock time of one training step and of
// one inference call of ResChunk in the paper's H3.6M configuration (21 joints, T 25 -> 25,
// widths 256, 6 chunks, dropout 0.3), on smooth synthetic input (speed does not depend on it).
//   train: zero_grad, train-mode forward (Gumbel noise drawn, per-sample clustering), backward,
//          clip_grad_value 0.25, Adam step -- the step docs/model.md "Training step" states.
//   infer: --engine model (default): ResChunk::predict, the core's trunk over the model's tensors;
//          --engine reference: the full eval-mode forward without a tape (as the authors' code:
//          encoder, hard sample, clustering and coarse branch included unless --skip-unused).
// Prints the median over --reps timed calls after --warmup untimed ones.
// The heap keeps freed memory (app/heap_policy.hpp), as in `reschunk train`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <cstdio>
#include <vector>

#include "app/bench_model.hpp"
#include "app/flags.hpp"
#include "app/heap_policy.hpp"
#include "autodiff/var.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/recycler.hpp"
#include "core/rng.hpp"
#include "core/thread_pool.hpp"
#include "model/reschunk.hpp"
#include "model/resources.hpp"
#include "nn/optim.hpp"


namespace rc::app {
namespace {

core::Tensor synthetic_motion(int64_t B, int64_t K, int64_t T, uint64_t seed) {
  core::Rng rng(seed);
  core::Tensor x({B, K, T});
  for (int64_t r = 0; r < B * K; ++r) {
    const float off = rng.uniform() - 0.5f, amp = 0.3f * rng.uniform(), f = 0.1f + 0.4f * rng.uniform();
    for (int64_t t = 0; t < T; ++t) x[r * T + t] = off + amp * std::sin(f * float(t));
  }
  return x;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <class F>
double time_ms(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void declare_common(Flags& f, const char* reps) {
  f.add("batch", "batch size");
  add_thread_flag(f);
  f.add("reps", "timed calls (the median is printed)", reps);
  f.add("warmup", "untimed calls first (the first steps fault the heap in)", "2");
  f.add("seed", "parameter / data seed", "1");
}

}  // namespace

int bench_train(const Args& args) {
  Flags f("bench train");
  declare_common(f, "5");
  if (!f.parse(args)) return 0;
  keep_freed_memory();
  const int64_t B = f.has("batch") ? f.integer("batch", 2, model::kMaxBatch) : 128;
  const int64_t reps = f.integer("reps", 1, 100000), warmup = f.integer("warmup", 0, 100000);
  if (B < 2) rc::fail("bench train: --batch must be >= 2 (BatchNorm in train mode)");
  if (reps < 1 || warmup < 0) rc::fail("bench train: --reps must be >= 1 and --warmup >= 0");
  const model::Config cfg;  // paper H3.6M configuration
  cfg.validate(B, /*training=*/true);
  model::ResChunk m(cfg, uint64_t(f.integer("seed")));
  std::vector<ad::Var> params;
  for (auto& [name, p] : m.named_parameters()) params.push_back(p);
  nn::Adam adam(params);
  const core::Tensor x = synthetic_motion(B, cfg.nodes(), cfg.t_in, 2), y = synthetic_motion(B, cfg.nodes(), cfg.t_out, 3);
  core::Rng rng(4);
  std::vector<double> ms;
  const core::RecyclingScope recycling;  // as in `reschunk train`: steps reuse the blocks of the last
  for (int64_t i = 0; i < warmup + reps; ++i) {
    const double t = time_ms([&] {
      adam.zero_grad();
      model::ResChunk::Output o = m.forward(x, &y, true, rng);
      ad::backward(o.loss);
      nn::clip_grad_value(params, 0.25f);
      adam.step();
    });
    if (i >= warmup) ms.push_back(t);
  }
  std::printf("train_step batch=%lld threads=%d ms=%.1f\n", (long long)B, core::num_threads(), median(ms));
  return 0;
}

int bench_infer(const Args& args) {
  Flags f("bench infer");
  declare_common(f, "30");
  f.add("engine", "model: ResChunk::predict, the core's trunk over the model's tensors; reference: the full eval forward; "
                  "core: the inference core (src/infer) on the exported blob, one thread", "model");
  f.add_bool("skip-unused", "reference engine: leave out the encoder, clustering and coarse branch (same prediction)");
  f.add("batchnorm", "core engine: fold (the blob stores BatchNorm as scale and shift, export's default) or keep "
                     "(running statistics, version-1 blob)", "fold");
  if (!f.parse(args)) return 0;
  keep_freed_memory();
  const int64_t B = f.has("batch") ? f.integer("batch", 1, model::kMaxBatch) : 1;
  const int64_t reps = f.integer("reps", 1, 100000), warmup = f.integer("warmup", 0, 100000);
  if (B < 1 || reps < 1 || warmup < 0) rc::fail("bench infer: --batch, --reps must be >= 1 and --warmup >= 0");
  const std::string engine = f.str("engine");
  if (engine != "model" && engine != "reference" && engine != "core")
    rc::fail("bench infer: --engine must be model, reference or core, got " + core::quote_untrusted(engine));
  const std::string bn = f.str("batchnorm");
  if (bn != "fold" && bn != "keep") rc::fail("bench infer: --batchnorm must be fold or keep, got " + core::quote_untrusted(bn));
  if (engine == "core" && f.has("threads") && f.integer("threads") != 1)
    rc::fail("bench infer: --engine core runs on one thread; give --threads 1 or leave it out");
  model::Config cfg;
  cfg.eval_skip_unused = f.flag("skip-unused");
  cfg.validate(B, /*training=*/false);
  model::ResChunk m(cfg, uint64_t(f.integer("seed")));
  const core::Tensor x = synthetic_motion(B, cfg.nodes(), cfg.t_in, 2);
  if (engine == "core") return bench_infer_core(m, x, warmup, reps, bn == "fold");
  core::Rng rng(4);
  std::vector<double> ms;
  for (int64_t i = 0; i < warmup + reps; ++i) {
    const double t = time_ms([&] { engine == "model" ? m.predict(x) : m.predict_reference(x, rng); });
    if (i >= warmup) ms.push_back(t);
  }
  std::printf("infer engine=%s batch=%lld threads=%d ms=%.2f%s\n", engine.c_str(), (long long)B, core::num_threads(),
              median(ms), engine == "reference" && cfg.eval_skip_unused ? " (grouping skipped)" : "");
  return 0;
}

}  // namespace rc::app

// The host's prediction path (ResChunk::predict: the core's trunk over the model's tensors, on
// the thread pool) against the full reference forward in eval mode
// (ResChunk::predict_reference): the same pred_1 bit for bit, after training steps have moved
// the BatchNorm running statistics away from their initial values, for the ablation switches
// that change the trunk (NoPONO, Eq. 3 chunk-level residuals, one chunk), widths narrower than
// t_out, batch sizes that grow and shrink (the workspace is reused), and 1 vs 3 threads.
#include "model/reschunk.hpp"

#include <gtest/gtest.h>

#include "autodiff/var.hpp"
#include "core/thread_pool.hpp"
#include "model_test_util.hpp"

namespace rc::model {
namespace {

using testutil::small_config;
using testutil::smooth_motion;

// A model whose running statistics have moved: two train-mode forwards (no optimiser step needed).
ResChunk trained_model(const Config& c) {
  ResChunk m(c, 5);
  core::Rng rng(2);
  for (int s = 0; s < 2; ++s) {
    const core::Tensor x = smooth_motion(6, c.nodes(), c.t_in, 10 + s), y = smooth_motion(6, c.nodes(), c.t_out, 20 + s);
    m.forward(x, &y, /*training=*/true, rng);
    ad::tape().clear();
  }
  return m;
}

void expect_same_prediction(const Config& c) {
  ResChunk m = trained_model(c);
  core::Rng rng(3);
  for (int64_t B : {3, 1, 7, 2, 19, 8}) {  // 19: passes of 8, 8 and 3 samples (infer::kSubBatch)
    const core::Tensor x = smooth_motion(B, c.nodes(), c.t_in, 30 + uint64_t(B));
    const core::Tensor planned = m.predict(x);
    const core::Tensor reference = m.predict_reference(x, rng);
    ASSERT_EQ(planned.shape(), reference.shape());
    EXPECT_EQ(planned.values(), reference.values()) << "batch " << B;
  }
  EXPECT_EQ(ad::tape().size(), 0u);
}

TEST(PoolPredict, EqualsTheReferenceForward) { expect_same_prediction(small_config()); }

TEST(PoolPredict, EqualsTheReferenceForwardForTrunkAblations) {
  Config no_pono = small_config();
  no_pono.use_pono = false;
  expect_same_prediction(no_pono);
  Config chunk_level = small_config();
  chunk_level.residual_mode = ResidualMode::ChunkLevel;
  expect_same_prediction(chunk_level);
  Config one_chunk = small_config();
  one_chunk.n_chunks = 1;
  one_chunk.one_chunk_global_residual = true;
  expect_same_prediction(one_chunk);
  Config narrow = small_config();
  narrow.hidden = 3;  // narrower than t_out: the decoder's GraphConv scratch is the wider one
  expect_same_prediction(narrow);
}

// Batch 5 is one pass, with the kernels on the pool; batch 37 is five passes, shared out whole
// among 2 and 3 threads and run one after another (kernels on the pool) with 7.
TEST(PoolPredict, SameNumbersForAnyThreadCount) {
  const Config c = small_config();
  ResChunk m = trained_model(c);
  core::Rng rng(4);
  for (int64_t B : {5, 37}) {
    const core::Tensor x = smooth_motion(B, c.nodes(), c.t_in, 40);
    core::ScopedThreads one_thread(1);
    const core::Tensor one = m.predict(x);
    EXPECT_EQ(one.values(), m.predict_reference(x, rng).values()) << "batch " << B;
    for (int threads : {2, 3, 7}) {
      core::ScopedThreads scoped(threads);
      EXPECT_EQ(one.values(), m.predict(x).values()) << "batch " << B << ", " << threads << " threads";
    }
  }
}

// predict() reads the model's tensors at each call: after load_state has replaced every tensor
// (new storage), it predicts with the loaded weights, as the reference forward does.
TEST(PoolPredict, ReadsTheWeightsLoadedAfterAnEarlierPrediction) {
  const Config c = small_config();
  ResChunk m = trained_model(c);
  const core::Tensor x = smooth_motion(4, c.nodes(), c.t_in, 50);
  const core::Tensor before = m.predict(x);
  ResChunk other(c, 99);
  core::Bundle state;
  other.save_state(state);
  m.load_state(state);
  core::Rng rng(5);
  const core::Tensor after = m.predict(x);
  EXPECT_NE(after.values(), before.values());
  EXPECT_EQ(after.values(), other.predict(x).values());
  EXPECT_EQ(after.values(), m.predict_reference(x, rng).values());
}

}  // namespace
}  // namespace rc::model

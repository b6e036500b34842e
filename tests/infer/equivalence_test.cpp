// The inference core against the oracle and against the full model: for every shipped and
// golden bundle, rc_predict on the blob exported from the bundle's trained (after.) state must
// reproduce the bundle's eval.pred within the oracle's rule (20 x err.eval.pred + 1e-6 x max),
// and the full model's eval-mode pred_1 (the reference forward and the planned predict) in the
// same build within the same rule. Both blob layouts: BatchNorm kept (version 1: the core must
// then give the full model's planned prediction bit for bit, as it did before folding existed)
// and folded into scale/shift (version 2: float32 rounding differs, and the same oracle rule,
// which allows 20x the float32 rounding error of the torch model, bounds the difference).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "io/tns.hpp"
#include "infer/blob_view.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "model/model_test_util.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

using testing::Aligned;
using testing::BundleModel;

void expect_core_matches(const std::string& path, deploy::BatchNormStorage bn) {
  const core::Bundle b = io::read_tns(path);
  ASSERT_TRUE(b.has("after.start_gcn.gcn.weight")) << path << " has no trained state";
  BundleModel bm(b, "after.", bn);
  const bool folded = bn == deploy::BatchNormStorage::fold;
  SCOPED_TRACE(folded ? "BatchNorm folded (version 2)" : "BatchNorm kept (version 1)");
  Aligned blob(bm.blob);
  const core::Tensor& x = b.f32("x");
  const int batch = int(x.dim(0));
  rc_info info;
  ASSERT_EQ(rc_blob_info(blob.data(), blob.bytes, &info), RC_OK);
  EXPECT_EQ(info.nodes, bm.cfg.nodes());
  EXPECT_EQ(info.t_in, bm.cfg.t_in);
  EXPECT_EQ(info.t_out, bm.cfg.t_out);
  EXPECT_EQ(info.n_chunks, int(bm.cfg.chunk_lengths().size()));
  EXPECT_EQ(info.hidden, bm.cfg.hidden);
  const size_t arena_bytes = rc_arena_bytes(blob.data(), blob.bytes, batch);
  ASSERT_GT(arena_bytes, 0u);
  Aligned arena(arena_bytes);
  std::vector<float> y(size_t(batch) * info.nodes * info.t_out, -1.0f);
  ASSERT_EQ(rc_predict(blob.data(), blob.bytes, arena.data(), arena.bytes, x.data(), batch, y.data()), RC_OK);

  const core::Tensor expected = core::transpose_last_two(b.f32("eval.pred"));  // [B, T, K] -> [B, K, T]
  const double err = b.has_f32("err.eval.pred") ? double(b.f32_scalar("err.eval.pred")) : 0.0;
  EXPECT_TRUE(testing::within_oracle_rule(y.data(), expected, err)) << path << ": core vs the bundle's eval.pred";

  core::Rng rng(1);
  const core::Tensor full = bm.model.predict_reference(x, rng);
  EXPECT_TRUE(testing::within_oracle_rule(y.data(), full, err)) << path << ": core vs the full model's eval pred_1";
  const core::Tensor planned = bm.model.predict(x);
  EXPECT_TRUE(testing::within_oracle_rule(y.data(), planned, err)) << path << ": core vs ResChunk::predict";
  if (folded) {
    // The folding's cost on this bundle, for docs/blob_format.md.
    double worst = 0.0, emax = 0.0;
    for (int64_t i = 0; i < planned.numel(); ++i) {
      worst = std::max(worst, std::fabs(double(y[size_t(i)]) - double(planned[i])));
      emax = std::max(emax, std::fabs(double(planned[i])));
    }
    std::printf("[fold] %s: max |folded core - model| %.3g, max |model| %.3g, oracle tolerance %.3g\n",
                std::filesystem::path(path).filename().string().c_str(), worst, emax, 20.0 * err + 1e-6 * emax);
  } else {
    // Version 1: the same kernels in the same order as the planned predict, hence the same bits.
    ASSERT_EQ(planned.numel(), int64_t(y.size()));
    EXPECT_EQ(std::memcmp(planned.data(), y.data(), y.size() * sizeof(float)), 0)
        << path << ": a version-1 blob no longer predicts ResChunk::predict's bits";
  }
}

class CoreOracleBundle : public ::testing::TestWithParam<const char*> {};

TEST_P(CoreOracleBundle, MatchesEvalPredAndTheFullModel) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/" + GetParam();
  RC_REQUIRE_PATH(path);
  expect_core_matches(path, deploy::BatchNormStorage::keep);
}

TEST_P(CoreOracleBundle, FoldedBlobMatchesEvalPredAndTheFullModel) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/" + GetParam();
  RC_REQUIRE_PATH(path);
  expect_core_matches(path, deploy::BatchNormStorage::fold);
}
INSTANTIATE_TEST_SUITE_P(Shipped, CoreOracleBundle, ::testing::Values("tiny.tns", "tiny_n4.tns", "small.tns"));

// Every committed golden bundle (the list is the folder, so a new golden is covered).
void expect_golden_bundles_match(deploy::BatchNormStorage bn) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(rc::testing::golden_dir()))
    if (e.path().extension() == ".tns") {
      SCOPED_TRACE(e.path().string());
      expect_core_matches(e.path().string(), bn);
      ++n;
    }
  EXPECT_GE(n, 7) << "golden bundles missing from " << rc::testing::golden_dir();
}

TEST(CoreGoldenBundles, MatchEvalPredAndTheFullModel) { expect_golden_bundles_match(deploy::BatchNormStorage::keep); }

TEST(CoreGoldenBundles, FoldedBlobsMatchEvalPredAndTheFullModel) {
  expect_golden_bundles_match(deploy::BatchNormStorage::fold);
}

// The stack depth is the configuration's (Config::stack_blocks): a model with 1, 2 or 5 GC blocks
// per stack exports a blob the core reads with that depth (from its tensor count) and predicts
// the model's own pred_1 bit for bit (BatchNorm kept), as ResChunk::predict does.
TEST(CoreEquivalence, StackDepthOfTheConfigurationReachesTheCore) {
  for (int blocks : {1, 2, 5}) {
    model::Config cfg = model::testutil::small_config();
    cfg.stack_blocks = blocks;
    model::ResChunk m(cfg, 11);
    core::Bundle state;
    state.source = "model";
    m.save_state(state);
    const std::vector<unsigned char> bytes = deploy::make_blob(cfg, state);
    Aligned blob(bytes);
    BlobView v;
    ASSERT_EQ(parse_blob(blob.data(), blob.bytes, &v), RC_OK);
    EXPECT_EQ(v.stack_blocks, uint32_t(blocks));
    const core::Tensor x = model::testutil::smooth_motion(3, cfg.nodes(), cfg.t_in, 60 + uint64_t(blocks));
    const std::vector<float> y = testing::core_predict(bytes, x.data(), 3);
    core::Rng rng(1);
    EXPECT_EQ(y, m.predict(x).values()) << blocks << " blocks per stack";
    EXPECT_EQ(m.predict(x).values(), m.predict_reference(x, rng).values()) << blocks << " blocks per stack";
  }
}

}  // namespace
}  // namespace rc::infer

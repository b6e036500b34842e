// Golden regression test of the shipped H3.6M model docs/models/h36m.rcb. The Human3.6M data may
// not be redistributed, so the input is two formula windows, x[w][n][t] = ((7w + 3n + 5t) mod 17
// - 8) / 16 (exact in float32); the expected pred_1 (shipped_h36m_golden.inc) was computed by the
// PyTorch oracle from the same checkpoint (data_tools/oracle_shipped_golden.py --synthetic;
// provenance in the .inc), not by this code. Tolerance: the oracle's rule, max |actual - golden|
// <= 20 x err + 1e-6 x max (docs/numerics.md). The model's quality on the real test windows is in
// docs/results.md; this test pins its numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "eval/predictor_factory.hpp"
#include "motion/dataset.hpp"
#include "support/paths.hpp"

namespace rc::testing::shipped_h36m {
#include "shipped_h36m_golden.inc"
}  // namespace rc::testing::shipped_h36m

namespace rc::testing {
namespace {

namespace g = shipped_h36m;

TEST(ShippedH36mModel, MatchesTheOraclesPredictionOnFormulaWindows) {
  const std::string blob = source_dir() + "/docs/models/h36m.rcb";
  RC_REQUIRE_PATH(blob);
  auto model = eval::make_predictor(blob, motion::DatasetId::h36m);
  ASSERT_NE(model->name().find("inference core"), std::string::npos) << model->name();
  ASSERT_EQ(model->observed_frames(), g::kFrames);
  core::Tensor x({g::kWindows, g::kNodes, g::kFrames});
  for (int w = 0; w < g::kWindows; ++w)
    for (int n = 0; n < g::kNodes; ++n)
      for (int t = 0; t < g::kFrames; ++t)
        x[(int64_t(w) * g::kNodes + n) * g::kFrames + t] = float((7 * w + 3 * n + 5 * t) % 17 - 8) / 16.0f;
  const core::Tensor pred = model->predict(x, 25);
  ASSERT_EQ(pred.shape(), (core::Shape{g::kWindows, g::kNodes, 25}));
  const double tol = 20.0 * g::kErrPred + 1e-6 * g::kMaxPred;
  double worst = 0.0;
  for (int w = 0; w < g::kWindows; ++w)
    for (int h = 0; h < g::kHorizons; ++h)
      for (int n = 0; n < g::kNodes; ++n) {
        const int k = g::kHorizonFrames[h];
        const double a = pred[(int64_t(w) * g::kNodes + n) * 25 + k], e = g::kPred1[w][h][n];
        worst = std::max(worst, std::fabs(a - e));
        EXPECT_NEAR(a, e, tol) << "pred_1 window " << w << " frame " << k << " node " << n
                               << " (if docs/models/h36m.rcb was replaced on purpose, re-record: docs/results.md)";
      }
  std::printf("[shipped h36m] pred_1: max |core - oracle| %.3g (tolerance %.3g)\n", worst, tol);
}

}  // namespace
}  // namespace rc::testing

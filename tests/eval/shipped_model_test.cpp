// Golden regression tests of the shipped CMU models on real motion: docs/models/cmu.rcb (the
// paper configuration) and docs/models/cmu_small.rcb (docs/configs/cmu_small.cfg, sized for a
// microcontroller), each on four windows of the shipped test-split clip docs/examples/cmu_walking.txt
// (no data folder needed). The expected pred_1 and mpjpe_mm values (shipped_cmu_golden.inc,
// shipped_cmu_small_golden.inc) were computed by the PyTorch oracle from the same checkpoint
// (data_tools/oracle_shipped_golden.py, run by data_tools/record_shipped_model.sh; provenance in the
// .inc), not by this code. Tolerance: the oracle's rule, max |actual - golden| <= 20 x err + 1e-6 x
// max (docs/numerics.md), err being how far float32 rounding alone moves the quantity (oracle float32
// vs float64). It holds for any correct float32 evaluation of the model, so it holds for a blob of
// either format version. A replaced blob needs new numbers: data_tools/record_shipped_model.sh
// [--name cmu_small] CHECKPOINT.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/motion_cli.hpp"
#include "eval/blob_predictor.hpp"
#include "eval/metrics.hpp"
#include "eval/predictor_factory.hpp"
#include "motion/clip.hpp"
#include "motion/dataset.hpp"
#include "motion/skeleton.hpp"
#include "support/paths.hpp"

namespace rc::testing::shipped {
#include "shipped_cmu_golden.inc"
}  // namespace rc::testing::shipped
namespace rc::testing::shipped_small {
#include "shipped_cmu_small_golden.inc"
}  // namespace rc::testing::shipped_small

namespace rc::testing {
namespace {

namespace g = shipped;
// Both includes share the windows, horizons and node count (the layout below); only the numbers differ.
static_assert(shipped_small::kWindows == g::kWindows && shipped_small::kHorizons == g::kHorizons &&
              shipped_small::kNodes == g::kNodes);
static_assert(std::equal(std::begin(g::kStarts), std::end(g::kStarts), std::begin(shipped_small::kStarts)));
static_assert(std::equal(std::begin(g::kHorizonFrames), std::end(g::kHorizonFrames), std::begin(shipped_small::kHorizonFrames)));

// One shipped model and the oracle's numbers for it.
struct Golden {
  const char* blob;  // below docs/models/
  const char* rerecord;  // the command that re-records it
  const float (&pred1)[g::kWindows][g::kHorizons][g::kNodes];
  const double (&mpjpe_mm)[g::kWindows][g::kHorizons];
  double err_pred, max_pred, err_mpjpe, max_mpjpe;
};
const Golden kCmu{"cmu.rcb", "data_tools/record_shipped_model.sh CHECKPOINT", g::kPred1, g::kMpjpeMm,
                  g::kErrPred, g::kMaxPred, g::kErrMpjpe, g::kMaxMpjpe};
const Golden kCmuSmall{"cmu_small.rcb", "data_tools/record_shipped_model.sh --name cmu_small CHECKPOINT",
                       shipped_small::kPred1, shipped_small::kMpjpeMm, shipped_small::kErrPred, shipped_small::kMaxPred,
                       shipped_small::kErrMpjpe, shipped_small::kMaxMpjpe};

std::string blob_path(const Golden& m) { return source_dir() + "/docs/models/" + m.blob; }
std::string clip_path() { return source_dir() + "/docs/examples/cmu_walking.txt"; }
std::string rerecord(const Golden& m) {
  return std::string(" (if docs/models/") + m.blob + " was replaced on purpose: " + m.rerecord + ")";
}

// The observed windows [kWindows, 72, 25]: clip lines start, start + 2, ..., start + 48 (50 Hz
// text, every second line = 25 Hz), the 24 modelled joints.
core::Tensor observed_windows(const motion::Clip& clip) {
  const std::vector<int>& used = motion::cmu_used_joints();
  core::Tensor x({g::kWindows, g::kNodes, 25});
  for (int w = 0; w < g::kWindows; ++w)
    for (int t = 0; t < 25; ++t)
      for (size_t j = 0; j < used.size(); ++j)
        for (int c = 0; c < 3; ++c)
          x[(int64_t(w) * g::kNodes + int64_t(3 * j) + c) * 25 + t] =
              static_cast<float>(clip.rotation(g::kStarts[w] + 2 * t, used[j])[size_t(c)]);
  return x;
}

// mpjpe_mm of predicted frame k of window w (docs/protocols.md §4: all 38 joints, root zeroed; values
// the model does not predict taken from the last observed frame, as the evaluator fills them).
double window_mpjpe(const motion::Clip& clip, const core::Tensor& pred, int w, int k) {
  const std::vector<int>& used = motion::cmu_used_joints();
  auto full = [&](int64_t line) {
    std::vector<double> v(117);
    for (int c = 0; c < 3; ++c) v[size_t(c)] = clip.root_position[size_t(line)][size_t(c)];
    for (int j = 0; j < 38; ++j)
      for (int c = 0; c < 3; ++c) v[size_t(3 + 3 * j + c)] = clip.rotation(line, j)[size_t(c)];
    return v;
  };
  const std::vector<double> gt = full(g::kStarts[w] + 50 + 2 * k);
  std::vector<double> p = full(g::kStarts[w] + 48);
  for (size_t j = 0; j < used.size(); ++j)
    for (int c = 0; c < 3; ++c)
      p[size_t(3 + 3 * used[j] + c)] = pred[(int64_t(w) * g::kNodes + int64_t(3 * j) + c) * 25 + k];
  const motion::Skeleton& s = motion::cmu_skeleton();
  return eval::mean_joint_distance(eval::positions_root_zeroed(s, gt.data()), eval::positions_root_zeroed(s, p.data()));
}

// The blob, run by the inference core, reproduces the oracle's pred_1 and mpjpe_mm on the four windows.
void expect_oracles_prediction_and_mpjpe(const Golden& m) {
  RC_REQUIRE_PATH(blob_path(m));
  const motion::Clip clip = motion::load_clip(clip_path(), motion::ClipFormat::Auto);
  ASSERT_EQ(clip.num_joints(), 38);
  ASSERT_GE(clip.frames, g::kStarts[g::kWindows - 1] + 99);
  // Through the --model factory, as `reschunk eval --model docs/models/cmu.rcb` loads it.
  auto model = eval::make_predictor(blob_path(m), motion::DatasetId::cmu);
  ASSERT_NE(model->name().find("inference core"), std::string::npos) << model->name();
  ASSERT_EQ(model->observed_frames(), 25);
  const core::Tensor pred = model->predict(observed_windows(clip), 25);
  ASSERT_EQ(pred.shape(), (core::Shape{g::kWindows, g::kNodes, 25}));

  const double tol_pred = 20.0 * m.err_pred + 1e-6 * m.max_pred;
  const double tol_mpjpe = 20.0 * m.err_mpjpe + 1e-6 * m.max_mpjpe;
  double worst_pred = 0.0, worst_mpjpe = 0.0;
  for (int w = 0; w < g::kWindows; ++w)
    for (int h = 0; h < g::kHorizons; ++h) {
      const int k = g::kHorizonFrames[h];
      for (int n = 0; n < g::kNodes; ++n) {
        const double a = pred[(int64_t(w) * g::kNodes + n) * 25 + k], e = m.pred1[w][h][n];
        worst_pred = std::max(worst_pred, std::fabs(a - e));
        EXPECT_NEAR(a, e, tol_pred) << "pred_1 window " << w << " (clip line " << g::kStarts[w] << ") frame " << k << " node " << n
                                    << rerecord(m);
      }
      const double mm = window_mpjpe(clip, pred, w, k);
      worst_mpjpe = std::max(worst_mpjpe, std::fabs(mm - m.mpjpe_mm[w][h]));
      EXPECT_NEAR(mm, m.mpjpe_mm[w][h], tol_mpjpe) << "mpjpe_mm window " << w << " at " << (k + 1) * 40 << " ms" << rerecord(m);
    }
  std::printf("[shipped] %s: pred_1: max |core - oracle| %.3g (tolerance %.3g); mpjpe_mm: max deviation %.3g mm (tolerance %.3g)\n",
              m.blob, worst_pred, tol_pred, worst_mpjpe, tol_mpjpe);
}

// `reschunk predict --hold-out` on the shipped files (what `make demo` runs) observes the last
// golden window (clip lines 51 ... 99) and prints its 1000 ms mpjpe with two decimals.
void expect_demo_command_prints_the_oracles_mpjpe(const Golden& m) {
  RC_REQUIRE_PATH(blob_path(m));
  RC_REQUIRE_BINARY();
  ASSERT_EQ(g::kStarts[g::kWindows - 1] + 99, 150) << "the demo window is the clip's last 100 lines";
  TempDir dir;
  const CliResult r = run_reschunk(dir, {"predict", "--checkpoint", blob_path(m), "--input", clip_path(), "--hold-out", "--figure",
                                         dir.file("demo.svg")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("inference core (rc_predict"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frames 51-99"), std::string::npos) << r.output;
  const size_t at = r.output.find("predict held_out mpjpe_mm_1000=");
  ASSERT_NE(at, std::string::npos) << r.output;
  const double printed = std::stod(r.output.substr(at + std::string("predict held_out mpjpe_mm_1000=").size()));
  // The oracle's rule plus half a unit of the second printed decimal.
  const double tol = 20.0 * m.err_mpjpe + 1e-6 * m.max_mpjpe + 0.005;
  EXPECT_NEAR(printed, m.mpjpe_mm[g::kWindows - 1][g::kHorizons - 1], tol) << r.output << rerecord(m);
  const std::string svg = read_all(dir.file("demo.svg"));
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("ground truth (held out)"), std::string::npos);
}

TEST(ShippedCmuModel, MatchesTheOraclesPredictionAndMpjpeOnTheShippedClip) { expect_oracles_prediction_and_mpjpe(kCmu); }
TEST(ShippedCmuModel, TheDemoCommandPrintsTheOraclesMpjpe) { expect_demo_command_prints_the_oracles_mpjpe(kCmu); }
TEST(ShippedCmuSmallModel, MatchesTheOraclesPredictionAndMpjpeOnTheShippedClip) {
  expect_oracles_prediction_and_mpjpe(kCmuSmall);
}
TEST(ShippedCmuSmallModel, TheDemoCommandPrintsTheOraclesMpjpe) { expect_demo_command_prints_the_oracles_mpjpe(kCmuSmall); }
// Its reason to exist: the blob fits a microcontroller's flash (at most 1 MiB).
TEST(ShippedCmuSmallModel, TheBlobIsAtMostOneMebibyte) {
  RC_REQUIRE_PATH(blob_path(kCmuSmall));
  EXPECT_LE(std::filesystem::file_size(blob_path(kCmuSmall)), std::uintmax_t(1) << 20) << blob_path(kCmuSmall);
}

}  // namespace
}  // namespace rc::testing

// Tests for src/eval/evaluator.cpp.
// Real data (skipped without it, failing under REQUIRE_DATA=1):
//   * srnn8 H3.6M euler, zero velocity, against the published zero-velocity rows of Martinez et al.
//     2017 ("On human motion prediction using recurrent neural networks", Tables 1 and 2; the 11
//     actions computable here). Published values are rounded to 2 decimals: |ours - published|
//     <= 0.005 (rounding) + 1e-6 (their float32 parsing changes results by < 3e-7, docs/protocols.md §1).
//   * golden values of an independent numpy transcription of the spec (reference_zero_velocity.py
//     in this folder; it shares no code with the evaluator) for euler / mpjpe_mm (walking, eating),
//     CMU euler (basketball) and ref_aa on all-windows (walking). Tolerance 1e-6 relative: our
//     used-channel path hands the model float32 values (rounding <= 2e-7 rad per channel).
// Synthetic: what the predictor receives, how full frames are rebuilt, shape errors, thread
// independence.
#include "eval/evaluator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "eval/zero_velocity.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::eval {
namespace {

using rc::testing::fails_with;

std::string h36m_dir() { return rc::testing::data_dir() + "/h36m"; }
std::string cmu_dir() { return rc::testing::data_dir() + "/cmu"; }

// S5 windows of every H3.6M action, read once for all tests of this file.
const ProtocolWindows& h36m_srnn8() {
  static const ProtocolWindows pw = build_protocol(motion::DatasetId::h36m, Protocol::srnn8, h36m_dir());
  return pw;
}

size_t index_of(const EvalResult& r, const std::string& action) {
  for (size_t i = 0; i < r.actions.size(); ++i)
    if (r.actions[i] == action) return i;
  ADD_FAILURE() << "action " << action << " not evaluated";
  return 0;
}

void expect_rel_near(const std::vector<double>& got, const std::vector<double>& want, double rel, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got[i], want[i], rel * std::fabs(want[i])) << what << " horizon " << i;
}

TEST(EvaluatorRealData, ZeroVelocityEulerMatchesMartinez2017) {
  RC_REQUIRE_PATH(h36m_dir());
  ZeroVelocity zv;
  const EvalResult r = evaluate_windows(h36m_srnn8(), Metric::euler, zv);
  // Martinez et al. 2017, zero-velocity rows, 80 / 160 / 320 / 400 ms.
  const std::map<std::string, std::vector<double>> published = {
      {"walking", {0.39, 0.68, 0.99, 1.15}},     {"eating", {0.27, 0.48, 0.73, 0.86}},
      {"smoking", {0.26, 0.48, 0.97, 0.95}},     {"greeting", {0.54, 0.89, 1.30, 1.49}},
      {"phoning", {0.64, 1.21, 1.65, 1.83}},     {"posing", {0.28, 0.57, 1.13, 1.37}},
      {"purchases", {0.62, 0.88, 1.19, 1.27}},   {"sitting", {0.40, 0.63, 1.02, 1.18}},
      {"takingphoto", {0.25, 0.51, 0.79, 0.92}}, {"walkingdog", {0.60, 0.98, 1.36, 1.50}},
      {"walkingtogether", {0.33, 0.66, 0.94, 0.99}}};
  ASSERT_EQ(r.actions.size(), 11u);
  for (const auto& [action, values] : published) {
    const auto& row = r.values[index_of(r, action)];
    for (size_t h = 0; h < 4; ++h) EXPECT_NEAR(row[h], values[h], 0.005 + 1e-6) << action << " " << r.horizons_ms[h] << " ms";
  }
  EXPECT_EQ(r.windows[0], 8);
  EXPECT_EQ(r.skipped.size(), 4u);
}

TEST(EvaluatorRealData, ZeroVelocityMatchesIndependentNumpyTranscription) {
  RC_REQUIRE_PATH(h36m_dir());
  ZeroVelocity zv;
  const EvalResult e = evaluate_windows(h36m_srnn8(), Metric::euler, zv);
  const EvalResult m = evaluate_windows(h36m_srnn8(), Metric::mpjpe_mm, zv);
  // python3 tests/eval/reference_zero_velocity.py DATA (numpy 1.x, float64 parsing).
  expect_rel_near(e.values[index_of(e, "walking")],
                  {0.39362714676707067, 0.6780524163311574, 0.9863045387552775, 1.1521693766970662, 1.350941654861794,
                   1.3154647472131926}, 1e-6, "euler walking");
  expect_rel_near(e.values[index_of(e, "eating")],
                  {0.2708161345922141, 0.4785795300393778, 0.7270406770998544, 0.8627616490127221, 1.0377039708034246,
                   1.3754460746333161}, 1e-6, "euler eating");
  expect_rel_near(m.values[index_of(m, "walking")],
                  {32.835223185274145, 58.08659082277683, 98.03935204939228, 114.46149158242469, 128.71300286123858,
                   148.43349645958992}, 1e-6, "mpjpe walking");
  expect_rel_near(m.values[index_of(m, "eating")],
                  {18.687290487409076, 36.39733206522449, 68.296134928913, 87.0910617878284, 116.46664894267187,
                   121.48680717394102}, 1e-6, "mpjpe eating");
}

// Zero velocity scored on one action of the data folder's dataset.
EvalResult zero_velocity_on(motion::DatasetId dataset, Protocol protocol, Metric metric, const std::string& action) {
  ZeroVelocity zv;
  EvalConfig c;
  c.dataset = dataset;
  c.protocol = protocol;
  c.metric = metric;
  c.data_dir = dataset == motion::DatasetId::cmu ? cmu_dir() : h36m_dir();
  c.actions = {action};
  return evaluate(c, zv);
}

TEST(EvaluatorRealData, CmuEulerBasketballMatchesNumpyTranscription) {
  RC_REQUIRE_PATH(cmu_dir());
  const EvalResult r = zero_velocity_on(motion::DatasetId::cmu, Protocol::srnn8, Metric::euler, "basketball");
  ASSERT_EQ(r.actions.size(), 1u);
  expect_rel_near(r.values[0],
                  {0.48823551302504115, 0.8209868028333915, 1.4040737217225083, 1.6402010490516323, 2.0480458813368267,
                   2.83134942275601}, 1e-6, "cmu euler basketball");
}

TEST(EvaluatorRealData, RefAaAllWindowsWalkingMatchesNumpyTranscription) {
  RC_REQUIRE_PATH(h36m_dir());
  const EvalResult r = zero_velocity_on(motion::DatasetId::h36m, Protocol::all_windows, Metric::ref_aa, "walking");
  ASSERT_EQ(r.windows, (std::vector<int64_t>{5225}));
  expect_rel_near(r.values[0],
                  {0.02288726087152779, 0.04259680590316348, 0.07516710256177304, 0.11892893042903727,
                   0.13315009554024265, 0.15107020716554004, 0.15738330488002636}, 1e-6, "ref_aa walking");
  EXPECT_EQ(r.horizons_ms.front(), 40);
}

TEST(EvaluatorRealData, FullFrameAndChannelPathsAgree) {
  RC_REQUIRE_PATH(h36m_dir());
  ZeroVelocity channels(PredictorInput::used_channels), full(PredictorInput::full_frames, 0);
  const EvalResult a = evaluate_windows(h36m_srnn8(), Metric::mpjpe_mm, channels);
  const EvalResult b = evaluate_windows(h36m_srnn8(), Metric::mpjpe_mm, full);
  for (size_t i = 0; i < a.values.size(); ++i) expect_rel_near(a.values[i], b.values[i], 1e-6, a.actions[i]);
}

TEST(EvaluatorRealData, SameNumbersForOneAndTwoThreads) {
  RC_REQUIRE_PATH(h36m_dir());
  ZeroVelocity zv;
  auto run = [&](int threads, int64_t batch) {
    const core::ScopedThreads scoped(threads);
    return evaluate_windows(h36m_srnn8(), Metric::euler, zv, batch);
  };
  const EvalResult one = run(1, 3);
  const EvalResult two = run(2, 5);
  EXPECT_EQ(one.values, two.values);  // bit-identical, also across batch sizes
  EXPECT_EQ(one.average, two.average);
}

// Records what it is given, predicts a fixed value on every channel.
class ProbePredictor : public Predictor {
 public:
  std::string name() const override { return "probe"; }
  int64_t observed_frames() const override { return 25; }
  core::Tensor predict(const core::Tensor& observed, int64_t n_future) override {
    seen = observed;
    return core::Tensor({observed.dim(0), observed.dim(1), n_future}, 0.25f);
  }
  core::Tensor seen;
};

TEST(EvaluatorRealData, ModelSeesLastObservedUsedChannelsAndUnusedJointsAreCopied) {
  RC_REQUIRE_PATH(h36m_dir());
  const ActionWindows& walking = h36m_srnn8().actions[0];
  ProbePredictor probe;
  const std::vector<double> full = predict_full_frames(motion::DatasetId::h36m, walking, 0, 2, probe);
  ASSERT_EQ(probe.seen.shape(), (core::Shape{2, 63, 25}));
  const auto& info = motion::dataset_info(motion::DatasetId::h36m);
  const auto& used = *info.used_joints;
  for (int b = 0; b < 2; ++b) {
    const EvalWindow& w = walking.windows[static_cast<size_t>(b)];
    const double* last = walking.sequences[static_cast<size_t>(w.sequence)].frame(w.start + 49);
    const double* first_seen = walking.sequences[static_cast<size_t>(w.sequence)].frame(w.start + 25);
    for (size_t j = 0; j < used.size(); ++j)
      for (int c = 0; c < 3; ++c) {
        const int64_t k = static_cast<int64_t>(3 * j + c);
        ASSERT_EQ(probe.seen[(b * 63 + k) * 25 + 24], static_cast<float>(last[3 + 3 * used[j] + c]));
        ASSERT_EQ(probe.seen[(b * 63 + k) * 25 + 0], static_cast<float>(first_seen[3 + 3 * used[j] + c]));
      }
    for (int64_t t = 0; t < kFutureFrames; ++t) {
      const double* f = full.data() + (b * kFutureFrames + t) * 99;
      for (int d = 0; d < 3; ++d) EXPECT_EQ(f[d], last[d]);  // root position from the last observed frame
      for (int j = 0; j < 32; ++j) {
        const bool is_used = std::find(used.begin(), used.end(), j) != used.end();
        for (int c = 0; c < 3; ++c) EXPECT_EQ(f[3 + 3 * j + c], is_used ? 0.25 : last[3 + 3 * j + c]) << j;
      }
    }
  }
}

class BadShapePredictor : public Predictor {
 public:
  std::string name() const override { return "bad"; }
  int64_t observed_frames() const override { return want; }
  core::Tensor predict(const core::Tensor& observed, int64_t n_future) override {
    return core::Tensor({observed.dim(0), observed.dim(1), n_future - 1});
  }
  int64_t want = 25;
};

TEST(EvaluatorRealData, WrongShapesAndHistoryAreErrors) {
  RC_REQUIRE_PATH(h36m_dir());
  BadShapePredictor bad;
  EXPECT_TRUE(fails_with([&] { evaluate_windows(h36m_srnn8(), Metric::euler, bad); }, {"bad", "[8, 63, 24]", "[8, 63, 25]"}));
  bad.want = 51;  // srnn8 offers 50 observed frames
  EXPECT_TRUE(fails_with([&] { evaluate_windows(h36m_srnn8(), Metric::euler, bad); }, {"51", "50"}));
  ZeroVelocity zv;
  EXPECT_TRUE(fails_with([&] { evaluate_windows(h36m_srnn8(), Metric::ref_aa, zv); }, {"ref_aa", "srnn8"}));
}

TEST(Evaluator, ResolveDataDir) {
  rc::testing::TempDir t;
  EXPECT_EQ(resolve_data_dir(t.path(), motion::DatasetId::cmu), t.path());
  std::filesystem::create_directories(t.file("cmu"));
  EXPECT_EQ(resolve_data_dir(t.path(), motion::DatasetId::cmu), t.file("cmu"));
}

}  // namespace
}  // namespace rc::eval

// Tests for src/eval/report.cpp (Markdown table, section-7 JSON, atomic write) and
// src/eval/predictor_factory.cpp / zero_velocity.cpp, on a hand-made result.
#include "eval/report.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "eval/predictor_factory.hpp"
#include "eval/zero_velocity.hpp"
#include "motion/temp_dir.hpp"

namespace rc::eval {
namespace {

using rc::testing::fails_with;

EvalResult sample() {
  EvalResult r;
  r.dataset = "h36m";
  r.protocol = "srnn8";
  r.metric = "euler";
  r.model = "zero-velocity";
  r.horizons_ms = {80, 160};
  r.horizon_frames = {1, 3};
  r.actions = {"walking", "eating"};
  r.values = {{0.1, 0.30000000000000004}, {0.25, 1.0 / 3.0}};
  r.windows = {8, 8};
  r.average = {0.175, 0.31666666666666665};
  r.skipped = {{"waiting", "missing S5/waiting_1.txt"}};
  return r;
}

TEST(Report, MarkdownTable) {
  const std::string md = markdown_table(sample());
  EXPECT_NE(md.find("| h36m srnn8 euler | 80 ms | 160 ms |"), std::string::npos) << md;
  EXPECT_NE(md.find("| walking | 0.100 | 0.300 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| eating | 0.250 | 0.333 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **average (2 actions)** | 0.175 | 0.317 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- waiting: missing S5/waiting_1.txt"), std::string::npos) << md;
}

TEST(Report, JsonHasSectionSevenKeysAndExactNumbers) {
  const std::string j = result_json(sample());
  for (const char* key : {"\"dataset\": \"h36m\"", "\"protocol\": \"srnn8\"", "\"metric\": \"euler\"",
                          "\"horizons_ms\": [80, 160]", "\"walking\": [0.1, 0.30000000000000004]",
                          "\"eating\": [0.25, 0.3333333333333333]", "\"average\": [0.175, 0.31666666666666665]",
                          "\"skipped\": [\"waiting\"]", "\"skip_reasons\": {\"waiting\": \"missing S5/waiting_1.txt\"}"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  // Shortest round-trip numbers read back as the same double.
  EXPECT_EQ(std::strtod("0.3333333333333333", nullptr), 1.0 / 3.0);
  int depth = 0;
  for (char c : j) depth += (c == '{' || c == '[') - (c == '}' || c == ']');
  EXPECT_EQ(depth, 0);
  const std::string list = results_json({sample(), sample()});
  EXPECT_EQ(list.front(), '[');
}

TEST(Report, AtomicWriteLeavesOnlyTheFile) {
  rc::testing::TempDir t;
  const std::string path = t.file("r.json");
  write_results_json(path, {sample()});
  EXPECT_EQ(rc::testing::read_all(path), result_json(sample()) + "\n");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(t.path())) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_ANY_THROW(write_results_json(t.file("no/such/dir/r.json"), {sample()}));
}

TEST(PredictorFactory, ZeroVelocityAndUnknown) {
  auto p = make_predictor("zero-velocity", motion::DatasetId::h36m);
  EXPECT_EQ(p->name(), "zero-velocity");
  EXPECT_TRUE(fails_with([] { make_predictor("runs/model.ckpt", motion::DatasetId::cmu); }, {"unknown model", "runs/model.ckpt"}));
}

TEST(ZeroVelocityPredictor, RepeatsLastObservedFrame) {
  ZeroVelocity zv;
  core::Tensor obs({2, 3, 4});
  for (int64_t i = 0; i < obs.numel(); ++i) obs[i] = static_cast<float>(i);
  const core::Tensor out = zv.predict(obs, 5);
  ASSERT_EQ(out.shape(), (core::Shape{2, 3, 5}));
  for (int64_t bc = 0; bc < 6; ++bc)
    for (int64_t t = 0; t < 5; ++t) EXPECT_EQ(out[bc * 5 + t], static_cast<float>(bc * 4 + 3));
  EXPECT_TRUE(fails_with([&] { zv.predict(core::Tensor({2, 3}), 5); }, {"[B, C, n_obs]"}));
}

}  // namespace
}  // namespace rc::eval

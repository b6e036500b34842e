// Tests of the `reschunk eval` and `reschunk render` commands through the built program
// (RESCHUNK_BIN): exit status and message for an unknown model, the printed table and skipped
// actions, the JSON file, the figure file. Skipped when the program or the data are absent.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace {

// Runs the program with `args`, stdout + stderr into `out`; returns the exit status.
int run(const std::string& args, const rc::testing::TempDir& t, std::string* out) {
  const std::string log = t.file("log.txt");
  std::string cmd = "\"";  // built by appending (GCC 12 -Wrestrict false positive on "x" + string&&)
  cmd += rc::testing::bin_path();
  cmd += "\" " + args + " > \"" + log + "\" 2>&1";
  const int status = std::system(cmd.c_str());
  *out = rc::testing::read_all(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(EvalCli, UnknownModelFailsClearly) {
  RC_REQUIRE_PATH(rc::testing::bin_path());
  rc::testing::TempDir t;
  std::string out;
  EXPECT_EQ(run("eval --data \"" + t.path() + "\" --model runs/x.ckpt", t, &out), 2);
  EXPECT_NE(out.find("unknown model 'runs/x.ckpt'"), std::string::npos) << out;
  EXPECT_EQ(run("eval --data \"" + t.path() + "\" --protocol all-windows --metric euler", t, &out), 2);
  EXPECT_NE(out.find("not defined for protocol all-windows"), std::string::npos) << out;
}

TEST(EvalCliRealData, TableSkippedAndJson) {
  RC_REQUIRE_PATH(rc::testing::bin_path());
  RC_REQUIRE_PATH(rc::testing::data_dir() + "/cmu");
  rc::testing::TempDir t;
  std::string out;
  const std::string json = t.file("r.json");
  ASSERT_EQ(run("eval --dataset cmu --data \"" + rc::testing::data_dir() + "\" --metric euler,mpjpe_mm --json \"" + json + "\"", t, &out), 0) << out;
  EXPECT_NE(out.find("| basketball | 0.488 | 0.821 |"), std::string::npos) << out;
  EXPECT_NE(out.find("- basketball_signal: missing test/basketball_signal/basketball_signal_1.txt"), std::string::npos) << out;
  EXPECT_NE(out.find("evaluation took"), std::string::npos) << out;
  const std::string j = rc::testing::read_all(json);
  EXPECT_EQ(j.front(), '[');  // two metrics -> a list
  EXPECT_NE(j.find("\"metric\": \"mpjpe_mm\""), std::string::npos);
  EXPECT_NE(j.find("\"skipped\": [\"basketball_signal\", \"directing_traffic\"]"), std::string::npos) << j;
}

TEST(EvalCliRealData, RenderWritesSvg) {
  RC_REQUIRE_PATH(rc::testing::bin_path());
  RC_REQUIRE_PATH(rc::testing::data_dir() + "/h36m");
  rc::testing::TempDir t;
  std::string out;
  const std::string svg = t.file("fig.svg");
  ASSERT_EQ(run("render --data \"" + rc::testing::data_dir() + "\" --action eating --sequence 2 --out \"" + svg + "\"", t, &out), 0) << out;
  const std::string doc = rc::testing::read_all(svg);
  EXPECT_EQ(doc.rfind("<?xml", 0), 0u);
  EXPECT_NE(doc.find("h36m eating, srnn8 sequence 2"), std::string::npos);
}

// A weights blob as --model (the shipped CMU model): run by the inference core, the model name
// says so; refused for a dataset of another joint count before any data is read.
TEST(EvalCli, BlobModelOfTheWrongDatasetFailsClearly) {
  RC_REQUIRE_PATH(rc::testing::bin_path());
  const std::string blob = rc::testing::source_dir() + "/docs/models/cmu.rcb";
  RC_REQUIRE_PATH(blob);
  rc::testing::TempDir t;
  std::string out;
  EXPECT_EQ(run("eval --dataset h36m --data \"" + t.path() + "\" --model \"" + blob + "\"", t, &out), 2);
  EXPECT_NE(out.find("has 24 joints but h36m has 21"), std::string::npos) << out;
  const std::string text = t.write("notes.rcb", "not a model\n");
  EXPECT_EQ(run("eval --dataset cmu --data \"" + t.path() + "\" --model \"" + text + "\"", t, &out), 2);
  EXPECT_NE(out.find("neither a checkpoint"), std::string::npos) << out;
}

TEST(EvalCliRealData, BlobModelEvaluatesAndRenders) {
  RC_REQUIRE_PATH(rc::testing::bin_path());
  RC_REQUIRE_PATH(rc::testing::data_dir() + "/cmu");
  const std::string blob = rc::testing::source_dir() + "/docs/models/cmu.rcb";
  RC_REQUIRE_PATH(blob);
  rc::testing::TempDir t;
  std::string out;
  // One action: the blob path is what is tested, and under qemu (s390x, no vector unit) all
  // eight took 10 minutes.
  ASSERT_EQ(run("eval --dataset cmu --data \"" + rc::testing::data_dir() + "\" --actions walking --metric mpjpe_mm --model \"" +
                    blob + "\"",
                t, &out),
            0)
      << out;
  EXPECT_NE(out.find("inference core (rc_predict"), std::string::npos) << out;
  EXPECT_NE(out.find("| walking |"), std::string::npos) << out;
  const std::string svg = t.file("fig.svg");
  ASSERT_EQ(run("render --dataset cmu --data \"" + rc::testing::data_dir() + "\" --action walking --model \"" + blob + "\" --out \"" + svg + "\"", t, &out), 0) << out;
  EXPECT_EQ(rc::testing::read_all(svg).rfind("<?xml", 0), 0u);
}

}  // namespace

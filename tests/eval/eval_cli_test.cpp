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

}  // namespace

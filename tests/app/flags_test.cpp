// Tests for src/app/flags.cpp through the program (the test binary does not link src/app):
// one "reschunk CMD: error:" prefix, the nearest known flag suggested for an unknown one, help
// without empty "(default: )", --memory-limit only where a model is built, fk's CSV on stdout.
#include <gtest/gtest.h>

#include "app/motion_cli.hpp"

namespace rc::testing {
namespace {

TEST(FlagsCli, UnknownFlagSaysThePrefixOnceAndSuggestsTheNearest) {
  RC_REQUIRE_BINARY();
  TempDir t;
  for (const char* cmd : {"predict", "convert", "fk", "render"}) {
    const auto r = run_reschunk(t, {cmd, "--output", "x"});
    EXPECT_EQ(r.status, 2) << r.output;
    // --out and --input are both 3 edits away: the one sharing the longer start wins.
    EXPECT_EQ(r.output, "reschunk " + std::string(cmd) + ": error: unknown flag '--output'; did you mean --out? (see --help)\n");
  }
  EXPECT_EQ(run_reschunk(t, {"inspect", "--output", "x"}).output, "reschunk inspect: error: unknown flag '--output' (see --help)\n");
  EXPECT_EQ(run_reschunk(t, {"predict", "--inptu", "a"}).output,
            "reschunk predict: error: unknown flag '--inptu'; did you mean --input? (see --help)\n");
  EXPECT_EQ(run_reschunk(t, {"train", "--memory-limt", "1"}).output,
            "reschunk train: error: unknown flag '--memory-limt'; did you mean --memory-limit? (see --help)\n");
  // Nothing within max(2, half the name) edits: no suggestion.
  EXPECT_EQ(run_reschunk(t, {"fk", "--zzzzzzzz", "1"}).output, "reschunk fk: error: unknown flag '--zzzzzzzz' (see --help)\n");
  EXPECT_EQ(run_reschunk(t, {"predict", "--input"}).output, "reschunk predict: error: flag --input needs a value\n");
}

TEST(FlagsCli, HelpWithoutEmptyDefaultsAndMemoryLimitOnlyForModels) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string predict = run_reschunk(t, {"predict", "--help"}).output;
  EXPECT_EQ(predict.find("(default: )"), std::string::npos) << predict;
  // The default ends its own text; the output rule of every output flag follows (Flags::add_output).
  EXPECT_NE(predict.find("none with --hold-out) (- or /dev/stdout = standard output; a symbolic link is written through; a folder, FIFO "
                         "or socket is refused)\n"), std::string::npos) << predict;
  EXPECT_NE(predict.find("--memory-limit"), std::string::npos) << predict;
  for (const char* cmd : {"fk", "inspect", "convert"}) {
    const auto r = run_reschunk(t, {cmd, "--help"});
    EXPECT_EQ(r.output.find("memory-limit"), std::string::npos) << cmd << ": " << r.output;
    EXPECT_EQ(r.output.find("(default: )"), std::string::npos) << cmd << ": " << r.output;
  }
  EXPECT_EQ(run_reschunk(t, {"fk", "--memory-limit", "1"}).status, 2);
  const auto top = run_reschunk(t, {"--help"});
  EXPECT_NE(top.output.find("to BVH, expmap text or CSV"), std::string::npos) << top.output;
}

TEST(FlagsCli, FkWritesTheCsvToStdoutWithoutOut) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string bvh = t.write("t.bvh",
                                  "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n"
                                  "  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3\n");
  const auto fk = run_reschunk(t, {"fk", "--bvh", bvh});
  EXPECT_EQ(fk.status, 0) << fk.output;
  EXPECT_EQ(fk.output, "# frame rate: 2 Hz\nframe,joint,x,y,z\n0,Hips,1,2,3\n");
}

}  // namespace
}  // namespace rc::testing

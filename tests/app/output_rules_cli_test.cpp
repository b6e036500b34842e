// The command line's output rules (io/atomic_file.hpp, app/motion_output.hpp) and what the
// project writes being readable by its own readers: outputs checked before any work, special
// files refused, links written through, one format rule for every motion writer, non-finite
// results blamed on their cause, nothing written by a refused command.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "app/motion_cli.hpp"
#include "motion/csv_motion.hpp"

namespace rc::testing {
namespace {

namespace fs = std::filesystem;

std::string expmap_frames(int frames) {
  std::string s;
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < 99; ++k) {
      if (k) s += ',';
      s += std::to_string(0.001 * (f + k));
    }
    s += "\n";
  }
  return s;
}

bool one_line(const std::string& output) { return output.find('\n') == output.size() - 1; }

// Every output is checked before the command reads its inputs: the inputs below do not exist,
// and the refusal names the output.
TEST(OutputRulesCli, FolderOrFifoOutputIsRefusedBeforeAnyWork) {
  RC_REQUIRE_BINARY();
  TempDir t;
  fs::create_directories(t.file("folder"));
  ASSERT_EQ(::mkfifo(t.file("fifo").c_str(), 0600), 0);
  const std::vector<std::vector<std::string>> cases = {
      {"predict", "--checkpoint", t.file("no.ckpt"), "--input", t.file("no.txt"), "--out", t.file("folder")},
      {"predict", "--checkpoint", t.file("no.ckpt"), "--input", t.file("no.txt"), "--figure", t.file("folder")},
      {"convert", "--in", t.file("no.txt"), "--out", t.file("folder")},
      {"fk", "--bvh", t.file("no.bvh"), "--out", t.file("fifo")},
      {"export", "--checkpoint", t.file("no.ckpt"), "--out", t.file("fifo")},
      {"import", "--tns", t.file("no.tns"), "--out", t.file("folder")},
      {"render", "--bvh", t.file("no.bvh"), "--out", t.file("folder")},
      {"eval", "--data", t.file("no_data"), "--json", t.file("folder")},
  };
  for (const auto& args : cases) {
    const CliResult r = run_reschunk(t, args);
    EXPECT_EQ(r.status, 2) << args[0] << ": " << r.output;
    EXPECT_TRUE(one_line(r.output)) << r.output;
    const bool named = r.output.find("is a folder") != std::string::npos || r.output.find("is a FIFO") != std::string::npos;
    EXPECT_TRUE(named) << args[0] << ": " << r.output;
  }
  EXPECT_EQ(fs::status(t.file("fifo")).type(), fs::file_type::fifo);
  EXPECT_TRUE(fs::is_directory(t.file("folder")));
}

// A link is written through to its target and stays a link; "-" is standard output; a 250-byte
// name (legal: NAME_MAX is 255) is written.
TEST(OutputRulesCli, LinksStdoutAndLongNames) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string in = t.write("clip.txt", expmap_frames(3));
  fs::create_directories(t.file("real"));
  fs::create_symlink("real/target.csv", t.file("link.csv"));
  CliResult r = run_reschunk(t, {"convert", "--in", in, "--out", t.file("link.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_symlink(t.file("link.csv")));
  EXPECT_EQ(motion::read_csv_motion(t.file("real/target.csv")).rows, 3);

  r = run_reschunk(t, {"convert", "--in", in, "--out", "-"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("# frame rate: 50 Hz\nroot_x,root_y,root_z,Hips_rx", 0), 0u) << r.output.substr(0, 200);  // the CSV alone, from its first byte

  const std::string long_name = t.file(std::string(246, 'n') + ".csv");
  r = run_reschunk(t, {"convert", "--in", in, "--out", long_name});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(motion::read_csv_motion(long_name).rows, 3);
}

// predict and convert apply one rule: the extension names the format, another one is refused
// with the list (convert also takes --to), and nothing is written.
TEST(OutputRulesCli, UnknownOutputExtensionIsRefusedByEveryMotionWriter) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string in = t.write("clip.txt", expmap_frames(3));
  for (const std::string cmd : {"predict", "convert"}) {
    const CliResult r = cmd == "predict" ? run_reschunk(t, {"predict", "--checkpoint", t.file("no.ckpt"), "--input", in, "--out", t.file("x.dat")})
                                         : run_reschunk(t, {"convert", "--in", in, "--out", t.file("x.dat")});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("cannot tell the output format from the extension, expected .bvh, .txt (expmap text) or .csv"),
              std::string::npos) << cmd << ": " << r.output;
    EXPECT_FALSE(fs::exists(t.file("x.dat"))) << cmd;
  }
}

// A clip of 0 frames: convert refuses it instead of writing a file its own readers refuse.
TEST(OutputRulesCli, ConvertRefusesAZeroFrameClip) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string bvh = t.write("empty.bvh",
                                  "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                                  "Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 0\nFrame Time: 0.02\n");
  for (const char* out : {"empty.txt", "empty.csv", "again.bvh"}) {
    const CliResult r = run_reschunk(t, {"convert", "--in", bvh, "--out", t.file(out)});
    EXPECT_EQ(r.status, 2) << out << ": " << r.output;
    EXPECT_NE(r.output.find("0 frames"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(t.file(out))) << out;
  }
}

// fk writes no inf positions and no control bytes of joint names into its CSV.
TEST(OutputRulesCli, FkRefusesNonFinitePositionsAndUnprintableNames) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string huge = t.write("huge.bvh",
                                   "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n  JOINT Spine\n  {\n"
                                   "    OFFSET 1e308 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 1 0\n"
                                   "    }\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.02\n1e308 0 0 0 0 0\n");
  CliResult r = run_reschunk(t, {"fk", "--bvh", huge, "--out", t.file("huge.csv")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(one_line(r.output)) << r.output;
  EXPECT_FALSE(fs::exists(t.file("huge.csv")));
  std::string text = "HIERARCHY\nROOT Hi";
  text += '\x01';
  text += "ps\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\n"
          "Frames: 1\nFrame Time: 0.02\n0 0 0\n";
  const std::string odd = t.write("odd.bvh", text);
  r = run_reschunk(t, {"fk", "--bvh", odd, "--out", t.file("odd.csv")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output.find('\x01'), std::string::npos);
  EXPECT_FALSE(fs::exists(t.file("odd.csv")));
}

// export --format c-array refuses a name that would not compile, before reading the checkpoint.
TEST(OutputRulesCli, CArraySymbolIsCheckedFirst) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const CliResult r = run_reschunk(t, {"export", "--checkpoint", t.file("no.ckpt"), "--format", "c-array", "--symbol", "int", "--out",
                                       t.file("m.c")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("int is a C keyword"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(t.file("m.c")));
}

// eval --actions walking,walking would average walking twice: refused, before the data is read.
TEST(OutputRulesCli, EvalRefusesAnActionNamedTwice) {
  RC_REQUIRE_BINARY();
  TempDir t;
  CliResult r = run_reschunk(t, {"eval", "--data", t.file("no_data"), "--actions", "walking,eating,walking"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--actions names 'walking' twice"), std::string::npos) << r.output;
  r = run_reschunk(t, {"eval", "--data", t.file("no_data"), "--metric", "euler,euler"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--metric names 'euler' twice"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rc::testing

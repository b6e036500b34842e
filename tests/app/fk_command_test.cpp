// Tests for src/app/fk_command.cpp: `reschunk fk --bvh FILE --out positions.csv` writes what the
// library function writes, refuses bad input with status 2 and leaves no output file then.
#include <gtest/gtest.h>

#include <cstdio>

#include "app/motion_cli.hpp"
#include "motion/bvh.hpp"

namespace rc::motion {
namespace {

using rc::testing::TempDir;

const char* kTiny =
    "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    " JOINT Spine\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.5\n0 0 0 0 0 0 0 0 0\n1 2 3 90 0 0 0 0 0\n0 0 0 0 0 0 0 0 45\n";

TEST(FkCommand, WritesTheLibraryCsv) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string in = t.write("tiny.bvh", kTiny);
  const std::string out = t.file("pos.csv"), ref = t.file("ref.csv");
  const auto r = rc::testing::run_reschunk(t, {"fk", "--bvh", in, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  write_bvh_positions_csv(parse_bvh(kTiny, "tiny"), ref);
  const std::string got = rc::testing::read_all(out);
  EXPECT_EQ(got, rc::testing::read_all(ref));
  // Hand check: frame 1 turns the root 90 degrees about z, so the spine (0,1,0) ends at (1-1, 2, 3).
  EXPECT_NE(got.find("1,Hips,1,2,3\n"), std::string::npos) << got;
  EXPECT_NE(got.find("1,Spine,0,2,3\n"), std::string::npos) << got;
  EXPECT_EQ(got.rfind("# frame rate: 2 Hz\nframe,joint,x,y,z\n", 0), 0u) << got;  // kTiny's Frame Time is 0.5 s
}

// `reschunk fk` of the shared BVH file data/bvh/NAME into `text` (a void function for ASSERT_).
void shared_file_positions(const std::string& name, std::string& text) {
  const std::string in = rc::testing::shared_dir() + "/data/bvh/" + name;
  RC_REQUIRE_PATH(in);
  TempDir t;
  const std::string out = t.file("pos.csv");
  const auto r = rc::testing::run_reschunk(t, {"fk", "--bvh", in, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  text = rc::testing::read_all(out);
}

TEST(FkCommand, RealFileRowCount) {
  RC_REQUIRE_BINARY();
  std::string text;
  ASSERT_NO_FATAL_FAILURE(shared_file_positions("131_01.bvh", text));
  if (IsSkipped()) return;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + 994 * 31);  // the rate line, the header, the rows
}

// docs/skeletons.md "BVH skeletons", Check, through the program: frame 0 of sample.bvh has the hips
// at height 38.57 (position channels replace the OFFSET; adding them gave 76.6).
TEST(FkCommand, SampleFileHipsHeight) {
  RC_REQUIRE_BINARY();
  std::string text;
  ASSERT_NO_FATAL_FAILURE(shared_file_positions("sample.bvh", text));
  if (IsSkipped()) return;
  const size_t row = text.find("\n0,Hips,");
  ASSERT_NE(row, std::string::npos);
  double x = 0, y = 0, z = 0;
  ASSERT_EQ(std::sscanf(text.c_str() + row + 8, "%lf,%lf,%lf", &x, &y, &z), 3);
  EXPECT_NEAR(y, 38.57, 0.005);
  EXPECT_NEAR(x, 17.95, 0.005);
}

TEST(FkCommand, BadInputFailsWithoutOutput) {
  RC_REQUIRE_BINARY();
  TempDir t;
  std::string bad = kTiny;
  bad.replace(bad.find("0 0 0 0 0 0 0 0 45"), 18, "0 0 0 0 0 0 0 0");
  const std::string in = t.write("bad.bvh", bad);
  const std::string out = t.file("pos.csv");
  const auto r = rc::testing::run_reschunk(t, {"fk", "--bvh", in, "--out", out});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(in + ":21:16:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected 9 values on motion line 3, found 8"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Without --out (CSV to stdout) the same error, and nothing but the error is printed.
  const auto m = rc::testing::run_reschunk(t, {"fk", "--bvh", in});
  EXPECT_EQ(m.status, 2);
  EXPECT_EQ(m.output.find("reschunk fk: error: " + in + ":21:16:"), 0u) << m.output;
  EXPECT_EQ(m.output.find("frame,joint"), std::string::npos) << m.output;
}

}  // namespace
}  // namespace rc::motion

// Tests for src/app/convert_command.cpp and src/app/inspect_command.cpp: BVH -> expmap text and
// CSV, expmap text -> CSV -> expmap text losslessly, inspect's summary, and refusals.
#include <gtest/gtest.h>

#include "app/motion_cli.hpp"
#include "motion/clip.hpp"

namespace rc::motion {
namespace {

using rc::testing::TempDir;

TEST(ConvertCommand, ExpmapTextToCsvAndBackIsLossless) {
  RC_REQUIRE_BINARY();
  TempDir t;
  std::string text;
  for (int f = 0; f < 4; ++f) {
    for (int k = 0; k < 99; ++k) {
      if (k) text += ',';
      text += std::to_string(0.0123456789 * (f * 99 + k) - 1.5);
    }
    text += "\n";
  }
  const std::string in = t.write("clip.txt", text);
  const std::string csv = t.file("clip.csv"), back = t.file("back.txt");
  auto r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", csv});
  ASSERT_EQ(r.status, 0) << r.output;
  const CsvTable table = read_csv_motion(csv);
  EXPECT_EQ(table.columns[3], "Hips_rx");
  EXPECT_EQ(table.rows, 4);
  r = rc::testing::run_reschunk(t, {"convert", "--in", csv, "--out", back});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_expmap_text(back, 99).data, read_expmap_text(in, 99).data);
  // --to overrides the extension.
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("x.dat"), "--to", "csv"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_csv_motion(t.file("x.dat")).columns.size(), 99u);
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("y.txt"), "--to", "json"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("expmap or csv"), std::string::npos) << r.output;
}

TEST(ConvertCommand, BvhToExpmapMatchesTheLibrary) {
  RC_REQUIRE_BINARY();
  const std::string in = rc::testing::shared_dir() + "/data/bvh/131_01.bvh";
  RC_REQUIRE_PATH(in);
  TempDir t;
  const std::string out = t.file("131.txt");
  const auto r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const ExpmapSequence got = read_expmap_text(out, 96);
  EXPECT_EQ(got.frames, 994);
  EXPECT_EQ(got.data, clip_to_expmap(load_clip(in)).data);
}

TEST(InspectCommand, SummarisesEachFormat) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string txt = t.write("a.txt", "1,2,3,0.5,0,0\n1,2,4,nan,0,0\n");
  auto r = rc::testing::run_reschunk(t, {"inspect", txt});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frames: 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("non-finite values: 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[1, 4]"), std::string::npos) << r.output;  // root position range
  const std::string bvh = rc::testing::shared_dir() + "/data/bvh/sample.bvh";
  RC_REQUIRE_PATH(bvh);
  r = rc::testing::run_reschunk(t, {"inspect", bvh});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("joints: 19 (+5 End Sites)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frames: 743"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("non-finite values: 0"), std::string::npos) << r.output;
  const std::string bad = t.write("b.txt", "1,2\n1,x\n");
  r = rc::testing::run_reschunk(t, {"inspect", bad});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(bad + ":2"), std::string::npos) << r.output;
  r = rc::testing::run_reschunk(t, {"inspect", t.file("c.xyz")});
  EXPECT_EQ(r.status, 2);
}

}  // namespace
}  // namespace rc::motion

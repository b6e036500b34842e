// `reschunk render --bvh FILE`: a figure of the user's own clip (any skeleton, any frame rate),
// refusals with status 2 and no output file. The --model path is tested with a checkpoint in
// predict_command_test.cpp.
#include <gtest/gtest.h>

#include "app/motion_cli.hpp"

namespace rc::testing {
namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(RenderCommand, BvhClipOfAnySkeletonAndFigureFormats) {
  RC_REQUIRE_BINARY();
  const std::string in = shared_dir() + "/data/bvh/sample.bvh";  // 19 joints, 30 Hz
  RC_REQUIRE_PATH(in);
  TempDir t;
  CliResult r = run_reschunk(t, {"render", "--bvh", in, "--out", t.file("s.svg"), "--observed", "4"});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string svg = read_all(t.file("s.svg"));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  // Four observed columns in one row named for what it shows; no future column, no legend entry
  // for colours that are not drawn.
  EXPECT_EQ(count(svg, "data-phase=\"observed\""), 4u) << svg.substr(0, 400);
  EXPECT_EQ(count(svg, "data-phase=\"future\""), 0u);
  EXPECT_EQ(count(svg, "class=\"row-label\""), 1u);
  EXPECT_NE(svg.find(">the clip, 0 ms = its last frame<"), std::string::npos);
  EXPECT_EQ(svg.find(">prediction<"), std::string::npos);
  EXPECT_EQ(svg.find(">ground truth<"), std::string::npos);
  EXPECT_NE(svg.find(">darker: right side, lighter: left side<"), std::string::npos);
  EXPECT_NE(svg.find("-480 ms"), std::string::npos);
  EXPECT_NE(svg.find("sample.bvh: the last frames of the clip (743 frames at"), std::string::npos);
  // Refusals leave no file.
  EXPECT_TRUE(refused_with(t, {"render", "--bvh", in, "--out", t.file("bad.svg"), "--every-ms", "50"}, "multiple of 40"));
  const std::string broken = t.write("broken.bvh", "HIERARCHY\nROOT A\n{\n OFFSET 0 0\n}\n");
  EXPECT_TRUE(refused_with(t, {"render", "--bvh", broken, "--out", t.file("bad.svg")},
                           broken + ":5:1: expected a finite number (OFFSET component), found '}'"));
  EXPECT_FALSE(std::filesystem::exists(t.file("bad.svg")));
  // The animated page plays every frame of the clip at its rate.
  r = run_reschunk(t, {"render", "--bvh", in, "--out", t.file("s.html")});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string page = read_all(t.file("s.html"));
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("\"frames\":743,"), std::string::npos);
  EXPECT_NE(page.find("<figcaption>the clip</figcaption>"), std::string::npos);
  // The output's extension picks the format; any other is refused before any work, and a raster
  // name says how to get one.
  r = run_reschunk(t, {"render", "--bvh", in, "--out", t.file("s.png")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("a figure is written as .svg (still) or .html (animated page)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rsvg-convert -f png -o " + t.file("s.png") + " " + t.file("s.svg")), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(t.file("s.png")));
  r = run_reschunk(t, {"render", "--bvh", t.file("missing.bvh"), "--out", t.file("s.dat")});  // refused before the input is read
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--out " + t.file("s.dat") + ": a figure is written as .svg"), std::string::npos) << r.output;
  r = run_reschunk(t, {"render", "--bvh", in, "--out", t.file("upper.SVG")});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_all(t.file("upper.SVG")).rfind("<?xml", 0), 0u);
}

}  // namespace
}  // namespace rc::testing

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

TEST(RenderCommand, BvhClipOfAnySkeleton) {
  RC_REQUIRE_BINARY();
  const std::string in = shared_dir() + "/data/bvh/sample.bvh";  // 19 joints, 30 Hz
  RC_REQUIRE_PATH(in);
  TempDir t;
  CliResult r = run_reschunk(t, {"render", "--bvh", in, "--out", t.file("s.svg"), "--observed", "4"});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string svg = read_all(t.file("s.svg"));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  // Four observed columns, each drawn in both rows; no future column without a model.
  EXPECT_EQ(count(svg, "data-phase=\"observed\""), 8u) << svg.substr(0, 400);
  EXPECT_EQ(count(svg, "data-phase=\"future\""), 0u);
  EXPECT_NE(svg.find("-480 ms"), std::string::npos);
  EXPECT_NE(svg.find("sample.bvh: the last frames of the clip (743 frames at"), std::string::npos);
  // Refusals leave no file.
  r = run_reschunk(t, {"render", "--bvh", in, "--out", t.file("bad.svg"), "--every-ms", "50"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("multiple of 40"), std::string::npos) << r.output;
  const std::string broken = t.write("broken.bvh", "HIERARCHY\nROOT A\n{\n OFFSET 0 0\n}\n");
  r = run_reschunk(t, {"render", "--bvh", broken, "--out", t.file("bad.svg")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(broken + ":5:1: expected a finite number (OFFSET component), found '}'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(t.file("bad.svg")));
}

}  // namespace
}  // namespace rc::testing

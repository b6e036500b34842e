// Every command that reads BVH reads what Blender's exporter writes: the CMU walk re-exported
// by Blender 3.4 (tests/motion/blender/README.md), whose constant position channels carry
// float32 noise (`LHipJoint` 0 offset printed -0.000013 .. 0.000267).
#include <gtest/gtest.h>

#include "app/motion_cli.hpp"

namespace rc::testing {
namespace {

const std::string& exported() {
  static const std::string p = source_dir() + "/tests/motion/blender/cmu_walking_25hz_blender.bvh";
  return p;
}

TEST(BlenderBvhCli, ConvertFkAndInspectReadIt) {
  RC_REQUIRE_BINARY();
  TempDir t;
  for (const char* out : {"w.txt", "w.csv", "w.bvh"}) {
    const auto r = run_reschunk(t, {"convert", "--in", exported(), "--out", t.file(out)});
    EXPECT_EQ(r.status, 0) << out << ": " << r.output;
    EXPECT_NE(r.output.find("25 frames x 38 joints"), std::string::npos) << r.output;
  }
  const auto fk = run_reschunk(t, {"fk", "--bvh", exported(), "--out", t.file("p.csv")});
  EXPECT_EQ(fk.status, 0) << fk.output;
  const auto in = run_reschunk(t, {"inspect", exported()});
  EXPECT_EQ(in.status, 0) << in.output;
  EXPECT_NE(in.output.find("frames: 25"), std::string::npos) << in.output;
}

TEST(BlenderBvhCli, PredictAndRenderReadIt) {
  RC_REQUIRE_BINARY();
  const std::string model = source_dir() + "/docs/models/cmu.rcb";
  TempDir t;
  const auto p = run_reschunk(t, {"predict", "--checkpoint", model, "--input", exported(), "--out", t.file("pred.bvh")});
  EXPECT_EQ(p.status, 0) << p.output;
  EXPECT_NE(p.output.find("frame 26"), std::string::npos) << p.output;
  const auto r = run_reschunk(t, {"render", "--bvh", exported(), "--model", model, "--out", t.file("fig.svg")});
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
}  // namespace rc::testing

// What a BVH file implies, bounded before anything is allocated (motion/bvh.hpp): joints and End
// Sites x frames against kMaxBvhJointFrames, the Frame Time against its range, and the fk CSV
// against the size the project's readers accept.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "motion/bvh.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/temp_dir.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;

// A root with one rotation channel and `joints - 1` channel-less children, `frames` frames of
// "0" (the whole motion: one value per frame) and the given frame time.
std::string flat_bvh(int joints, int64_t frames, const std::string& frame_time = "0.04") {
  std::string s = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 1; j < joints; ++j) s += "JOINT j\n{\nOFFSET 0 0 0\n}\n";
  s += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: " + frame_time + "\n";
  s.reserve(s.size() + 2 * static_cast<size_t>(frames));
  for (int64_t f = 0; f < frames; ++f) s += "0\n";
  return s;
}

TEST(BvhLimits, JointsTimesFramesBoundedBeforeAllocation) {
  // The reported file: 10,000 joints x 200,000 frames in 0.4 MB (one value per frame) would be
  // 2e9 positions; refused at the Frames line, naming the product and the limit.
  const int frames_line = 8 + 4 * (kMaxBvhJoints - 1);  // 5 lines of root, 4 per joint, "}", MOTION
  EXPECT_TRUE(fails_with([&] { parse_bvh(flat_bvh(kMaxBvhJoints, 200000), "big.bvh"); },
                         {"big.bvh:" + std::to_string(frames_line) + ":", "Frames: 200000 x 10000 joints and End Sites",
                          "at most 16777216 joint-frames"}));
  // At the limit: 4096 points x 4096 frames = 2^24 is read, one frame more is not.
  static_assert(kMaxBvhJointFrames == (uint64_t{1} << 24));
  const BvhFile at = parse_bvh(flat_bvh(4096, 4096), "at.bvh");
  EXPECT_EQ(at.frames, 4096);
  EXPECT_EQ(at.joints.size(), 4096u);
  EXPECT_TRUE(fails_with([&] { parse_bvh(flat_bvh(4096, 4097), "over.bvh"); }, {"Frames: 4097 x 4096", "joint-frames"}));
  // End Sites count as points (FK computes their positions too).
  std::string sites = flat_bvh(4096, 4096);
  const std::string leaf = "JOINT j\n{\nOFFSET 0 0 0\n}\n";
  sites.replace(sites.find(leaf), leaf.size(), "JOINT j\n{\nOFFSET 0 0 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n");
  EXPECT_TRUE(fails_with([&] { parse_bvh(sites, "sites.bvh"); }, {"Frames: 4096 x 4097", "joint-frames"}));
}

TEST(BvhLimits, FrameTimeOutsideItsRangeRefused) {
  // 5e-324 and 1e-300 made 1 / frame_time overflow the frame rate (render --bvh: exit 3).
  for (const char* ft : {"5e-324", "1e-300", "9.99e-7", "3600.001", "1e300", "0", "-0.04"})
    EXPECT_TRUE(fails_with([&] { parse_bvh(flat_bvh(2, 2, ft), "t.bvh"); }, {"t.bvh:13:", "frame time in seconds from 1e-06 to 3600"}))
        << ft;
  EXPECT_EQ(parse_bvh(flat_bvh(2, 2, "1e-6"), "t.bvh").frame_time, 1e-6);
  EXPECT_EQ(parse_bvh(flat_bvh(2, 2, "3600"), "t.bvh").frame_time, 3600.0);
  // The writer refuses what the reader would refuse.
  BvhFile b = parse_bvh(flat_bvh(2, 2), "t.bvh");
  b.frame_time = 1e-7;
  EXPECT_TRUE(fails_with([&] { format_bvh(b, "w.bvh"); }, {"w.bvh", "frame time 1e-07 s, expected 1e-06 to 3600 s"}));
}

TEST(BvhLimits, PositionsCsvAboveTheReadersLimitRefusedBeforeWriting) {
  // 1,000 frames of 40 joints with 60 kB names: a 2.4 GB CSV (above the 2 GiB input limit).
  BvhFile b = parse_bvh(flat_bvh(40, 1000), "n.bvh");
  for (BvhJoint& j : b.joints) j.name = std::string(60000, 'n');
  testing::TempDir dir;
  const std::string out = dir.file("p.csv");
  EXPECT_TRUE(fails_with([&] { write_bvh_positions_csv(b, out); }, {"p.csv", "1000 frames of 40 joints", "bytes the readers accept"}));
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace rc::motion

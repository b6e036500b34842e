// BVH read as Blender's importer reads it: bvh_fk against the joint positions Blender 3.4's own
// importer computed for the fixtures in tests/motion/blender/ (README.md there; computed by
// data_tools/blender_bvh_positions.py), and Blender's exported file read as a clip.
//
// Tolerance: Blender poses bones in float32 (spacing 2^-24 = 6e-8 relative) through a chain of
// up to ~10 joint transforms, and the CSV prints %.6f (5e-7). A position of a file whose
// coordinates reach M units is then within 1e-6 + 1e-6 M of the exact value (16 float32 roundings
// of numbers up to M; measured: 3.96e-4 on the CMU files, M = 1875, i.e. 2.1e-7 M). A wrong
// reading rule is off by whole offsets (5 units on the partial-channel file, ~1000 for an
// unscaled CMU root).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <tuple>

#include "motion/bvh.hpp"
#include "motion/clip.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

std::string fixture(const std::string& name) { return rc::testing::source_dir() + "/tests/motion/blender/" + name; }

using Key = std::tuple<std::string, int64_t, std::string>;  // file, frame, joint

std::map<Key, Vec3> blender_positions() {
  std::ifstream in(fixture("blender_positions.csv"));
  std::map<Key, Vec3> out;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "file,frame,joint,x,y,z");
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string file, frame, joint, x, y, z;
    std::getline(ss, file, ',');
    std::getline(ss, frame, ',');
    std::getline(ss, joint, ',');
    std::getline(ss, x, ',');
    std::getline(ss, y, ',');
    std::getline(ss, z, ',');
    out[{file, std::stoll(frame), joint}] = {std::stod(x), std::stod(y), std::stod(z)};
  }
  return out;
}

struct Comparison {
  double worst = 0.0;      // largest coordinate difference from Blender's
  double magnitude = 0.0;  // largest |coordinate| of the file's positions (M)
  int64_t compared = 0;
};

// Every joint of every frame of `name` against Blender's position of the bone of that name.
Comparison compare_with_blender(const std::string& name) {
  static const std::map<Key, Vec3> blender = blender_positions();
  const BvhFile b = read_bvh(fixture(name));
  Comparison c;
  for (int64_t f = 0; f < b.frames; ++f) {
    const std::vector<Vec3> p = bvh_fk(b, f);
    for (size_t j = 0; j < p.size(); ++j) {
      const auto it = blender.find({name, f, b.joints[j].name});
      EXPECT_NE(it, blender.end()) << name << " frame " << f << " joint " << b.joints[j].name;
      if (it == blender.end()) continue;
      for (size_t k = 0; k < 3; ++k) {
        c.worst = std::max(c.worst, std::fabs(p[j][k] - it->second[k]));
        c.magnitude = std::max(c.magnitude, std::fabs(p[j][k]));
      }
      ++c.compared;
    }
  }
  return c;
}

void expect_as_blender(const std::string& name, int64_t rows) {
  const Comparison c = compare_with_blender(name);
  EXPECT_EQ(c.compared, rows) << name;
  EXPECT_LE(c.worst, 1e-6 + 1e-6 * c.magnitude) << name;
  std::cout << name << ": " << c.compared << " positions, worst difference from Blender " << c.worst << " (largest coordinate "
            << c.magnitude << ")\n";
}

// The CMU walk as `reschunk convert` writes it (25 frames at 25 Hz, 38 joints).
TEST(BvhBlender, ProjectWrittenCmuWalkAsBlenderPlacesIt) { expect_as_blender("cmu_walking_25hz.bvh", 25 * 38); }

// The same walk re-exported by Blender's exporter: position channels on its unconnected bones
// with float32 noise, its own joint order, %.6f.
TEST(BvhBlender, BlenderExportedCmuWalkAsBlenderPlacesIt) { expect_as_blender("cmu_walking_25hz_blender.bvh", 25 * 38); }

// OFFSET 5 10 2 with only `Yposition` (12) under a root at (0, 90, 0): Blender places the joint
// at (0, 102, 0), an axis without a channel at 0, not at the OFFSET's (5, 102, 2). The file also
// has a joint with Zposition/Xposition interleaved with rotations and a ZXY rotation order.
TEST(BvhBlender, PartialPositionChannelsAsBlenderPlacesThem) {
  expect_as_blender("partial_position_channels.bvh", 3 * 4);
  const BvhFile b = read_bvh(fixture("partial_position_channels.bvh"));
  const Vec3 chest = bvh_fk(b, 0)[static_cast<size_t>(b.find("Chest"))];
  EXPECT_EQ(chest, (Vec3{0, 102, 0}));
}

// Blender's export reads as the CMU clip it came from: the noise on its constant position
// channels is constant, the root translation is the expmap file's (the CMU names divide the
// written root by 70 again), and the rotations give the same positions.
TEST(BvhBlender, BlenderExportReadsAsTheCmuClip) {
  const Clip mine = clip_from_bvh(read_bvh(fixture("cmu_walking_25hz.bvh")));
  const Clip theirs = clip_from_bvh(read_bvh(fixture("cmu_walking_25hz_blender.bvh")));
  ASSERT_EQ(theirs.frames, 25);
  EXPECT_EQ(theirs.fps, 25.0);
  EXPECT_EQ(theirs.skeleton.root_scale, 70.0);
  ASSERT_EQ(theirs.skeleton.names, mine.skeleton.names);  // Blender keeps the depth-first order here
  double root = 0.0;
  for (int64_t f = 0; f < theirs.frames; ++f)
    for (size_t k = 0; k < 3; ++k)
      root = std::max(root, std::fabs(theirs.root_position[static_cast<size_t>(f)][k] - mine.root_position[static_cast<size_t>(f)][k]));
  // %.6f of a root position up to 1257 units, divided by 70: 5e-7 / 70 plus float32's 1.2e-4 / 70.
  EXPECT_LT(root, 2e-6);
  // Frame 0 of the expmap file the fixture was written from: root (4.3995, 17.6965, 6.7456).
  EXPECT_NEAR(theirs.root_position[0][1], 17.6965, 2e-6);
}

}  // namespace
}  // namespace rc::motion

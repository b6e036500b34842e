// Synthetic motion: deterministic per seed, unseen motion for another seed, smooth and bounded,
// and its FK keeps every bone length equal to the skeleton offset (known geometry).
#include "train/synthetic_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "run/fixed_groups.hpp"

namespace rc::train {
namespace {

TEST(SyntheticMotion, DeterministicAndSeedDependent) {
  SyntheticOptions o;
  o.sequences = 3;
  o.frames = 60;
  o.seed = 5;
  const auto a = make_synthetic_motion(o);
  const auto b = make_synthetic_motion(o);
  o.seed = 6;
  const auto c = make_synthetic_motion(o);
  ASSERT_EQ(a.sequences.size(), 3u);
  EXPECT_EQ(a.channels, 33);
  EXPECT_EQ(a.sequences[0].frames, 60);
  EXPECT_EQ(a.sequences[1].data, b.sequences[1].data);
  EXPECT_NE(a.sequences[1].data, c.sequences[1].data);
  EXPECT_NE(a.sequences[0].data, a.sequences[1].data);
}

TEST(SyntheticMotion, SmoothBoundedAndMoving) {
  SyntheticOptions o;
  o.sequences = 4;
  o.frames = 100;
  const auto set = make_synthetic_motion(o);
  for (const auto& s : set.sequences) {
    double max_step = 0, max_abs = 0, spread = 0;
    for (int64_t t = 0; t < s.frames; ++t)
      for (int64_t k = 0; k < s.channels; ++k) {
        max_abs = std::max(max_abs, std::abs(static_cast<double>(s.frame(t)[k])));
        if (t > 0) max_step = std::max(max_step, std::abs(static_cast<double>(s.frame(t)[k] - s.frame(t - 1)[k])));
        spread = std::max(spread, std::abs(static_cast<double>(s.frame(t)[k] - s.frame(0)[k])));
      }
    // Amplitude <= 1.3 * 0.6 plus rest 0.15; per-frame change <= w * 1.6 * A_max (w <= 2 pi 1.5 / 25).
    EXPECT_LT(max_abs, 0.95);
    EXPECT_LT(max_step, 2 * 3.1416 * 1.5 / 25 * 1.6 * 0.6 + 1e-6);
    EXPECT_GT(spread, 0.2);  // it really moves
  }
}

TEST(SyntheticMotion, ForwardKinematicsKeepsBoneLengths) {
  SyntheticOptions o;
  o.sequences = 1;
  o.frames = 10;
  const auto set = make_synthetic_motion(o);
  const auto& skel = synthetic_skeleton();
  const auto p = synthetic_positions(set.sequences[0].frame(7));
  ASSERT_EQ(p.size(), 16u);
  EXPECT_EQ(p[0], (motion::Vec3{0, 0, 0}));
  for (int j = 1; j < skel.num_joints(); ++j) {
    const auto& q = p[static_cast<size_t>(skel.parents[static_cast<size_t>(j)])];
    const auto& off = skel.offsets[static_cast<size_t>(j)];
    const double len = std::sqrt(off[0] * off[0] + off[1] * off[1] + off[2] * off[2]);
    const double d = std::sqrt(std::pow(p[j][0] - q[0], 2) + std::pow(p[j][1] - q[1], 2) + std::pow(p[j][2] - q[2], 2));
    // The field's expmap formula shortens the axis by |r|/(|r| + 1.19e-7), so R is orthonormal
    // only to ~1e-7 per level; 1e-6 relative covers the 3-level chains.
    EXPECT_NEAR(d, len, 1e-6 * len) << skel.names[static_cast<size_t>(j)];
  }
  // The rest pose (all rotations zero) puts the head end 600 mm above the hips.
  std::vector<float> zero(33, 0.0f);
  EXPECT_NEAR(synthetic_positions(zero.data())[3][1], 600.0, 1e-9);
}

TEST(FixedGroups, TorsoAndLimbCounts) {
  auto count = [](const std::vector<int>& v, int label) { return std::count(v.begin(), v.end(), label); };
  const auto h = run::limbs_torso_labels(21, "");
  const auto c = run::limbs_torso_labels(24, "");
  const auto s = run::limbs_torso_labels(11, "");
  ASSERT_EQ(h.size(), 21u);
  ASSERT_EQ(c.size(), 24u);
  ASSERT_EQ(s.size(), 11u);
  EXPECT_EQ(count(h, 0), 7);  // Hips, Spine, Spine1, Neck, Head, two shoulders
  EXPECT_EQ(count(c, 0), 9);  // root, hip joint, 6 spine/neck/head, one clavicle
  EXPECT_EQ(count(s, 0), 3);
  EXPECT_EQ(h[0], 0);
  EXPECT_EQ(h[14], 1);  // LeftArm
  EXPECT_THROW(run::limbs_torso_labels(5, "x: "), rc::Error);
}

}  // namespace
}  // namespace rc::train

// Tests for src/motion/fk.cpp (the field's row-vector FK, docs/protocols.md §3b): zero rotations give
// cumulative offsets, a 90-degree rotation of one joint moves exactly its descendants as worked
// out by hand, bone lengths survive random rotations, the root translation shifts everything.
#include "motion/fk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace rc::motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(Fk, ZeroRotationGivesCumulativeOffsetsH36m) {
  const Skeleton& s = h36m_skeleton();
  const std::vector<double> zero(96, 0.0);
  const std::vector<Vec3> p = fk_expmap(s, zero.data());
  ASSERT_EQ(p.size(), 32u);
  EXPECT_EQ(p[0], (Vec3{0, 0, 0}));
  // Hand sums of docs/protocols.md §3b offsets along the chains.
  EXPECT_NEAR(dist(p[3], {-132.948591, -897.101059, 0}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[5], {-132.948591, -897.101059, 162.767078 + 74.999437}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[14], {0, 0.1 + 233.383263 + 257.077681 + 121.134938, 0}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[19], {0, 0.1 + 233.383263 + 257.077681 + 151.034226 + 278.882773 + 251.733451, 0}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[21], {0, 0.1 + 233.383263 + 257.077681 + 151.034226 + 278.882773 + 251.733451, 99.999627}), 0.0, 1e-9);
  // Twins coincide (docs/protocols.md §3b).
  EXPECT_EQ(p[16], p[13]);
  EXPECT_EQ(p[24], p[13]);
  EXPECT_EQ(p[20], p[19]);
}

TEST(Fk, ZeroRotationGivesCumulativeOffsetsCmu) {
  const Skeleton& s = cmu_skeleton();
  const std::vector<double> zero(114, 0.0);
  const std::vector<Vec3> p = fk_expmap(s, zero.data());
  ASSERT_EQ(p.size(), 38u);
  EXPECT_NEAR(dist(p[3], {70 * (1.65674 + 2.5972), 70 * (-1.80282 - 7.13576), 70 * 0.62477}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[23], {70 * (0.01961 + 0.01021 + 3.54205 + 4.86513 + 3.35554), 70 * (2.0545 + 2.06436 + 0.90436),
                           70 * (-0.14112 - 0.05921 - 0.17364)}),
              0.0, 1e-9);
}

TEST(Fk, NinetyDegreesAboutZAtTheRightHip) {
  const Skeleton& s = h36m_skeleton();
  std::vector<double> rot(96, 0.0);
  rot[3 * 1 + 2] = kPi / 2;  // joint 1 (RightUpLeg), expmap (0, 0, pi/2)
  const std::vector<Vec3> p = fk_expmap(s, rot.data());
  const std::vector<double> zero(96, 0.0);
  const std::vector<Vec3> p0 = fk_expmap(s, zero.data());
  // docs/protocols.md §3a: the field's matrix for (0, 0, t) is I + sin(t) c K + (1 - cos t) c^2 K^2 with
  // c = t / (t + eps), i.e. for t = pi/2: [[1-c^2, -c, 0], [c, 1-c^2, 0], [0, 0, 1]] (c -> 1 gives
  // Rz(90)). Row vectors: (x, y, z) * R = (x(1-c^2) + y c, -x c + y(1-c^2), z), so the shin bone
  // (0, -442.894612, 0) turns to about (-442.894612, 0, 0); the toe bone along z is unchanged.
  const double c = (kPi / 2) / (kPi / 2 + 1.1920929e-7);
  const double shin = -442.894612, leg = -442.894612 - 454.206447;
  EXPECT_NEAR(dist(p[1], {-132.948591, 0, 0}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[2], {-132.948591 + shin * c, shin * (1 - c * c), 0}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[3], {-132.948591 + leg * c, leg * (1 - c * c), 0}), 0.0, 1e-9);
  EXPECT_NEAR(dist(p[4], {-132.948591 + leg * c, leg * (1 - c * c), 162.767078}), 0.0, 1e-9);
  // Ignoring the epsilon (c = 1) the same points are off by less than 1e-3 mm.
  EXPECT_NEAR(dist(p[3], {-132.948591 - 442.894612 - 454.206447, 0, 0}), 0.0, 1e-3);
  // Joints that are not descendants of joint 1 do not move.
  for (int j = 6; j < 32; ++j) EXPECT_EQ(p[static_cast<size_t>(j)], p0[static_cast<size_t>(j)]) << j;
}

TEST(Fk, RootRotationRotatesEverything) {
  const Skeleton& s = h36m_skeleton();
  std::vector<double> rot(96, 0.0);
  rot[0] = kPi / 2;  // root about x: (x, y, z) -> (x, z, -y) for row vectors (up to c, see above)
  const std::vector<Vec3> p = fk_expmap(s, rot.data());
  const double c = (kPi / 2) / (kPi / 2 + 1.1920929e-7);
  EXPECT_NEAR(dist(p[3], {-132.948591, -897.101059 * (1 - c * c), 897.101059 * c}), 0.0, 1e-9);
  const std::vector<Vec3> t = fk_expmap(s, rot.data(), Vec3{10, 20, 30});
  for (size_t j = 0; j < 32; ++j) EXPECT_NEAR(dist(t[j], {p[j][0] + 10, p[j][1] + 20, p[j][2] + 30}), 0.0, 1e-9);
}

TEST(Fk, BoneLengthsPreservedUnderRandomRotations) {
  std::mt19937_64 g(21);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Skeleton* s : {&h36m_skeleton(), &cmu_skeleton()}) {
    const size_t n = static_cast<size_t>(s->num_joints());
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> rot(3 * n);
      for (double& v : rot) v = u(g);
      const std::vector<Vec3> p = fk_expmap(*s, rot.data());
      for (size_t j = 1; j < n; ++j) {
        const Vec3& o = s->offsets[j];
        const double len = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        // The field's matrices are rotations up to ~1.2e-7 relative (docs/protocols.md §3a epsilon).
        EXPECT_NEAR(dist(p[j], p[static_cast<size_t>(s->parents[j])]), len, 1e-6 * (len + 1)) << j;
      }
    }
  }
}

}  // namespace
}  // namespace rc::motion

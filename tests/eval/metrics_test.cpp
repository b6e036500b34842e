// Tests for src/eval/metrics.cpp on hand-made frames with known answers: Euler channels of a
// rotation about z, the population-std mask, the joint-position mean over all joints, and the
// reference angle-axis metric (root and unused joints ignored, equivalent rotation vectors equal,
// divisor = full joint count).
#include "eval/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rc::eval {
namespace {

const double kPi = 3.14159265358979323846;

TEST(Metrics, EulerChannelsOfRotationAboutZ) {
  std::vector<double> frame(99, 0.0), out(99, 7.0);
  frame[0] = 5.0;           // root position: zeroed
  frame[3 + 2] = 0.3;       // root orientation: zeroed
  frame[3 + 3 * 4 + 2] = 0.7;  // joint 4: 0.7 rad about z -> R = Rz(0.7)
  euler_channels(frame.data(), 99, out.data());
  for (int d = 0; d < 6; ++d) EXPECT_EQ(out[d], 0.0);
  // R[0][2] = 0: E2 = 0, E1 = atan2(R12, R22) = 0, E3 = atan2(R01, R00) = atan2(-sin, cos) = -0.7.
  EXPECT_NEAR(out[3 + 12], 0.0, 1e-15);
  EXPECT_NEAR(out[3 + 13], 0.0, 1e-15);
  // expmap_to_rotmat_martinez uses k = r / (|r| + 1.19e-7): the angle is 0.7 with a relative
  // error ~ 1.7e-7 in sin/cos terms, hence 1e-6.
  EXPECT_NEAR(out[3 + 14], -0.7, 1e-6);
  EXPECT_NEAR(out[3 + 5], 0.0, 1e-15);  // a zero rotation gives zero angles
}

TEST(Metrics, StdMaskIsPopulationStd) {
  // 4 frames x 3 dims: dim 0 constant, dim 1 std = 1e-4 exactly (not > 1e-4), dim 2 std 2e-4.
  const std::vector<double> f = {1, 1 - 1e-4, 0, 1, 1 + 1e-4, 4e-4, 1, 1 - 1e-4, 0, 1, 1 + 1e-4, 4e-4};
  const std::vector<int> mask = std_mask(f.data(), 4, 3);
  ASSERT_EQ(mask.size(), 1u);
  EXPECT_EQ(mask[0], 2);
  EXPECT_EQ(std_mask(f.data(), 4, 3, 0.5e-4), (std::vector<int>{1, 2}));
}

TEST(Metrics, EulerDistanceUsesMaskOnly) {
  const std::vector<double> a = {0, 3, 0, 9}, b = {0, 0, 4, -100};
  EXPECT_DOUBLE_EQ(euler_distance(a.data(), b.data(), {1, 2}), 5.0);
}

TEST(Metrics, JointPositionsAndMean) {
  const auto& sk = motion::h36m_skeleton();
  std::vector<double> frame(99, 0.0);
  frame[3] = 1.0;  // root orientation: ignored
  const auto rest = positions_root_zeroed(sk, frame.data());
  ASSERT_EQ(rest.size(), 32u);
  EXPECT_NEAR(rest[2][1], -442.894612, 1e-9);  // right knee = hip offset + thigh offset
  EXPECT_NEAR(rest[2][0], -132.948591, 1e-9);
  // Bend joint 2 (right knee) by pi/2 about x: joints 3, 4, 5 move, everything else stays.
  frame[3 + 3 * 2] = kPi / 2;
  const auto bent = positions_root_zeroed(sk, frame.data());
  double moved = 0.0;
  for (int j = 0; j < 32; ++j) {
    const double d = std::hypot(bent[j][0] - rest[j][0], bent[j][1] - rest[j][1], bent[j][2] - rest[j][2]);
    if (j < 3 || j > 5) {
      EXPECT_NEAR(d, 0.0, 1e-9) << j;
    }
    moved += d;
  }
  EXPECT_GT(moved, 100.0);
  EXPECT_NEAR(mean_joint_distance(rest, bent), moved / 32.0, 1e-9);
}

TEST(Metrics, RefAaIgnoresRootAndUnusedJointsAndDividesByAllJoints) {
  const motion::DatasetInfo& info = motion::dataset_info(motion::DatasetId::h36m);
  std::vector<double> gt(99, 0.0), pred(99, 0.0), a(96), b(96);
  pred[3] = 0.5;                 // root orientation
  pred[3 + 3 * 5] = 0.5;         // joint 5 is not a used joint
  pred[3 + 3 * 2 + 1] = 0.3;     // joint 2 (used): |difference| 0.3
  gt[3 + 3 * 7] = 0.1;
  pred[3 + 3 * 7] = 0.5;         // joint 7 (used): |difference| 0.4
  ref_aa_vectors(info, gt.data(), false, a.data());
  ref_aa_vectors(info, pred.data(), true, b.data());
  EXPECT_NEAR(ref_aa_distance(a.data(), b.data(), 32), (0.3 + 0.4) / 32.0, 1e-12);
}

TEST(Metrics, RefAaRoundTripMakesEquivalentVectorsEqual) {
  // (0, 0, 1.5 pi) and (0, 0, -0.5 pi) are the same rotation: the Rodrigues round trip maps both
  // to angle 0.5 pi about -z, so the distance is 0 although the raw vectors differ by 2 pi.
  const motion::DatasetInfo& info = motion::dataset_info(motion::DatasetId::h36m);
  std::vector<double> gt(99, 0.0), pred(99, 0.0), a(96), b(96);
  gt[3 + 3 * 1 + 2] = -0.5 * kPi;
  pred[3 + 3 * 1 + 2] = 1.5 * kPi;
  ref_aa_vectors(info, gt.data(), false, a.data());
  ref_aa_vectors(info, pred.data(), true, b.data());
  EXPECT_NEAR(ref_aa_distance(a.data(), b.data(), 32), 0.0, 1e-12);
  EXPECT_NEAR(a[3 * 1 + 2], -0.5 * kPi, 1e-12);
}

}  // namespace
}  // namespace rc::eval

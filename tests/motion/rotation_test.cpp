// Tests for src/motion/rotation.cpp: Rodrigues round trips (random, near 0, near and exactly
// pi), orthonormality, hand-known matrices for 90-degree rotations, the Martinez formulas of
// docs/protocols.md §3a, quaternion sign handling, BVH Euler sequences and the nearest rotation.
#include "motion/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.hpp"

namespace rc::motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

double max_abs_diff(const Mat3& a, const Mat3& b) {
  double m = 0;
  for (size_t i = 0; i < 9; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}
double max_abs_diff(const Vec3& a, const Vec3& b) {
  double m = 0;
  for (size_t i = 0; i < 3; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}
double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Hand-written elementary rotations (column vectors), independent of axis_rotation().
Mat3 rx(double a) { return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}; }
Mat3 ry(double a) { return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}; }
Mat3 rz(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }

void expect_rotation(const Mat3& r, double tol) {
  EXPECT_LT(max_abs_diff(mat_mul(r, transpose(r)), identity3()), tol);
  EXPECT_NEAR(determinant(r), 1.0, tol);
}

Vec3 random_in_ball(std::mt19937_64& g, double radius) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (true) {
    Vec3 v{u(g), u(g), u(g)};
    if (norm(v) <= 1.0 && norm(v) > 1e-3) return {v[0] * radius, v[1] * radius, v[2] * radius};
  }
}

TEST(Rotation, MatrixHelpers) {
  const Mat3 a{1, 2, 3, 4, 5, 6, 7, 8, 10};
  const Mat3 b{2, 0, 1, 1, 3, 0, 0, 1, 4};
  // a*b by hand: row0 = (1*2+2*1, 2*3+3*1, 1+12) ...
  const Mat3 ab{4, 9, 13, 13, 21, 28, 22, 34, 47};
  EXPECT_EQ(mat_mul(a, b), ab);
  EXPECT_EQ(transpose(a), (Mat3{1, 4, 7, 2, 5, 8, 3, 6, 10}));
  EXPECT_EQ(mat_vec(a, Vec3{1, 0, -1}), (Vec3{-2, -2, -3}));
  EXPECT_EQ(vec_mat(Vec3{1, 0, -1}, a), (Vec3{-6, -6, -7}));  // row vector: v * a = a^T v
  EXPECT_DOUBLE_EQ(determinant(a), -3.0);
}

TEST(Rotation, NinetyDegreesAboutEachAxis) {
  const double h = kPi / 2;
  const Mat3 x90{1, 0, 0, 0, 0, -1, 0, 1, 0};
  const Mat3 y90{0, 0, 1, 0, 1, 0, -1, 0, 0};
  const Mat3 z90{0, -1, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_LT(max_abs_diff(expmap_to_rotmat({h, 0, 0}), x90), 1e-15);
  EXPECT_LT(max_abs_diff(expmap_to_rotmat({0, h, 0}), y90), 1e-15);
  EXPECT_LT(max_abs_diff(expmap_to_rotmat({0, 0, h}), z90), 1e-15);
  // A vector along x rotated 90 degrees about z lands on y.
  const Vec3 v = mat_vec(expmap_to_rotmat({0, 0, h}), {1, 0, 0});
  EXPECT_LT(max_abs_diff(v, Vec3{0, 1, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(rotmat_to_expmap(x90), Vec3{h, 0, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(rotmat_to_expmap(y90), Vec3{0, h, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(rotmat_to_expmap(z90), Vec3{0, 0, h}), 1e-15);
  // 120 degrees about (1,1,1)/sqrt(3) cycles the axes: x -> y -> z -> x.
  const double t = 2 * kPi / 3 / std::sqrt(3.0);
  EXPECT_LT(max_abs_diff(expmap_to_rotmat({t, t, t}), Mat3{0, 0, 1, 1, 0, 0, 0, 1, 0}), 1e-15);
}

TEST(Rotation, RandomRoundTripAndOrthonormality) {
  std::mt19937_64 g(7);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 r = random_in_ball(g, kPi - 1e-6);
    const Mat3 R = expmap_to_rotmat(r);
    expect_rotation(R, 1e-14);
    EXPECT_LT(max_abs_diff(rotmat_to_expmap(R), r), 1e-12) << "i=" << i;
    // Independent check of the matrix: against the elementary rotations for axis-aligned cases
    // is done above; here R must fix its own axis and turn by |r|.
    EXPECT_LT(max_abs_diff(mat_vec(R, r), r), 1e-14);
    EXPECT_NEAR((R[0] + R[4] + R[8] - 1) / 2, std::cos(norm(r)), 1e-14);
  }
  // Large angles: orthonormal, and the inverse gives the equivalent angle in [0, pi].
  for (int i = 0; i < 200; ++i) {
    const Vec3 r = random_in_ball(g, 12.0);
    const Mat3 R = expmap_to_rotmat(r);
    expect_rotation(R, 1e-13);
    const Vec3 back = rotmat_to_expmap(R);
    EXPECT_LE(norm(back), kPi + 1e-12);
    EXPECT_LT(max_abs_diff(expmap_to_rotmat(back), R), 1e-13);
  }
}

TEST(Rotation, NearZeroUsesTaylorTerms) {
  for (double s : {0.0, 1e-300, 1e-12, 1e-9, 1e-6, 9.9e-5, 1.01e-4, 1e-3}) {
    const Vec3 r{s * 0.3, -s * 0.5, s * 0.8};
    const Mat3 R = expmap_to_rotmat(r);
    // Second-order series, exact to O(s^3): I + [r]x + [r]x^2 / 2.
    const double x = r[0], y = r[1], z = r[2];
    const Mat3 series{1 - (y * y + z * z) / 2, -z + x * y / 2,          y + x * z / 2,
                      z + x * y / 2,           1 - (x * x + z * z) / 2, -x + y * z / 2,
                      -y + x * z / 2,          x + y * z / 2,           1 - (x * x + y * y) / 2};
    EXPECT_LT(max_abs_diff(R, series), 1e-16 + s * s * s) << "s=" << s;
    expect_rotation(R, 1e-15);
    const Vec3 back = rotmat_to_expmap(R);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], r[k], 1e-15 * (1 + s * 1e3)) << "s=" << s;
  }
  EXPECT_EQ(rotmat_to_expmap(identity3()), (Vec3{0, 0, 0}));
  EXPECT_EQ(expmap_to_rotmat({0, 0, 0}), identity3());
}

TEST(Rotation, NearPiPicksAxisFromSymmetricPart) {
  std::mt19937_64 g(11);
  for (double d : {1e-3, 1e-6, 1e-9, 1e-12, 0.0}) {
    for (int i = 0; i < 50; ++i) {
      Vec3 axis = random_in_ball(g, 1.0);
      const double n = norm(axis);
      for (double& a : axis) a /= n;
      const double t = kPi - d;
      const Vec3 r{axis[0] * t, axis[1] * t, axis[2] * t};
      const Mat3 R = expmap_to_rotmat(r);
      const Vec3 back = rotmat_to_expmap(R);
      EXPECT_NEAR(norm(back), t, 1e-12);
      if (d >= 1e-6) {
        // The axis sign is determined by the antisymmetric part: the round trip is exact.
        EXPECT_LT(max_abs_diff(back, r), 1e-9) << "d=" << d;
      } else {
        // At (or numerically at) pi, r and -r are the same rotation.
        const Vec3 neg{-r[0], -r[1], -r[2]};
        EXPECT_LT(std::min(max_abs_diff(back, r), max_abs_diff(back, neg)), 1e-7) << "d=" << d;
      }
      EXPECT_LT(max_abs_diff(expmap_to_rotmat(back), R), 1e-13);
    }
  }
}

TEST(Rotation, ExactlyPi) {
  // 180 degrees about x, y, z and a diagonal, given as exact matrices.
  const Mat3 x180{1, 0, 0, 0, -1, 0, 0, 0, -1};
  const Vec3 bx = rotmat_to_expmap(x180);
  EXPECT_NEAR(std::fabs(bx[0]), kPi, 1e-15);
  EXPECT_EQ(bx[1], 0.0);
  EXPECT_EQ(bx[2], 0.0);
  const Mat3 y180{-1, 0, 0, 0, 1, 0, 0, 0, -1};
  EXPECT_NEAR(std::fabs(rotmat_to_expmap(y180)[1]), kPi, 1e-15);
  const Mat3 z180{-1, 0, 0, 0, -1, 0, 0, 0, 1};
  EXPECT_NEAR(std::fabs(rotmat_to_expmap(z180)[2]), kPi, 1e-15);
  // 180 degrees about (1,1,0)/sqrt2: R = 2 k k^T - I.
  const Mat3 d180{0, 1, 0, 1, 0, 0, 0, 0, -1};
  const Vec3 bd = rotmat_to_expmap(d180);
  EXPECT_NEAR(std::fabs(bd[0]), kPi / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(bd[0], bd[1], 1e-15);
  EXPECT_LT(max_abs_diff(expmap_to_rotmat(bd), d180), 1e-15);
}

TEST(Rotation, MartinezFormula) {
  const double eps = 1.1920929e-7;
  EXPECT_EQ(expmap_to_rotmat_martinez({0, 0, 0}), identity3());  // k = 0 exactly
  // About x by t: the formula gives sin(t) * t/(t+eps) off the diagonal, 1 - (1-cos t)(t/(t+eps))^2 on it.
  for (double t : {1e-6, 0.1, 1.0, 3.0}) {
    const Mat3 R = expmap_to_rotmat_martinez({t, 0, 0});
    const double k = t / (t + eps);
    EXPECT_NEAR(R[7], std::sin(t) * k, 1e-16);
    EXPECT_NEAR(R[5], -std::sin(t) * k, 1e-16);
    EXPECT_NEAR(R[4], 1 - (1 - std::cos(t)) * k * k, 1e-16);
    EXPECT_EQ(R[0], 1.0);
    // Differs from the exact rotation by about eps (the shrunken axis), never more.
    EXPECT_LT(max_abs_diff(R, rx(t)), 2.5 * eps);
  }
  std::mt19937_64 g(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 r = random_in_ball(g, 3.0);
    // K' = c K with c = t/(t+eps): the difference is sin(t)(c-1)K + (1-cos t)(c^2-1)K^2, and the
    // entries of K and K^2 are at most 1 in magnitude.
    const double t = norm(r);
    const double bound = eps / t * (std::fabs(std::sin(t)) + 2 * (1 - std::cos(t))) + 1e-15;
    EXPECT_LT(max_abs_diff(expmap_to_rotmat_martinez(r), expmap_to_rotmat(r)), bound);
  }
}

TEST(Rotation, MartinezEulerKnownValues) {
  EXPECT_EQ(rotmat_to_euler_martinez(identity3()), (Vec3{0, 0, 0}));
  // rotmat2euler reads R = Rx(-E1) Ry(-E2) Rz(-E3): a single-axis rotation by a gives -a.
  EXPECT_LT(max_abs_diff(rotmat_to_euler_martinez(rx(0.3)), Vec3{-0.3, 0, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(rotmat_to_euler_martinez(ry(0.3)), Vec3{0, -0.3, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(rotmat_to_euler_martinez(rz(0.3)), Vec3{0, 0, -0.3}), 1e-15);
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (int i = 0; i < 500; ++i) {
    const Vec3 e{2 * u(g), u(g), 2 * u(g)};
    const Mat3 R = mat_mul(mat_mul(rx(-e[0]), ry(-e[1])), rz(-e[2]));
    EXPECT_LT(max_abs_diff(rotmat_to_euler_martinez(R), e), 1e-12);
  }
  // Gimbal branches (R[0][2] exactly +1 / -1): E3 = 0, E1 = atan2(R[0][1], R[0][2]).
  const double s = std::sin(0.4), c = std::cos(0.4);
  const Mat3 plus{0, 0, 1, s, c, 0, -c, s, 0};
  const Mat3 minus{0, 0, -1, s, c, 0, c, -s, 0};
  expect_rotation(plus, 1e-15);
  expect_rotation(minus, 1e-15);
  EXPECT_EQ(rotmat_to_euler_martinez(plus), (Vec3{0, -kPi / 2, 0}));
  EXPECT_EQ(rotmat_to_euler_martinez(minus), (Vec3{kPi, kPi / 2, 0}));
}

TEST(Rotation, QuaternionsAndSigns) {
  const double h = std::sqrt(0.5);
  EXPECT_LT(max_abs_diff(quat_to_rotmat({h, h, 0, 0}), Mat3{1, 0, 0, 0, 0, -1, 0, 1, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(quat_to_rotmat({-h, -h, 0, 0}), Mat3{1, 0, 0, 0, 0, -1, 0, 1, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(quat_to_rotmat({2 * h, 0, 0, 2 * h}), rz(kPi / 2)), 1e-15);  // normalised first
  EXPECT_THROW(quat_to_rotmat({0, 0, 0, 0}), rc::Error);
  std::mt19937_64 g(9);
  std::normal_distribution<double> nd;
  for (int i = 0; i < 500; ++i) {
    Quat q{nd(g), nd(g), nd(g), nd(g)};
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    q = {q.w / n, q.x / n, q.y / n, q.z / n};
    const Mat3 R = quat_to_rotmat(q);
    expect_rotation(R, 1e-14);
    EXPECT_LT(max_abs_diff(R, quat_to_rotmat({-q.w, -q.x, -q.y, -q.z})), 1e-15);
    const Quat b = rotmat_to_quat(R);
    EXPECT_GE(b.w, 0.0);
    const double sgn = q.w >= 0 ? 1.0 : -1.0;
    EXPECT_NEAR(b.w, sgn * q.w, 1e-14);
    EXPECT_NEAR(b.x, sgn * q.x, 1e-14);
    EXPECT_NEAR(b.y, sgn * q.y, 1e-14);
    EXPECT_NEAR(b.z, sgn * q.z, 1e-14);
    // Quaternion and expmap agree: q = (cos(t/2), sin(t/2) k).
    const Vec3 r = rotmat_to_expmap(R);
    const double t = norm(r);
    EXPECT_NEAR(b.w, std::cos(t / 2), 1e-12);
  }
  // 180 degrees (w = 0): the largest-component branch must still recover the axis.
  const Quat p = rotmat_to_quat(Mat3{1, 0, 0, 0, -1, 0, 0, 0, -1});
  EXPECT_NEAR(p.w, 0.0, 1e-15);
  EXPECT_NEAR(std::fabs(p.x), 1.0, 1e-15);
}

TEST(Rotation, EulerSequences) {
  // Listed order composes left to right: "ZYX" (a, b, c) = Rz(a) Ry(b) Rx(c).
  const double d = kPi / 180;
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> u(-180, 180);
  for (int i = 0; i < 100; ++i) {
    const Vec3 a{u(g), u(g), u(g)};
    EXPECT_LT(max_abs_diff(euler_to_rotmat("ZYX", a), mat_mul(mat_mul(rz(a[0] * d), ry(a[1] * d)), rx(a[2] * d))), 1e-15);
    EXPECT_LT(max_abs_diff(euler_to_rotmat("XYZ", a), mat_mul(mat_mul(rx(a[0] * d), ry(a[1] * d)), rz(a[2] * d))), 1e-15);
    EXPECT_LT(max_abs_diff(euler_to_rotmat("ZXY", a), mat_mul(mat_mul(rz(a[0] * d), rx(a[1] * d)), ry(a[2] * d))), 1e-15);
    EXPECT_LT(max_abs_diff(euler_to_rotmat("YZX", a), mat_mul(mat_mul(ry(a[0] * d), rz(a[1] * d)), rx(a[2] * d))), 1e-15);
    EXPECT_LT(max_abs_diff(euler_to_rotmat("XZY", a), mat_mul(mat_mul(rx(a[0] * d), rz(a[1] * d)), ry(a[2] * d))), 1e-15);
    EXPECT_LT(max_abs_diff(euler_to_rotmat("YXZ", a), mat_mul(mat_mul(ry(a[0] * d), rx(a[1] * d)), rz(a[2] * d))), 1e-15);
  }
  // Hand-multiplied: Rz(90) Rx(90) maps x -> y, y -> z, z -> x.
  EXPECT_LT(max_abs_diff(euler_to_rotmat("ZXY", {90, 90, 0}), Mat3{0, 0, 1, 1, 0, 0, 0, 1, 0}), 1e-15);
  EXPECT_LT(max_abs_diff(euler_to_rotmat("XYZ", {90, 0, 0}), Mat3{1, 0, 0, 0, 0, -1, 0, 1, 0}), 1e-15);
  EXPECT_THROW(euler_to_rotmat("ZY", {0, 0, 0}), rc::Error);
  EXPECT_THROW(euler_to_rotmat("ZYW", {0, 0, 0}), rc::Error);
  EXPECT_THROW(euler_to_rotmat("ZYX", {0, NAN, 0}), rc::Error);
}

TEST(Rotation, NearestRotation) {
  std::mt19937_64 g(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    const Mat3 R = expmap_to_rotmat(random_in_ball(g, 3.0));
    EXPECT_LT(max_abs_diff(nearest_rotation(R), R), 1e-14);
    // Polar decomposition M = R S with S symmetric positive definite: the polar factor is R.
    const Mat3 Q = expmap_to_rotmat(random_in_ball(g, 3.0));
    const double s1 = 0.5 + 3 * std::fabs(u(g)), s2 = 0.5 + 3 * std::fabs(u(g)), s3 = 0.5 + 3 * std::fabs(u(g));
    const Mat3 S = mat_mul(mat_mul(Q, Mat3{s1, 0, 0, 0, s2, 0, 0, 0, s3}), transpose(Q));
    EXPECT_LT(max_abs_diff(nearest_rotation(mat_mul(R, S)), R), 1e-12) << "i=" << i;
  }
  // Reflection: diag(3, 2, -1) has SVD U = diag(1,1,-1), V = I; the det fix flips u3 -> I.
  EXPECT_LT(max_abs_diff(nearest_rotation(Mat3{3, 0, 0, 0, 2, 0, 0, 0, -1}), identity3()), 1e-15);
  // Rank deficient and zero matrices still give a rotation.
  EXPECT_LT(max_abs_diff(nearest_rotation(Mat3{1, 0, 0, 0, 1, 0, 0, 0, 0}), identity3()), 1e-15);
  expect_rotation(nearest_rotation(Mat3{1, 2, 3, 2, 4, 6, 3, 6, 9}), 1e-14);  // rank 1
  EXPECT_EQ(nearest_rotation(Mat3{}), identity3());
  EXPECT_THROW(nearest_rotation(Mat3{NAN, 0, 0, 0, 1, 0, 0, 0, 1}), rc::Error);
}

}  // namespace
}  // namespace rc::motion

// Rotation conversions (see rotation.hpp): Rodrigues with Taylor terms near 0, its inverse with
// the axis taken from the symmetric part near pi, the field's expmap2rotmat / rotmat2euler
// (docs/protocols.md §3a), quaternions (Shepperd), BVH Euler sequences and the nearest rotation via a
// one-sided Jacobi SVD. Plain double arithmetic, no FMA-dependent tricks.
#include "motion/rotation.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::motion {

namespace {

constexpr double kPi = 3.14159265358979323846;

double norm3(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// R = I + a [r]x + b [r]x^2 for a rotation vector r (column-vector convention).
Mat3 rodrigues_terms(const Vec3& r, double a, double b) {
  const double x = r[0], y = r[1], z = r[2];
  // [r]x^2 = r r^T - |r|^2 I
  const double xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z;
  return {1.0 + b * (-yy - zz), -a * z + b * xy,        a * y + b * xz,
          a * z + b * xy,        1.0 + b * (-xx - zz),  -a * x + b * yz,
          -a * y + b * xz,       a * x + b * yz,        1.0 + b * (-xx - yy)};
}

}  // namespace

Mat3 identity3() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

Mat3 mat_mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[i * 3 + j] = a[i * 3 + 0] * b[0 * 3 + j] + a[i * 3 + 1] * b[1 * 3 + j] + a[i * 3 + 2] * b[2 * 3 + j];
  return c;
}

Mat3 transpose(const Mat3& a) { return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}; }

Vec3 mat_vec(const Mat3& r, const Vec3& v) {
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}

Vec3 vec_mat(const Vec3& v, const Mat3& r) {
  return {v[0] * r[0] + v[1] * r[3] + v[2] * r[6], v[0] * r[1] + v[1] * r[4] + v[2] * r[7],
          v[0] * r[2] + v[1] * r[5] + v[2] * r[8]};
}

double determinant(const Mat3& a) {
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}

Mat3 expmap_to_rotmat(const Vec3& r) {
  const double t = norm3(r);
  double a, b;  // a = sin(t)/t, b = (1 - cos t)/t^2
  if (t < 1e-4) {
    // Taylor series; the next terms are below 1e-16 relative for t < 1e-4.
    const double t2 = t * t;
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    a = std::sin(t) / t;
    const double h = std::sin(0.5 * t) / t;  // 1 - cos t = 2 sin^2(t/2), no cancellation
    b = 2.0 * h * h;
  }
  return rodrigues_terms(r, a, b);
}

Mat3 expmap_to_rotmat_martinez(const Vec3& r) {
  // docs/protocols.md §3a: theta = |r|, k = r / (theta + eps), R = I + sin(theta) K + (1 - cos(theta)) K K.
  const double eps = 1.1920929e-7;
  const double t = norm3(r);
  const Vec3 k{r[0] / (t + eps), r[1] / (t + eps), r[2] / (t + eps)};
  return rodrigues_terms(k, std::sin(t), 1.0 - std::cos(t));
}

Vec3 rotmat_to_expmap(const Mat3& R) {
  for (double v : R)
    if (!std::isfinite(v)) rc::fail("rotmat_to_expmap: non-finite matrix entry");
  // Antisymmetric part: v = 2 sin(t) k; trace: cos(t) = (tr R - 1) / 2.
  const Vec3 v{R[7] - R[5], R[2] - R[6], R[3] - R[1]};
  const double s = 0.5 * norm3(v);
  const double c = std::clamp(0.5 * (R[0] + R[4] + R[8] - 1.0), -1.0, 1.0);
  const double t = std::atan2(s, c);  // accurate over the whole range [0, pi]
  if (c >= 0.0) {
    // Axis from the antisymmetric part; t / sin(t) -> 1 as t -> 0.
    const double f = s > 1e-300 ? 0.5 * t / s : 0.5;
    return {v[0] * f, v[1] * f, v[2] * f};
  }
  // Near pi the antisymmetric part vanishes: use S = (R + R^T)/2 = c I + (1 - c) k k^T.
  const double d = 1.0 - c;
  double m[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i * 3 + j] = (0.5 * (R[i * 3 + j] + R[j * 3 + i]) - (i == j ? c : 0.0)) / d;
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (m[i * 3 + i] > m[best * 3 + best]) best = i;
  Vec3 k{m[0 * 3 + best], m[1 * 3 + best], m[2 * 3 + best]};  // column of k k^T, proportional to k
  const double kn = norm3(k);
  RC_ASSERT(kn > 0.0, "rotmat_to_expmap: degenerate symmetric part");
  for (double& x : k) x /= kn;
  // Sign: k must point along v (sin t > 0); at exactly pi either sign is the same rotation.
  const double dot = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
  if (dot < 0.0) k = {-k[0], -k[1], -k[2]};
  return {k[0] * t, k[1] * t, k[2] * t};
}

Vec3 rotmat_to_euler_martinez(const Mat3& R) {
  // docs/protocols.md §3a (Martinez rotmat2euler), R[row][col] = R[row*3+col].
  const double r02 = R[0 * 3 + 2];
  if (r02 == 1.0 || r02 == -1.0) {
    const double e3 = 0.0;
    const double dlta = std::atan2(R[0 * 3 + 1], r02);
    if (r02 == -1.0) return {e3 + dlta, kPi / 2.0, e3};
    return {-e3 + dlta, -kPi / 2.0, e3};
  }
  const double e2 = -std::asin(r02);
  const double ce2 = std::cos(e2);
  // Martinez divides both atan2 arguments by cos(E2) > 0; kept for bit-level agreement.
  const double e1 = std::atan2(R[1 * 3 + 2] / ce2, R[2 * 3 + 2] / ce2);
  const double e3 = std::atan2(R[0 * 3 + 1] / ce2, R[0 * 3 + 0] / ce2);
  return {e1, e2, e3};
}

Mat3 quat_to_rotmat(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(n > 0.0) || !std::isfinite(n)) rc::fail("quat_to_rotmat: quaternion has zero or non-finite norm");
  const double w = q.w / n, x = q.x / n, y = q.y / n, z = q.z / n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Quat rotmat_to_quat(const Mat3& R) {
  // Shepperd: pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 to divide by.
  const double tr = R[0] + R[4] + R[8];
  Quat q;
  if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + tr));  // 4w
    q = {0.25 * s, (R[7] - R[5]) / s, (R[2] - R[6]) / s, (R[3] - R[1]) / s};
  } else if (R[0] >= R[4] && R[0] >= R[8]) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + R[0] - R[4] - R[8]));  // 4x
    q = {(R[7] - R[5]) / s, 0.25 * s, (R[1] + R[3]) / s, (R[2] + R[6]) / s};
  } else if (R[4] >= R[8]) {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + R[4] - R[0] - R[8]));  // 4y
    q = {(R[2] - R[6]) / s, (R[1] + R[3]) / s, 0.25 * s, (R[5] + R[7]) / s};
  } else {
    const double s = 2.0 * std::sqrt(std::max(0.0, 1.0 + R[8] - R[0] - R[4]));  // 4z
    q = {(R[3] - R[1]) / s, (R[2] + R[6]) / s, (R[5] + R[7]) / s, 0.25 * s};
  }
  if (q.w < 0.0) q = {-q.w, -q.x, -q.y, -q.z};  // q and -q are the same rotation; pick w >= 0
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Mat3 axis_rotation(char axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  switch (axis) {
    case 'X': case 'x': return {1, 0, 0, 0, c, -s, 0, s, c};
    case 'Y': case 'y': return {c, 0, s, 0, 1, 0, -s, 0, c};
    case 'Z': case 'z': return {c, -s, 0, s, c, 0, 0, 0, 1};
    default: break;
  }
  rc::fail("axis_rotation: axis must be X, Y or Z, got " + core::quote_untrusted(std::string_view(&axis, 1)));
}

Mat3 euler_to_rotmat(const std::string& order, const Vec3& degrees) {
  if (order.size() != 3) rc::fail("euler_to_rotmat: order must be 3 letters of X/Y/Z, got " + core::quote_untrusted(order));
  Mat3 r = identity3();
  for (int i = 0; i < 3; ++i) {
    const char a = order[static_cast<size_t>(i)];
    if (a != 'X' && a != 'Y' && a != 'Z' && a != 'x' && a != 'y' && a != 'z')
      rc::fail("euler_to_rotmat: order must be 3 letters of X/Y/Z, got " + core::quote_untrusted(order));
    if (!std::isfinite(degrees[static_cast<size_t>(i)])) rc::fail("euler_to_rotmat: non-finite angle");
    r = mat_mul(r, axis_rotation(a, degrees[static_cast<size_t>(i)] * (kPi / 180.0)));  // listed order
  }
  return r;
}

Mat3 nearest_rotation(const Mat3& M) {
  for (double v : M)
    if (!std::isfinite(v)) rc::fail("nearest_rotation: non-finite matrix entry");
  // One-sided Jacobi (Hestenes): rotate column pairs of A = M V until orthogonal; then
  // A = U Sigma, M = U Sigma V^T.
  double a[9], v[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) a[i] = M[static_cast<size_t>(i)];
  for (int sweep = 0; sweep < 60; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        double alpha = 0, beta = 0, gamma = 0;
        for (int i = 0; i < 3; ++i) {
          alpha += a[i * 3 + p] * a[i * 3 + p];
          beta += a[i * 3 + q] * a[i * 3 + q];
          gamma += a[i * 3 + p] * a[i * 3 + q];
        }
        if (std::fabs(gamma) <= 1e-15 * std::sqrt(alpha * beta) || gamma == 0.0) continue;
        rotated = true;
        const double zeta = (beta - alpha) / (2.0 * gamma);
        const double t = (zeta >= 0 ? 1.0 : -1.0) / (std::fabs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / std::sqrt(1.0 + t * t), s = c * t;
        for (int i = 0; i < 3; ++i) {
          const double ap = a[i * 3 + p], aq = a[i * 3 + q];
          a[i * 3 + p] = c * ap - s * aq;
          a[i * 3 + q] = s * ap + c * aq;
          const double vp = v[i * 3 + p], vq = v[i * 3 + q];
          v[i * 3 + p] = c * vp - s * vq;
          v[i * 3 + q] = s * vp + c * vq;
        }
      }
    }
    if (!rotated) break;
  }
  // Singular values = column norms; order them descending.
  double sigma[3];
  int idx[3] = {0, 1, 2};
  for (int j = 0; j < 3; ++j) sigma[j] = std::sqrt(a[j] * a[j] + a[3 + j] * a[3 + j] + a[6 + j] * a[6 + j]);
  std::sort(idx, idx + 3, [&](int x, int y) { return sigma[x] > sigma[y]; });
  if (!(sigma[idx[0]] > 0.0)) return identity3();  // zero matrix: every rotation is equally near
  Vec3 u[3], vv[3];
  for (int k = 0; k < 3; ++k) {
    const int j = idx[k];
    vv[k] = {v[j], v[3 + j], v[6 + j]};
    u[k] = {a[j], a[3 + j], a[6 + j]};
  }
  auto cross = [](const Vec3& x, const Vec3& y) {
    return Vec3{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  auto normalise = [](Vec3 x) {
    const double n = norm3(x);
    return Vec3{x[0] / n, x[1] / n, x[2] / n};
  };
  const double tiny = 1e-12 * sigma[idx[0]];
  u[0] = normalise(u[0]);
  if (sigma[idx[1]] > tiny) {
    u[1] = normalise(u[1]);
  } else {  // rank 1: any unit vector orthogonal to u0
    const Vec3 e = std::fabs(u[0][0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    u[1] = normalise(cross(u[0], e));
  }
  if (sigma[idx[2]] > tiny) {
    u[2] = normalise(u[2]);
  } else {
    u[2] = cross(u[0], u[1]);
  }
  auto compose = [&]() {  // R = U V^T = sum_k u_k v_k^T
    Mat3 r{};
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[static_cast<size_t>(i * 3 + j)] += u[k][static_cast<size_t>(i)] * vv[k][static_cast<size_t>(j)];
    return r;
  };
  Mat3 r = compose();
  if (determinant(r) < 0.0) {  // reflection: flip the direction of the smallest singular value
    u[2] = {-u[2][0], -u[2][1], -u[2][2]};
    r = compose();
  }
  return r;
}

}  // namespace rc::motion

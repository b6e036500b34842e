// 3D rotations in double precision: exponential maps (rotation vectors), rotation matrices,
// quaternions and Euler angles, as the motion-prediction field uses them.
//
// Mat3 is row-major (R[row*3+col]) and acts on column vectors (v' = R v); the field's FK uses
// row vectors (v' = v R), see vec_mat() and fk.hpp. Two expmap -> matrix formulas exist: the exact
// Rodrigues formula (safe near 0 and pi) and the one the field's code uses with k = r/(|r|+eps)
// (docs/protocols.md §3a). Euler conversions follow docs/protocols.md §3a (rotmat2euler) and BVH channel order.
// No interpolation, no batching, no autodiff.
#pragma once

#include <array>
#include <string>

namespace rc::motion {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major R[row*3+col], column-vector convention v' = R v

Mat3 identity3();
Mat3 mat_mul(const Mat3& a, const Mat3& b);
Mat3 transpose(const Mat3& a);
Vec3 mat_vec(const Mat3& r, const Vec3& v);
Vec3 vec_mat(const Vec3& v, const Mat3& r);  // row vector times matrix (the field's FK convention)
double determinant(const Mat3& a);

// Rodrigues: R = I + sin(t) K + (1 - cos(t)) K^2 with K = [r/t]x; Taylor terms for small t.
Mat3 expmap_to_rotmat(const Vec3& r);
// The field's formula (Martinez expmap2rotmat): k = r / (|r| + 1.1920929e-7), same R formula.
Mat3 expmap_to_rotmat_martinez(const Vec3& r);
// Inverse of Rodrigues, angle in [0, pi] (cv2.Rodrigues-like); safe near 0 and pi (axis from
// the symmetric part when the angle is close to pi). Input should be a rotation matrix.
Vec3 rotmat_to_expmap(const Mat3& r);
// docs/protocols.md §3a rotmat2euler; returns (E1, E2, E3) in radians.
Vec3 rotmat_to_euler_martinez(const Mat3& r);

struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};
Mat3 quat_to_rotmat(const Quat& q);  // q is normalised first; q and -q give the same matrix
Quat rotmat_to_quat(const Mat3& r);  // unit quaternion with w >= 0 (Shepperd's method)

// Euler channel sequence, e.g. order "ZYX" and angles in degrees (dz, dy, dx) in that order:
// R = Rz(dz) * Ry(dy) * Rx(dx) (the BVH convention). Any length-3 order of X/Y/Z letters
// (repeats such as "ZXZ" allowed); anything else is an rc::Error.
Mat3 euler_to_rotmat(const std::string& order, const Vec3& degrees);
// Elementary rotation about axis 'X', 'Y' or 'Z' by `radians` (column-vector convention).
Mat3 axis_rotation(char axis, double radians);

// Nearest rotation in the Frobenius norm (polar factor U V^T with determinant fix), computed
// with a Jacobi SVD of M. Used to project predicted matrices (docs/protocols.md §6).
Mat3 nearest_rotation(const Mat3& m);

}  // namespace rc::motion

// The three error measures of the evaluation (docs/protocols.md), one frame or window at a time, in
// double precision on full frames (99 / 117 values: root position, then one expmap per joint):
//   euler     Martinez's Euler-angle error (3a): L2 over the Euler channels whose std over the
//             protocol's mask frames is > 1e-4, root position and orientation zeroed.
//   mpjpe_mm  mean 3D joint position error over ALL joints of the skeleton (32 / 38) after the
//             field's FK with root zeroed (3b, 4); millimetres for H3.6M.
//   ref_aa    the ResChunk code's "mpjpe" (6): mean over all joints of the angle-axis distance after a
//             Rodrigues round trip of the used joints (root and unused joints = identity). Radians.
// No averaging over windows or actions here (evaluator.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "motion/dataset.hpp"

namespace rc::eval {

// Euler channels of one full frame (3a.1-2): dims 0-5 set to 0, every other triplet replaced by
// rotmat_to_euler_martinez(expmap_to_rotmat_martinez(r)). out has `values` doubles.
void euler_channels(const double* frame, int64_t values, double* out);
// Dims whose population std over `frames` rows of `values` Euler channels is > threshold (3a.3).
std::vector<int> std_mask(const double* frames, int64_t count, int64_t values, double threshold = 1e-4);
// sqrt(sum over mask of (gt - pred)^2), both already Euler channels (3a.4).
double euler_distance(const double* gt_euler, const double* pred_euler, const std::vector<int>& mask);

// Joint positions of one full frame with root position and orientation zeroed (3b.1).
std::vector<motion::Vec3> positions_root_zeroed(const motion::Skeleton& skeleton, const double* frame);
// Mean over all joints of |p_gt - p_pred| (3b.2).
double mean_joint_distance(const std::vector<motion::Vec3>& gt, const std::vector<motion::Vec3>& pred);

// Angle-axis vectors of one full frame as the reference metric sees them (6.5): for each used
// non-root joint, rotmat_to_expmap(R) with R = expmap_to_rotmat(r), projected to the nearest
// rotation first when `project` (the prediction side); every other joint (0,0,0).
// out: 3 * num_joints doubles.
void ref_aa_vectors(const motion::DatasetInfo& info, const double* frame, bool project, double* out);
// (1 / num_joints) * sum_j |aa_gt_j - aa_pred_j| over all num_joints joints.
double ref_aa_distance(const double* gt_aa, const double* pred_aa, int num_joints);

}  // namespace rc::eval

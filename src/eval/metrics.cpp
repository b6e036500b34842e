// Error measures of the evaluation (see metrics.hpp; docs/protocols.md §3a, 3b, 4, 6).
#include "eval/metrics.hpp"

#include <cmath>

#include "core/error.hpp"
#include "motion/fk.hpp"
#include "motion/rotation.hpp"

namespace rc::eval {

void euler_channels(const double* frame, int64_t values, double* out) {
  RC_ASSERT(values % 3 == 0 && values >= 6, "a full frame has 3 + 3 * joints values");
  out[0] = out[1] = out[2] = 0.0;
  for (int64_t d = 3; d < values; d += 3) {
    const motion::Vec3 r{frame[d], frame[d + 1], frame[d + 2]};
    const motion::Vec3 e = motion::rotmat_to_euler_martinez(motion::expmap_to_rotmat_martinez(r));
    out[d] = e[0];
    out[d + 1] = e[1];
    out[d + 2] = e[2];
  }
  out[3] = out[4] = out[5] = 0.0;  // 3a.2: root orientation removed
}

std::vector<int> std_mask(const double* frames, int64_t count, int64_t values, double threshold) {
  RC_ASSERT(count > 0, "std mask over no frames");
  std::vector<int> mask;
  for (int64_t d = 0; d < values; ++d) {
    double mean = 0.0;
    for (int64_t f = 0; f < count; ++f) mean += frames[f * values + d];
    mean /= static_cast<double>(count);
    double var = 0.0;
    for (int64_t f = 0; f < count; ++f) {
      const double dev = frames[f * values + d] - mean;
      var += dev * dev;
    }
    if (std::sqrt(var / static_cast<double>(count)) > threshold) mask.push_back(static_cast<int>(d));  // ddof 0
  }
  return mask;
}

double euler_distance(const double* gt_euler, const double* pred_euler, const std::vector<int>& mask) {
  double sum = 0.0;
  for (int d : mask) {
    const double diff = gt_euler[d] - pred_euler[d];
    sum += diff * diff;
  }
  return std::sqrt(sum);
}

std::vector<motion::Vec3> positions_root_zeroed(const motion::Skeleton& skeleton, const double* frame) {
  std::vector<double> rotations(frame + 3, frame + 3 + 3 * skeleton.num_joints());
  rotations[0] = rotations[1] = rotations[2] = 0.0;  // root orientation removed; no root translation
  return motion::fk_expmap(skeleton, rotations.data());
}

double mean_joint_distance(const std::vector<motion::Vec3>& gt, const std::vector<motion::Vec3>& pred) {
  RC_ASSERT(gt.size() == pred.size() && !gt.empty(), "joint lists differ in size");
  double sum = 0.0;
  for (size_t j = 0; j < gt.size(); ++j) {
    const double dx = gt[j][0] - pred[j][0], dy = gt[j][1] - pred[j][1], dz = gt[j][2] - pred[j][2];
    sum += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return sum / static_cast<double>(gt.size());
}

void ref_aa_vectors(const motion::DatasetInfo& info, const double* frame, bool project, double* out) {
  for (int i = 0; i < 3 * info.num_joints; ++i) out[i] = 0.0;  // identity -> zero rotation vector
  for (int j : *info.used_joints) {
    if (j == 0) continue;  // 6.5: the root is set to identity
    const double* r = frame + 3 + 3 * j;
    motion::Mat3 R = motion::expmap_to_rotmat(motion::Vec3{r[0], r[1], r[2]});
    if (project) R = motion::nearest_rotation(R);  // 6.5: SVD projection of the prediction
    const motion::Vec3 aa = motion::rotmat_to_expmap(R);
    for (int c = 0; c < 3; ++c) out[3 * j + c] = aa[static_cast<size_t>(c)];
  }
}

double ref_aa_distance(const double* gt_aa, const double* pred_aa, int num_joints) {
  double sum = 0.0;
  for (int j = 0; j < num_joints; ++j) {
    const double dx = gt_aa[3 * j] - pred_aa[3 * j], dy = gt_aa[3 * j + 1] - pred_aa[3 * j + 1],
                 dz = gt_aa[3 * j + 2] - pred_aa[3 * j + 2];
    sum += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return sum / static_cast<double>(num_joints);  // the full joint count, as the code divides
}

}  // namespace rc::eval

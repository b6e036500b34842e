// Joint grouping and coarse scale (see grouping.hpp).
#include "model/grouping.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "cluster/average_linkage.hpp"
#include "core/error.hpp"

namespace rc::model {

Grouping group_joints(const core::Tensor& rel, GroupingMode mode, int n_groups, double threshold) {
  if (rel.ndim() != 3 || rel.dim(1) != rel.dim(2))
    rc::fail("group_joints: rel must be [B, nj, nj], got " + core::shape_str(rel.shape()));
  const int64_t B = rel.dim(0);
  const int nj = int(rel.dim(1));
  if (mode == GroupingMode::NClusters && (n_groups < 1 || n_groups > nj))
    rc::fail("group_joints: n_groups must be in [1, " + std::to_string(nj) + "], got " + std::to_string(n_groups));
  Grouping out;
  out.labels = core::IntTensor({B, nj});
  out.merge_ids = core::IntTensor({B, nj - 1, 2});
  out.merge_dist = core::Tensor({B, nj - 1});
  core::RecycledVector<double> rows(size_t(nj) * nj);
  for (int64_t b = 0; b < B; ++b) {
    for (int64_t i = 0; i < int64_t(nj) * nj; ++i) rows[size_t(i)] = double(rel[b * nj * nj + i]);  // exact
    const cluster::Dendrogram tree = cluster::average_linkage(rows.data(), nj, nj);
    int k = n_groups;
    if (mode == GroupingMode::DistanceThreshold)
      k = std::clamp(cluster::clusters_for_threshold(tree, threshold), 1, nj);
    const cluster::Ids lab = cluster::cut_labels(tree, k);
    for (int j = 0; j < nj; ++j) out.labels[b * nj + j] = lab[size_t(j)];
    for (int m = 0; m < nj - 1; ++m) {
      out.merge_ids[(b * (nj - 1) + m) * 2] = tree.merges[size_t(m)].a;
      out.merge_ids[(b * (nj - 1) + m) * 2 + 1] = tree.merges[size_t(m)].b;
      out.merge_dist[b * (nj - 1) + m] = float(tree.merges[size_t(m)].distance);
    }
  }
  return out;
}

core::Tensor group_means(const core::Tensor& x, const core::IntTensor& labels, int num_joints) {
  if (x.ndim() != 3 || x.dim(1) != 3 * num_joints)
    rc::fail("group_means: x must be [B, " + std::to_string(3 * num_joints) + ", T], got " + core::shape_str(x.shape()));
  const int64_t B = x.dim(0), T = x.dim(2), K = x.dim(1);
  if (labels.ndim() != 2 || labels.shape()[0] != B || labels.shape()[1] != num_joints)
    rc::fail("group_means: labels must be [" + std::to_string(B) + ", " + std::to_string(num_joints) +
             "], got " + core::shape_str(labels.shape()));
  core::Tensor out(x.shape());
  core::RecycledVector<int64_t> members;
  members.reserve(size_t(num_joints));
  for (int64_t b = 0; b < B; ++b) {
    const int64_t* lab = labels.data() + b * num_joints;
    for (int j = 0; j < num_joints; ++j)
      if (lab[j] < 0) rc::fail("group_means: negative group label " + std::to_string(lab[j]));
    core::RecycledVector<uint8_t> done(size_t(num_joints), 0);
    for (int j0 = 0; j0 < num_joints; ++j0) {
      if (done[size_t(j0)]) continue;
      members.clear();
      for (int j = j0; j < num_joints; ++j)
        if (lab[j] == lab[j0]) members.push_back(j), done[size_t(j)] = 1;
      const float m = float(members.size());
      for (int c = 0; c < 3; ++c)
        for (int64_t t = 0; t < T; ++t) {
          float s = 0.0f;  // increasing joint order
          for (int64_t i : members) s += x[(b * K + 3 * i + c) * T + t];
          const float mean = s / m;
          for (int64_t i : members) out[(b * K + 3 * i + c) * T + t] = mean;
        }
    }
  }
  return out;
}

}  // namespace rc::model

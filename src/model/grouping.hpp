// Joint grouping and the coarse scale (paper Sec. 3.3; docs/model.md steps 5-6).
//   group_joints: per sample, average-linkage clustering (float64, euclidean) of the ROWS of
//     the relation matrix into n_groups groups (default 2; or cut at a distance threshold),
//     labelled as scikit-learn does (src/cluster).
//   group_means: x_scale[b, 3j+c, t] = (sum_{i in G(j)} x[b, 3i+c, t]) / |G(j)|, a float32 sum
//     in increasing joint order, then one division. Data only (no gradient).
#pragma once

#include "core/tensor.hpp"
#include "model/config.hpp"

namespace rc::model {

struct Grouping {
  core::IntTensor labels;      // [B, nj]
  core::IntTensor merge_ids;   // [B, nj-1, 2]  the full tree, scipy ids
  core::Tensor merge_dist;     // [B, nj-1]     linkage distances (float64 rounded)
};

Grouping group_joints(const core::Tensor& rel, GroupingMode mode, int n_groups, double threshold);
core::Tensor group_means(const core::Tensor& x, const core::IntTensor& labels, int num_joints);

}  // namespace rc::model

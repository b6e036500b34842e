// Average-linkage (UPGMA) agglomerative clustering with euclidean distances, all in float64,
// and the flat-cluster labelling scikit-learn applies to the tree (Sec. 3.3 "hierarchical
// agglomerative method"; docs/model.md step 5). ResChunk clusters the rows of the relation matrix.
//
// Tree ids follow scipy: leaves 0..n-1, merge m (0-based, in increasing distance) creates n+m;
// each merge lists the smaller id first. Exact distance ties go to the smallest (id, id) pair.
// Nothing here knows about joints or tensors. Its arrays are recycled blocks (core/recycler.hpp):
// ResChunk clusters every sample of every training step.
#pragma once

#include <cstdint>

#include "core/recycler.hpp"

namespace rc::cluster {

using Ids = core::RecycledVector<int64_t>;

struct Merge {
  int64_t a = 0, b = 0;   // merged cluster ids, a < b
  double distance = 0.0;  // average-linkage distance between a and b
  int64_t size = 0;       // number of points in the new cluster
};

struct Dendrogram {
  int n = 0;                  // number of points (leaves)
  core::RecycledVector<Merge> merges;  // n - 1 merges (the full tree), in merge order
};

// points: n rows of `dim` doubles, row-major. n >= 1.
Dendrogram average_linkage(const double* points, int n, int dim);

// Labels 0..n_clusters-1 of the n points when the tree is cut into n_clusters clusters, with
// scikit-learn's numbering (_hc_cut): split the highest-id cluster repeatedly, keeping the
// clusters in a binary heap keyed by -id; label i = position i in that heap's array. For two
// clusters: the cluster made by the later merge gets 0; for n = 2, point 1 gets 0.
Ids cut_labels(const Dendrogram& tree, int n_clusters);

// scikit-learn's distance_threshold mode: number of clusters = 1 + #merges with distance >= t.
int clusters_for_threshold(const Dendrogram& tree, double threshold);

// The point indices inside cluster `id` (increasing order).
Ids members(const Dendrogram& tree, int64_t id);

}  // namespace rc::cluster

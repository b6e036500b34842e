// Average-linkage clustering and scikit-learn's tree cut (see average_linkage.hpp).
// O(n^3) greedy UPGMA: fine for the 2..32 points (joints) ResChunk clusters per sample.
#include "cluster/average_linkage.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace rc::cluster {

Dendrogram average_linkage(const double* points, int n, int dim) {
  if (n < 1) rc::fail("average_linkage: need at least 1 point, got " + std::to_string(n));
  if (dim < 1) rc::fail("average_linkage: point dimension must be >= 1, got " + std::to_string(dim));
  for (int64_t i = 0; i < int64_t(n) * dim; ++i)
    if (!std::isfinite(points[i])) rc::fail("average_linkage: point coordinates must be finite");
  const int ids = 2 * n - 1;
  // dist[a * ids + b] for cluster ids a, b (symmetric); euclidean between leaves first.
  core::RecycledVector<double> dist(size_t(ids) * ids, 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = i + 1; k < n; ++k) {
      double s = 0.0;
      for (int f = 0; f < dim; ++f) {
        const double d = points[i * dim + f] - points[k * dim + f];
        s += d * d;
      }
      dist[size_t(i) * ids + k] = dist[size_t(k) * ids + i] = std::sqrt(s);
    }
  core::RecycledVector<int64_t> size(size_t(ids), 1);
  core::RecycledVector<int> active(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) active[i] = i;
  Dendrogram tree;
  tree.n = n;
  tree.merges.reserve(size_t(n > 0 ? n - 1 : 0));
  while (active.size() > 1) {
    // closest pair; ties -> smallest (smaller id, larger id)
    int best_a = -1, best_b = -1;
    double best = 0.0;
    for (size_t p = 0; p < active.size(); ++p)
      for (size_t q = p + 1; q < active.size(); ++q) {
        const int a = std::min(active[p], active[q]), b = std::max(active[p], active[q]);
        const double d = dist[size_t(a) * ids + b];
        if (best_a < 0 || d < best || (d == best && (a < best_a || (a == best_a && b < best_b)))) {
          best = d;
          best_a = a;
          best_b = b;
        }
      }
    const int c = n + int(tree.merges.size());
    size[c] = size[best_a] + size[best_b];
    for (int k : active) {
      if (k == best_a || k == best_b) continue;
      // UPGMA update: size-weighted mean of the two merged clusters' distances
      const double dk = (double(size[best_a]) * dist[size_t(best_a) * ids + k] +
                         double(size[best_b]) * dist[size_t(best_b) * ids + k]) /
                        double(size[best_a] + size[best_b]);
      dist[size_t(c) * ids + k] = dist[size_t(k) * ids + c] = dk;
    }
    tree.merges.push_back({best_a, best_b, best, size[c]});
    active.erase(std::remove_if(active.begin(), active.end(),
                                [&](int k) { return k == best_a || k == best_b; }),
                 active.end());
    active.push_back(c);
  }
  return tree;
}

Ids members(const Dendrogram& tree, int64_t id) {
  const int64_t n = tree.n;
  if (id < 0 || id >= n + int64_t(tree.merges.size()))
    rc::fail("cluster::members: id " + std::to_string(id) + " is not in the tree");
  Ids out, stack{id};
  while (!stack.empty()) {
    const int64_t c = stack.back();
    stack.pop_back();
    if (c < n) {
      out.push_back(c);
    } else {
      stack.push_back(tree.merges[size_t(c - n)].a);
      stack.push_back(tree.merges[size_t(c - n)].b);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {
// Python's heapq on a vector of int64 (min-heap), reproduced step for step because scikit-learn
// numbers the clusters by their position in that heap's array.
void sift_down(Ids& h, size_t start, size_t pos) {
  const int64_t item = h[pos];
  while (pos > start) {
    const size_t parent = (pos - 1) >> 1;
    if (item < h[parent]) {
      h[pos] = h[parent];
      pos = parent;
      continue;
    }
    break;
  }
  h[pos] = item;
}
void sift_up(Ids& h, size_t pos) {
  const size_t end = h.size(), start = pos;
  const int64_t item = h[pos];
  size_t child = 2 * pos + 1;
  while (child < end) {
    const size_t right = child + 1;
    if (right < end && !(h[child] < h[right])) child = right;
    h[pos] = h[child];
    pos = child;
    child = 2 * pos + 1;
  }
  h[pos] = item;
  sift_down(h, start, pos);
}
void heap_push(Ids& h, int64_t v) {
  h.push_back(v);
  sift_down(h, 0, h.size() - 1);
}
void heap_pushpop(Ids& h, int64_t v) {
  if (!h.empty() && h[0] < v) {
    h[0] = v;
    sift_up(h, 0);
  }
}
}  // namespace

Ids cut_labels(const Dendrogram& tree, int n_clusters) {
  const int n = tree.n;
  if (int(tree.merges.size()) != n - 1) rc::fail("cluster::cut_labels: the tree is not complete");
  if (n_clusters < 1 || n_clusters > n)
    rc::fail("cluster::cut_labels: n_clusters must be in [1, " + std::to_string(n) + "], got " +
             std::to_string(n_clusters));
  Ids heap{-(int64_t(2) * n - 2)};  // the root
  for (int i = 1; i < n_clusters; ++i) {
    const Merge& m = tree.merges[size_t(-heap[0] - n)];  // split the highest-id cluster
    heap_push(heap, -m.a);
    heap_pushpop(heap, -m.b);
  }
  Ids labels(size_t(n), 0);
  for (size_t i = 0; i < heap.size(); ++i)
    for (int64_t p : members(tree, -heap[i])) labels[size_t(p)] = int64_t(i);
  return labels;
}

int clusters_for_threshold(const Dendrogram& tree, double threshold) {
  int count = 1;
  for (const Merge& m : tree.merges) count += m.distance >= threshold ? 1 : 0;
  return count;
}

}  // namespace rc::cluster

// Node <-> edge message passing, paper Eq. 5 (see message_passing.hpp). Split over samples only,
// so every sum runs in the same order for any thread count.
#include "kernels/message_passing.hpp"

#include <algorithm>
#include <cstring>

namespace rc::kernels {

void node2edge_rows(const Exec& ex, const EdgeList& g, const float* h, int64_t H, const float* extra, int64_t X,
                    int64_t r0, int64_t r1, float* out) {
  const int64_t E = g.edges, nj = g.nodes, W = 2 * H + X;
  for_range(ex, r1 - r0, 64, [&](int64_t i0, int64_t i1) {
    for (int64_t r = r0 + i0; r < r0 + i1; ++r) {
      const int64_t b = r / E, e = r % E;
      float* row = out + (r - r0) * W;
      std::memcpy(row, h + (b * nj + g.send[e]) * H, sizeof(float) * size_t(H));
      std::memcpy(row + H, h + (b * nj + g.recv[e]) * H, sizeof(float) * size_t(H));
      if (X) std::memcpy(row + 2 * H, extra + r * X, sizeof(float) * size_t(X));
    }
  });
}

void node2edge_forward(const Exec& ex, const EdgeList& g, const float* h, int64_t B, int64_t H, const float* extra,
                       int64_t X, float* out) {
  node2edge_rows(ex, g, h, H, extra, X, 0, B * g.edges, out);
}

void node2edge_rows_backward(const Exec& ex, const EdgeList& g, const float* drows, int64_t H, int64_t X, int64_t r0,
                             int64_t r1, float* dh, float* dextra) {
  if (r1 <= r0) return;
  const int64_t E = g.edges, nj = g.nodes, W = 2 * H + X;
  const int64_t b_first = r0 / E, items = (r1 - 1) / E - b_first + 1;
  // Split over samples only: a node's sum takes its edges in increasing e on one thread.
  for_range(ex, items, 1, [&](int64_t i0, int64_t i1) {
    for (int64_t b = b_first + i0; b < b_first + i1; ++b) {
      const int64_t lo = std::max(r0, b * E), hi = std::min(r1, (b + 1) * E);
      for (int64_t r = lo; r < hi; ++r) {
        const float* row = drows + (r - r0) * W;
        if (dh) {
          const int64_t e = r - b * E;
          float* ds = dh + (b * nj + g.send[e]) * H;
          float* dr = dh + (b * nj + g.recv[e]) * H;
          for (int64_t k = 0; k < H; ++k) ds[k] += row[k];
          for (int64_t k = 0; k < H; ++k) dr[k] += row[H + k];
        }
        if (dextra)
          for (int64_t k = 0; k < X; ++k) dextra[r * X + k] += row[2 * H + k];
      }
    }
  });
}

void node2edge_backward(const Exec& ex, const EdgeList& g, const float* d, int64_t B, int64_t H, int64_t X,
                        float* dh, float* dextra) {
  node2edge_rows_backward(ex, g, d, H, X, 0, B * g.edges, dh, X ? dextra : nullptr);
}

void edge2node_forward(const Exec& ex, const EdgeList& g, const float* x, int64_t B, int64_t H, float* out) {
  const int64_t E = g.edges, nj = g.nodes;
  const float denom = float(nj - 1);
  for_range(ex, B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      float* ob = out + b * nj * H;
      for (int64_t i = 0; i < nj * H; ++i) ob[i] = 0.0f;
      for (int64_t k = 0; k < E; ++k) {  // increasing e: the row order of edge2node_mat @ x
        const float* row = x + (b * E + k) * H;
        float* dst = ob + g.recv[k] * H;
        for (int64_t c = 0; c < H; ++c) dst[c] += row[c];
      }
      for (int64_t i = 0; i < nj * H; ++i) ob[i] /= denom;
    }
  });
}

void edge2node_backward(const Exec& ex, const EdgeList& g, const float* d, int64_t B, int64_t H, float* dx) {
  const int64_t E = g.edges, nj = g.nodes;
  const float denom = float(nj - 1);
  for_range(ex, B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b)
      for (int64_t k = 0; k < E; ++k) {
        const float* src = d + (b * nj + g.recv[k]) * H;
        float* dst = dx + (b * E + k) * H;
        for (int64_t c = 0; c < H; ++c) dst[c] += src[c] / denom;
      }
  });
}

}  // namespace rc::kernels

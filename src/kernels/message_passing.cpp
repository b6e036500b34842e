// Node <-> edge message passing, paper Eq. 5 (see message_passing.hpp). Split over samples only,
// so every sum runs in the same order for any thread count.
#include "kernels/message_passing.hpp"

#include <cstring>

namespace rc::kernels {

void node2edge_forward(const Exec& ex, const EdgeList& g, const float* h, int64_t B, int64_t H, const float* extra,
                       int64_t X, float* out) {
  const int64_t E = g.edges, nj = g.nodes, W = 2 * H + X;
  for_range(ex, B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b)
      for (int64_t e = 0; e < E; ++e) {
        float* row = out + (b * E + e) * W;
        std::memcpy(row, h + (b * nj + g.send[e]) * H, sizeof(float) * size_t(H));
        std::memcpy(row + H, h + (b * nj + g.recv[e]) * H, sizeof(float) * size_t(H));
        if (X) std::memcpy(row + 2 * H, extra + (b * E + e) * X, sizeof(float) * size_t(X));
      }
  });
}

void node2edge_backward(const Exec& ex, const EdgeList& g, const float* d, int64_t B, int64_t H, int64_t X,
                        float* dh, float* dextra) {
  const int64_t E = g.edges, nj = g.nodes, W = 2 * H + X;
  if (dh) {
    for_range(ex, B, 1, [&](int64_t b0, int64_t b1) {
      for (int64_t b = b0; b < b1; ++b)
        for (int64_t e = 0; e < E; ++e) {
          const float* row = d + (b * E + e) * W;
          float* ds = dh + (b * nj + g.send[e]) * H;
          float* dr = dh + (b * nj + g.recv[e]) * H;
          for (int64_t k = 0; k < H; ++k) ds[k] += row[k];
          for (int64_t k = 0; k < H; ++k) dr[k] += row[H + k];
        }
    });
  }
  if (dextra) {
    for (int64_t r = 0; r < B * E; ++r)
      for (int64_t k = 0; k < X; ++k) dextra[r * X + k] += d[r * W + 2 * H + k];
  }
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

// The relation encoder's message passing over the fully connected joint graph (paper Eq. 5,
// NRI-style; docs/model.md step 2). Edge e goes from send[e] to recv[e]; E = nj (nj - 1).
//   node2edge: out[b, e] = [h[b, send[e]], h[b, recv[e]], extra[b, e]]      [B, E, 2H + X]
//   edge2node: out[b, j] = sum_{e: recv[e] = j} x[b, e] / (nj - 1)           [B, nj, H]
//              (edge2node_mat @ x / (nj - 1), summed in increasing e)
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

struct EdgeList {
  const int64_t* send = nullptr;
  const int64_t* recv = nullptr;
  int64_t edges = 0;
  int64_t nodes = 0;
};

// extra [B, E, X] may be null with X = 0.
void node2edge_forward(const Exec& ex, const EdgeList& g, const float* h, int64_t batch, int64_t H,
                       const float* extra, int64_t X, float* out);
// dh += scatter of the first two column groups (may be null); dextra += the last X columns (may be null).
void node2edge_backward(const Exec& ex, const EdgeList& g, const float* dout, int64_t batch, int64_t H, int64_t X,
                        float* dh, float* dextra);

// The same, row by row: rows [r0, r1) of node2edge's output (row r = b E + e, r1 <= B E) into
// `out` (row r0 first). For ops that gather the concatenated edge input a chunk at a time.
void node2edge_rows(const Exec& ex, const EdgeList& g, const float* h, int64_t H, const float* extra, int64_t X,
                    int64_t r0, int64_t r1, float* out);
// node2edge_backward for rows [r0, r1) of dout, held in `drows` (row r0 first). Each node adds its
// edges in increasing e, so consecutive calls over ascending ranges give node2edge_backward's
// sums bit for bit.
void node2edge_rows_backward(const Exec& ex, const EdgeList& g, const float* drows, int64_t H, int64_t X,
                             int64_t r0, int64_t r1, float* dh, float* dextra);

// out [B, nj, H] is overwritten.
void edge2node_forward(const Exec& ex, const EdgeList& g, const float* x, int64_t batch, int64_t H, float* out);
// dx [B, E, H] += dout[b, recv[e]] / (nj - 1).
void edge2node_backward(const Exec& ex, const EdgeList& g, const float* dout, int64_t batch, int64_t H, float* dx);

}  // namespace rc::kernels

// Eq. 5's v -> e message and the first layer of the edge MLP that reads it, as one op:
//   y = ELU(node2edge(h, extra) W^T + b)      h [B, nj, H], extra [B, E, X] or undefined
// with the numbers of nn::linear_elu(node2edge(g, h, extra), W, b) bit for bit. The concatenated
// edge input [B, E, 2H + X] is never kept whole: the forward gathers it `chunk_rows` rows at a
// time into scratch, and the backward gathers it again for dW = dz^T x (docs/memory.md).
// At batch 128 (21 joints, width 256) that input is 110 MB for mlp2 and 165 MB for mlp4, and
// its gradient as much again.
//
// Why the chunks change no bit: rows are independent in y and in dx = dz W; the GEMM sums dW's K
// (the rows) in fixed blocks of 256 into C in ascending order, so chunks of a multiple of 256
// rows accumulated into dW in order make the same additions (docs/numerics.md); db is summed
// over all rows at once; and node2edge's scatter takes the chunks in ascending order.
#pragma once

#include <cstdint>

#include "autodiff/var.hpp"
#include "model/joint_graph.hpp"
#include "nn/linear.hpp"

namespace rc::model {

inline constexpr int64_t kEdgeChunkRows = 16 * 256;  // 12.6 MB of mlp4's input per chunk

// chunk_rows must be a positive multiple of 256 (tests use small chunks to cross boundaries).
ad::Var node2edge_linear_elu(const JointGraph& g, const ad::Var& h, const ad::Var& extra, const nn::Linear& l,
                             int64_t chunk_rows = kEdgeChunkRows);

}  // namespace rc::model

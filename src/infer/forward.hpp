// pred_1 of ResChunk in eval mode (paper Sec. 3.2-3.4) over a validated blob and a planned arena:
//   h = tanh(BN(GC_start(x)))                                     start_gcn (Eq. 1)
//   for chunk c = 1..n:  h = P(S_c(h), h)                         gc_block_c, PONO gate (Eq. 2)
//                        o = E(h); frames of chunk c from o        shared decoder end_gcn_1, Eq. 3
// S_c and the first part of E are GC blocks z = z + L2(L1(z)), L = tanh(BN(GraphConv)), as many
// and wired as blob_format.hpp's layer table says.
// The encoder, Gumbel sample, clustering and coarse branch do not influence pred_1 in eval mode
// (no dropout, BatchNorm from running statistics), so they are not here (docs/inference.md).
#pragma once

#include "infer/blob_view.hpp"
#include "infer/plan.hpp"

namespace rc::infer {

// weights: start of the tensor data in native byte order (the blob's own bytes at data_offset
// on little-endian hosts, the arena copy on big-endian ones). arena: 64-byte aligned.
void predict_pred1(const BlobView& v, const unsigned char* weights, const Plan& plan, float* arena, const float* x,
                   int batch, float* y);

}  // namespace rc::infer

// pred_1 of ResChunk in eval mode (paper Sec. 3.2-3.4), the one eval-mode trunk of the project:
//   h = tanh(BN(GC_start(x)))                                     start_gcn (Eq. 1)
//   for chunk c = 1..n:  h = P(S_c(h), h)                         gc_block_c, PONO gate (Eq. 2)
//                        o = E(h); frames of chunk c from o        shared decoder end_gcn_1, Eq. 3
// S_c and the first part of E are GC blocks z = z + L2(L1(z)), L = tanh(BN(GraphConv)), as many
// and wired as blob_format.hpp's layer table says.
// The encoder, Gumbel sample, clustering and coarse branch do not influence pred_1 in eval mode
// (no dropout, BatchNorm from running statistics), so they are not here (docs/inference.md).
//
// Two callers: the C API over a validated blob (api.cpp: serial, GEMM scratch in the arena) and
// the host's prediction of a live model (model/pool_predict.cpp: the thread pool, the model's
// own tensors). Both reach the weights through a Trunk.
#pragma once

#include <cstddef>
#include <cstdint>

#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "infer/plan.hpp"
#include "kernels/exec.hpp"

namespace rc::infer {

// What the trunk computes with: its sizes and switches, and every tensor of the layer table in
// native byte order, read only. Plain function pointers over a caller-owned source: no heap.
struct Trunk {
  TrunkDims dims;
  bool pono = true;          // Eq. 2 gate; false: the NoPONO ablation (a + b)
  bool chunk_level = false;  // Eq. 3 as written; false: frame-cumulative (the authors' code)
  bool folded = false;       // BatchNorm stored as scale and shift (roles kBnScale, kBnShift)
  double bn_eps = 0.0, pono_eps = 0.0;  // the values the model computes with
  const void* source = nullptr;
  const float* (*tensor)(const void* source, uint32_t layer, uint32_t role) = nullptr;
  uint32_t (*chunk_length)(const void* source, uint32_t chunk) = nullptr;
};

// A validated blob's tensors: weights = the start of the tensor data in native byte order (the
// blob's own bytes at data_offset on little-endian hosts, the arena copy on big-endian ones).
struct BlobWeights {
  const BlobView* view;
  const unsigned char* weights;
};
// The trunk of a blob; `source` must outlive it.
Trunk blob_trunk(const BlobWeights* source);

// The core's serial Exec: GEMM packing scratch from the plan's region of the arena.
struct ArenaScratch {
  float* p;
  size_t floats;
};
kernels::Exec arena_exec(ArenaScratch* scratch);

// x [batch, K, t_in] -> y [batch, K, t_out], in passes of plan.sub_batch samples (plan.hpp: the
// same numbers as one pass). arena: plan.bytes of it from a 64-byte aligned start; plan made for
// `t.dims` and at least min(batch, kSubBatch) samples.
void predict_pred1(const kernels::Exec& ex, const Trunk& t, const Plan& plan, float* arena, const float* x,
                   int64_t batch, float* y);

}  // namespace rc::infer

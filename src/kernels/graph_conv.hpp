// Graph convolution, paper Eq. 1 without the nonlinearity (as the authors' code computes it):
//   S = h W,  z = att S + bias;  h [B,K,a], W [a,b] (GraphConvolution layout [in, out]),
//   att [K,K] learned and shared by the batch, bias [b] added to every node.
// h W is ONE GEMM over all B*K rows; att (.) is gemm_batched with the shared att.
// The backward needs S (for d att) and h (for d W).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

// S [B*K, b] = h W;  z [B, K, b] = att S[b] + bias.
void graph_conv_forward(const Exec& ex, const float* h, int64_t batch, int64_t nodes, int64_t in, int64_t out,
                        const float* weight, const float* att, const float* bias, float* S, float* z);
// The second half alone: z [B, K, b] = att S[b] + bias, the same numbers graph_conv_forward
// writes (the fused GC layer recomputes z from the S it keeps instead of keeping xhat).
void graph_conv_propagate(const Exec& ex, const float* S, int64_t batch, int64_t nodes, int64_t out,
                          const float* att, const float* bias, float* z);

// GEMM packing scratch (Exec::thread_scratch floats) graph_conv_forward asks for at most: the
// larger of its two products' gemm_scratch_floats (any_target: gemm_scratch_floats_any_target).
size_t graph_conv_forward_gemm_floats(int64_t batch, int64_t nodes, int64_t in, int64_t out, bool any_target = false);

// Floats of `scratch` graph_conv_backward needs: B*K*K (per-sample d att) + B*K*b (dS).
size_t graph_conv_backward_scratch(int64_t batch, int64_t nodes, int64_t out);

// From dz [B,K,b]: dbias += sum dz; datt += sum_b dz[b] S[b]^T (summed over b in double, fixed
// order); dS = att^T dz; dweight += h^T dS; dh = (or += if accumulate) dS W^T.
// Null outputs are skipped.
void graph_conv_backward(const Exec& ex, const float* dz, const float* h, const float* S, int64_t batch,
                         int64_t nodes, int64_t in, int64_t out, const float* weight, const float* att,
                         float* dh, bool accumulate, float* dweight, float* datt, float* dbias,
                         float* scratch);

}  // namespace rc::kernels

// Graph convolution (paper Eq. 1 without the nonlinearity, as in the code):
//   out = att @ (h @ W) + bias;  h [B,K,a], W [a,b] (GraphConvolution layout: [in, out]),
//   att [K,K] learned and shared by the batch, bias [b] added to every node.
// h @ W is ONE GEMM over all B*K rows; att @ (.) is gemm_batched with the shared att.
// The backward needs S = h @ W (for d att) and h (for d W). Kernels exposed for the fused
// GraphConv+flatBN+tanh layer (gc_block.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "nn/state.hpp"

namespace rc::nn {

// S = h W  [B*K, b];  z = att S[b] + bias  [B, K, b].
void graph_conv_forward(const float* h, int64_t batch, int64_t nodes, int64_t in, int64_t out,
                        const float* weight, const float* att, const float* bias, float* S,
                        float* z);
// From dz [B,K,b]: dbias += sum dz; dS = att^T dz; datt += sum_b dz[b] S[b]^T;
// dweight += h^T dS; dh (= or += if accumulate) dS W^T. Null outputs are skipped.
void graph_conv_backward(const float* dz, const float* h, const float* S, int64_t batch,
                         int64_t nodes, int64_t in, int64_t out, const float* weight,
                         const float* att, float* dh, bool accumulate, float* dweight,
                         float* datt, float* dbias);

// The differentiable op: h [B,K,a] -> [B,K,b].
ad::Var graph_conv(const ad::Var& h, const ad::Var& weight, const ad::Var& att, const ad::Var& bias);

struct GraphConv {
  ad::Var weight, att, bias;  // [in, out], [K, K], [out]
  GraphConv() = default;
  GraphConv(int in, int out, int nodes);
  // U(-1/sqrt(out), 1/sqrt(out)) for weight, att and bias (the reference's reset_parameters).
  void init_uniform(core::Rng& rng);
  int64_t in() const { return weight.value().dim(0); }
  int64_t out() const { return weight.value().dim(1); }
  ad::Var forward(const ad::Var& h) const { return graph_conv(h, weight, att, bias); }
  void visit(StateVisitor& v, const std::string& prefix);  // weight, att, bias
};

}  // namespace rc::nn

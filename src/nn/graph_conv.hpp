// Graph convolution (paper Eq. 1 without the nonlinearity, as in the code):
//   out = att @ (h @ W) + bias;  h [B,K,a], W [a,b] (GraphConvolution layout: [in, out]),
//   att [K,K] learned and shared by the batch, bias [b] added to every node.
// h @ W is ONE GEMM over all B*K rows; att @ (.) is gemm_batched with the shared att.
// The forward and backward math is kernels/graph_conv.hpp (also used by the fused layer,
// kernels/gc_layer.hpp); the backward keeps S = h @ W (for d att) and h (for d W).
#pragma once

#include <cstdint>
#include <string>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "nn/state.hpp"

namespace rc::nn {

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

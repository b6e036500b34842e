// torch.nn.Linear: y = x W^T + b over the last axis of x [..., in] (all leading axes are rows),
// weight [out, in] (PyTorch layout), bias [out]. Forward and backward are each one GEMM over all
// rows (plus a column sum for the bias). Used by the relation encoder (Eq. 4-5).
#pragma once

#include <string>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "nn/state.hpp"

namespace rc::nn {

// The differentiable op: x [..., in], weight [out, in], bias [out] -> [..., out].
ad::Var linear(const ad::Var& x, const ad::Var& weight, const ad::Var& bias);
// Fused elu(linear(x, weight, bias)): the same numbers as nn::elu(nn::linear(...)) (tests require
// it bit for bit), with ELU applied in place, so the pre-activation is never kept for the
// backward (the ELU derivative is formed from the output).
ad::Var linear_elu(const ad::Var& x, const ad::Var& weight, const ad::Var& bias);

struct Linear;
// ELU(l(x)): fused, nn::linear_elu; else the separate ops it is tested against (nn::LayerPath's
// composite twin). Same numbers either way.
ad::Var linear_then_elu(const Linear& l, const ad::Var& x, bool fused);

struct Linear {
  ad::Var weight, bias;  // [out, in], [out]
  Linear() = default;
  Linear(int in, int out);
  // xavier_normal (std = sqrt(2 / (in + out))) weight, constant bias (the encoder's init).
  void init_xavier(core::Rng& rng, float bias_value);
  ad::Var forward(const ad::Var& x) const { return nn::linear(x, weight, bias); }
  void visit(StateVisitor& v, const std::string& prefix);
};

}  // namespace rc::nn

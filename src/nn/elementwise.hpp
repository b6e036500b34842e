// The few elementwise layer ops the model needs outside the fused layers, on the tape (the
// forward and backward math is kernels/activations.hpp): same-shape add (GC_Block's identity skip), ELU (derivative formed from the
// output, as torch does for the reference's in-place ELU), tanh and inverted dropout.
// No broadcasting: shapes must match exactly. p must be in [0, 1).
#pragma once

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "kernels/dropout_mask.hpp"

namespace rc::nn {

ad::Var add(const ad::Var& a, const ad::Var& b);   // a + b, same shape
ad::Var elu(const ad::Var& x);                     // x > 0 ? x : exp(x) - 1; d = y > 0 ? 1 : y + 1
ad::Var tanh(const ad::Var& x);                    // d = 1 - y^2
// Train and p > 0: x * mask_i, mask_i = 1/(1-p) if u_i >= p else 0, u_i from the counter-based
// stream of one key = rng.next_u64() (kernels/dropout_mask.hpp, docs/rng.md). Otherwise the
// identity (no draws). The tape keeps the key, not the mask.
ad::Var dropout(const ad::Var& x, float p, bool training, core::Rng& rng);
// x * mask for a given scale mask of x's shape (golden tests inject the oracle's masks).
ad::Var dropout_with_mask(const ad::Var& x, const core::Tensor& mask);
// The scale mask (0 or 1/(1-p)) dropout would use; empty tensor if dropout is the identity.
core::Tensor dropout_mask(const core::Shape& shape, float p, bool training, core::Rng& rng);
// Is dropout active (train and p > 0)? Throws rc::Error unless p is in [0, 1).
bool dropout_active(float p, bool training);
// The key of one mask (one rng.next_u64()), as dropout and dropout_mask draw it; p in (0, 1).
kernels::DropoutKey draw_dropout_key(float p, core::Rng& rng);

}  // namespace rc::nn

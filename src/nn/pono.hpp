// PONO gate (paper Eq. 2, as the code computes it; docs/model.md "Building blocks"):
//   P(a, b) = (a - mean_k a) / sqrt(var_k a + eps) * sigmoid(b),  a, b [B, K, F]
// mean and the UNBIASED variance (/(K-1)) over the K nodes, per sample and feature, in double.
// a is a GC block's output and b its input (the reference's split of cat(block(h), h)).
// The forward and backward math is kernels/pono.hpp.
// The paper's a - mean(a)/std(a) is a typo for the positional normalisation used here.
#pragma once

#include "autodiff/var.hpp"

namespace rc::nn {

ad::Var pono_gate(const ad::Var& a, const ad::Var& b, float eps);

}  // namespace rc::nn

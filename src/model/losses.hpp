// The training objective (paper Eq. 7-8, as the code computes them; docs/model.md steps 7 and 10).
//   Eq. 7 (code): kl = mean_b mean_e sum_k p (log(p + kl_eps) - log_prior_k), p = softmax(logits),
//          log_prior = float32(log([no_edge_prior, (1 - no_edge_prior)/(types-1), ...])).
//   Eq. 8 (code): nll(A, P) = sum_{b,k,t} (A - P)^2 / (2 variance) / K  (divided by the node
//          count only); loss = kl + nll(y, pred_1) + nll(y_scale, pred_2), in that order.
// Sums over the batch accumulate in double.
#pragma once

#include "autodiff/var.hpp"
#include "core/tensor.hpp"

namespace rc::model {

// logits [B, E, types] -> scalar
ad::Var kl_categorical(const ad::Var& logits, float no_edge_prior, float eps);
// pred [B, K, T] (differentiable), target [B, K, T] (data) -> scalar
ad::Var gaussian_nll(const core::Tensor& target, const ad::Var& pred, float variance);

}  // namespace rc::model

// The training objective's terms (paper Eq. 7-8, as the authors' code computes them; docs/model.md steps 7 and 10).
//   Eq. 7 (KL to the edge prior): p = softmax(logits) over types,
//       kl = (1/B) sum_b (1/E) sum_e sum_k p (log(p + eps) - log prior_k),
//       prior_0 = no_edge_prior, prior_k = (1 - no_edge_prior) / (types - 1)
//   Eq. 8 (Gaussian NLL with fixed variance): nll = sum_i (y_i - pred_i)^2 / (2 var) / K
// Scalars are summed in double in index order.
#pragma once

#include <cstdint>

namespace rc::kernels {

// log_prior [types] from no_edge_prior (as torch's decimal).
void kl_log_prior(double no_edge_prior, int64_t types, float* log_prior);
// logits [B, E, types] -> returns kl; prob [B*E*types] (softmax) kept for the backward.
double kl_categorical_forward(const float* logits, int64_t batch, int64_t edges, int64_t types,
                              const float* log_prior, float eps, float* prob);
// dlogits [B, E, types] = d kl / d logits * dkl (written).
void kl_categorical_backward(float dkl, const float* prob, const float* log_prior, int64_t batch, int64_t edges,
                             int64_t types, float eps, float* dlogits);

// two_var = float(2 * var) (torch: 2 * 5e-5 as a Python float). Returns nll; n = B*K*T.
float gaussian_nll_forward(const float* target, const float* pred, int64_t n, int64_t nodes, float two_var);
// dpred (written) = d nll / d pred * dnll.
void gaussian_nll_backward(float dnll, const float* target, const float* pred, int64_t n, int64_t nodes,
                           float two_var, float* dpred);

}  // namespace rc::kernels

// PONO gate, paper Eq. 2 as the authors' code computes it (docs/model.md "Building blocks"):
//   P(a, b) = (a - mean_k a) / sqrt(var_k a + eps) * sigmoid(b),   a, b [B, K, F]
// mean and the UNBIASED variance (/(K-1)) over the K nodes, per sample and feature, in double.
// a is a chunk's GC block output and b its input (the reference's split of cat(block(h), h)).
// The paper's a - mean(a)/std(a) is a typo for this positional normalisation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

// Doubles of `stats` pono_forward needs: 2*B*F (per-sample mean and variance).
size_t pono_forward_scratch(int64_t batch, int64_t features);

// out = P(a, b). norm (= (a - mean) / std), gate (= sigmoid(b)) [B,K,F] and inv_std [B,F] are
// written when not null (the backward needs them; K >= 2). eps as torch's decimal.
void pono_forward(const Exec& ex, const float* a, const float* b, int64_t batch, int64_t nodes, int64_t features,
                  double eps, float* out, float* norm, float* gate, float* inv_std, double* stats);

// Doubles of `stats` pono_backward needs: 2*B*F.
size_t pono_backward_scratch(int64_t batch, int64_t features);

// da = (dn - mean_k dn - n sum_k(dn n) / (K - 1)) / std with dn = dP sigmoid(b);
// db = dP n s (1 - s). Written (not accumulated) when not null.
void pono_backward(const Exec& ex, const float* dout, const float* norm, const float* gate, const float* inv_std,
                   int64_t batch, int64_t nodes, int64_t features, float* da, float* db, double* stats);

}  // namespace rc::kernels

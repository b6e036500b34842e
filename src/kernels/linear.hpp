// torch.nn.Linear: y = x W^T + b over rows;  x [rows, in], W [out, in], b [out] (or null).
// The relation encoder's MLP layers and its output head (paper Eq. 5's f functions).
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

void linear_forward(const Exec& ex, const float* x, int64_t rows, int64_t in, int64_t out, const float* weight,
                    const float* bias, float* y);

// dx += dy W;  dweight += dy^T x;  dbias += column sums of dy. Null outputs are skipped.
void linear_backward(const Exec& ex, const float* dy, const float* x, int64_t rows, int64_t in, int64_t out,
                     const float* weight, float* dx, float* dweight, float* dbias);

}  // namespace rc::kernels

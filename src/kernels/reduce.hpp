// Column reductions over row-major [rows, cols] float data, accumulated in double and rounded
// once (bias gradients, BatchNorm and PONO statistics). Work is split over column blocks only,
// so every result is the same sequential sum over rows for any thread count.
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

inline constexpr int64_t kColumnBlock = 64;  // columns per task

// out[c] = sum_r x[r, c]   (double)
void column_sums(const Exec& ex, const float* x, int64_t rows, int64_t cols, double* out);
// out[c] = sum_r x[r, c] * y[r, c]   (double)
void column_dot(const Exec& ex, const float* x, const float* y, int64_t rows, int64_t cols, double* out);
// out[c] += float(sum_r x[r, c])   (the bias gradient of a layer applied to every row)
void add_column_sums(const Exec& ex, const float* x, int64_t rows, int64_t cols, float* out);

// dst[i] += src[i]  (a gradient reaching a value through a second path)
void accumulate(const Exec& ex, float* dst, const float* src, int64_t n);

}  // namespace rc::kernels

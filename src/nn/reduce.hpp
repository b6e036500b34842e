// Column reductions over row-major [rows, cols] float data, accumulated in double and rounded
// once (bias gradients, BatchNorm statistics). Work is split over column blocks only, so every
// result is the same sequential sum over rows for any thread count.
#pragma once

#include <cstdint>

namespace rc::nn {

// out[c] = sum_r x[r, c]   (double)
void column_sums(const float* x, int64_t rows, int64_t cols, double* out);
// out[c] = sum_r x[r, c] * y[r, c]   (double)
void column_dot(const float* x, const float* y, int64_t rows, int64_t cols, double* out);
// out[c] += float(sum_r x[r, c])
void add_column_sums(const float* x, int64_t rows, int64_t cols, float* out);

}  // namespace rc::nn

// Column sums over row-major [rows, cols] float data, accumulated in double and rounded once
// (bias gradients, GraphConv's d att over the batch). Work is split over column blocks only,
// so every result is the same sequential sum over rows for any thread count.
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

inline constexpr int64_t kColumnBlock = 64;  // columns per task

// out[c] += float(sum_r x[r, c])   (the bias gradient of a layer applied to every row)
void add_column_sums(const Exec& ex, const float* x, int64_t rows, int64_t cols, float* out);

}  // namespace rc::kernels

// Column reductions in double (see reduce.hpp).
#include "nn/reduce.hpp"

#include <algorithm>
#include <vector>

#include "core/thread_pool.hpp"

namespace rc::nn {
namespace {
constexpr int64_t kBlock = 64;  // columns per task
}

void column_sums(const float* x, int64_t rows, int64_t cols, double* out) {
  const int64_t blocks = (cols + kBlock - 1) / kBlock;
  core::parallel_for(blocks, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t blk = b0; blk < b1; ++blk) {
      const int64_t c0 = blk * kBlock, c1 = std::min(cols, c0 + kBlock);
      double acc[kBlock] = {};
      for (int64_t r = 0; r < rows; ++r) {
        const float* row = x + r * cols;
        for (int64_t c = c0; c < c1; ++c) acc[c - c0] += double(row[c]);
      }
      for (int64_t c = c0; c < c1; ++c) out[c] = acc[c - c0];
    }
  });
}

void column_dot(const float* x, const float* y, int64_t rows, int64_t cols, double* out) {
  const int64_t blocks = (cols + kBlock - 1) / kBlock;
  core::parallel_for(blocks, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t blk = b0; blk < b1; ++blk) {
      const int64_t c0 = blk * kBlock, c1 = std::min(cols, c0 + kBlock);
      double acc[kBlock] = {};
      for (int64_t r = 0; r < rows; ++r) {
        const float* xr = x + r * cols;
        const float* yr = y + r * cols;
        for (int64_t c = c0; c < c1; ++c) acc[c - c0] += double(xr[c]) * double(yr[c]);
      }
      for (int64_t c = c0; c < c1; ++c) out[c] = acc[c - c0];
    }
  });
}

void add_column_sums(const float* x, int64_t rows, int64_t cols, float* out) {
  std::vector<double> s(static_cast<size_t>(cols));
  column_sums(x, rows, cols, s.data());
  for (int64_t c = 0; c < cols; ++c) out[c] += static_cast<float>(s[size_t(c)]);
}

}  // namespace rc::nn

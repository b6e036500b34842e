// Column sums in double (see reduce.hpp).
#include "kernels/reduce.hpp"

#include <algorithm>

namespace rc::kernels {
void add_column_sums(const Exec& ex, const float* x, int64_t rows, int64_t cols, float* out) {
  const int64_t blocks = (cols + kColumnBlock - 1) / kColumnBlock;
  for_range(ex, blocks, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t blk = b0; blk < b1; ++blk) {
      const int64_t c0 = blk * kColumnBlock, c1 = std::min(cols, c0 + kColumnBlock);
      double acc[kColumnBlock] = {};
      for (int64_t r = 0; r < rows; ++r) {
        const float* row = x + r * cols;
        for (int64_t c = c0; c < c1; ++c) acc[c - c0] += double(row[c]);
      }
      for (int64_t c = c0; c < c1; ++c) out[c] += static_cast<float>(acc[c - c0]);
    }
  });
}

}  // namespace rc::kernels

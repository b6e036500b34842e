// GEMM micro-kernel: one kMR x kNR block of C from packed A and B panels (gemm_micro.hpp).
//
// Plain loops over compile-time sizes: at -O3 GCC keeps the kMR*kNR accumulators in vector
// registers, broadcasts one A value and multiplies it with kNR/width B vectors per step. This
// is the only file built with -ffp-contract=fast, so `acc += a*b` becomes one fused
// multiply-add per term where the target has FMA (docs/numerics.md). Each accumulator sums its
// kc products in ascending p, whatever the block's position in C.
#include "kernels/gemm_micro.hpp"

namespace rc::kernels::detail {

void gemm_micro_kernel(int64_t kc, const float* __restrict a_panel, const float* __restrict b_panel,
                       float* __restrict c, int64_t ldc, float alpha, float beta, bool first) {
  constexpr int MR = kGemmMR;
  constexpr int NR = kGemmNR;
  float acc[MR][NR] = {};
  for (int64_t p = 0; p < kc; ++p) {
    const float* ap = a_panel + p * MR;
    const float* bp = b_panel + p * NR;
    for (int i = 0; i < MR; ++i) {
      const float ai = ap[i];
      for (int j = 0; j < NR; ++j) acc[i][j] += ai * bp[j];
    }
  }
  for (int i = 0; i < MR; ++i) {
    float* ci = c + i * ldc;
    if (!first) {
      for (int j = 0; j < NR; ++j) ci[j] += alpha * acc[i][j];
    } else if (beta == 0.0f) {   // BLAS: C's old contents (even NaN) are ignored
      for (int j = 0; j < NR; ++j) ci[j] = alpha * acc[i][j];
    } else {
      for (int j = 0; j < NR; ++j) ci[j] = alpha * acc[i][j] + beta * ci[j];
    }
  }
}

}  // namespace rc::kernels::detail

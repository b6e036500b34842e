// Matrix multiplication, the project's only hot kernel.
//
//   C[M,N] = alpha * op(A)[M,K] * op(B)[K,N] + beta * C      (row-major, leading dimensions)
//   op(X) = X or X^T (trans_a / trans_b).
//
// gemm() is cache-blocked, vectorisable and runs on the thread pool. It splits the work by
// output tiles only and sums each C element over K in one fixed order, so results are
// bit-identical for every thread count (not necessarily bit-identical to gemm_naive: the
// blocked kernel may contract multiply-adds into FMA, see docs/numerics.md).
// gemm_naive() is the plain triple loop the tests compare against.
// beta == 0 means C is overwritten (its old contents, even NaN, are ignored), as in BLAS.
// C must not overlap A or B. Bad dimensions, null pointers or too-small leading dimensions
// throw rc::Error.
#pragma once

#include <cstdint>

namespace rc::core {

struct GemmArgs {
  bool trans_a = false, trans_b = false;
  int64_t m = 0, n = 0, k = 0;
  float alpha = 1.0f;
  const float* a = nullptr;
  int64_t lda = 0;  // row stride of A as stored (K if !trans_a, M if trans_a)
  const float* b = nullptr;
  int64_t ldb = 0;  // row stride of B as stored (N if !trans_b, K if trans_b)
  float beta = 0.0f;
  float* c = nullptr;
  int64_t ldc = 0;  // row stride of C (N)
};

void gemm(const GemmArgs& args);
void gemm_naive(const GemmArgs& args);

// `count` independent products; A/B/C of product i start at a + i*stride_a etc. A stride of 0
// shares that operand across the batch (e.g. a [K,K] adjacency times [B,K,F]).
// Threads split over (batch item, output tile); each C element still has one summation order.
void gemm_batched(const GemmArgs& args, int64_t count, int64_t stride_a, int64_t stride_b,
                  int64_t stride_c);

}  // namespace rc::core

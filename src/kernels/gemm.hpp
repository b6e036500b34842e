// Matrix multiplication, the project's hot kernel.
//
//   C[M,N] = alpha * op(A)[M,K] * op(B)[K,N] + beta * C      (row-major, leading dimensions)
//   op(X) = X or X^T (trans_a / trans_b).
//   then, with a bias [N]:  C[i][j] += bias[j]   (a layer's bias, added while the tile is in
//   cache: the same numbers as a separate sweep over C after the product).
//
// gemm() is cache-blocked and vectorisable; with a threaded Exec the output tiles are spread
// over the threads. Each C element is summed over K in one fixed order, so results are
// bit-identical for every thread count (not necessarily bit-identical to gemm_naive: the blocked
// micro-kernel may contract multiply-adds into FMA, see docs/numerics.md).
// gemm_naive() is the plain triple loop the tests compare against.
// beta == 0 means C is overwritten (its old contents, even NaN, are ignored), as in BLAS.
// C must not overlap A or B. Arguments are not checked here (no exceptions in this layer):
// gemm_check() says whether they are valid; the training stack's nn::gemm checks and throws.
// Packing scratch comes from ex.thread_scratch (gemm_scratch_floats(m, n, k) floats per thread).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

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
  const float* bias = nullptr;  // [N] added to every row of C after the product, or null
};

enum class GemmError { Ok, NegativeDim, NullA, SmallLda, NullB, SmallLdb, NullC, SmallLdc, NegativeCount,
                       NegativeStride, OverlappingC };
const char* gemm_error_text(GemmError e);
// Ok or the first problem; count/strides as for gemm_batched (count 1 for a single product).
GemmError gemm_check(const GemmArgs& args, int64_t count = 1, int64_t stride_a = 0, int64_t stride_b = 0,
                     int64_t stride_c = 0);

// Floats of thread scratch one gemm or gemm_batched call of an m x n x k product asks for at
// most, on each thread and for any thread count (64-byte alignment included; 0 when the product
// is empty). It grows with the product up to (16 kGemmMR + 8 kGemmNR) * 256 + 16 floats.
size_t gemm_scratch_floats(int64_t m, int64_t n, int64_t k);
// The largest gemm_scratch_floats(m, n, k) of any target's register block (an arena size that
// holds wherever the code is compiled: reschunk export's model.h).
size_t gemm_scratch_floats_any_target(int64_t m, int64_t n, int64_t k);

void gemm(const Exec& ex, const GemmArgs& args);
void gemm_naive(const GemmArgs& args);

// `count` independent products; A/B/C of product i start at a + i*stride_a etc. A stride of 0
// shares that operand across the batch (e.g. a [K,K] adjacency times [B,K,F]).
// Threads split over (batch item, output tile); each C element still has one summation order.
void gemm_batched(const Exec& ex, const GemmArgs& args, int64_t count, int64_t stride_a, int64_t stride_b,
                  int64_t stride_c);

}  // namespace rc::kernels

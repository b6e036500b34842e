// GEMM micro-kernel: one kMR x kNR block of C from packed A and B panels (gemm_micro.hpp).
//
// Plain loops over compile-time sizes: at -O3 GCC keeps the kMR*kNR accumulators in vector
// registers, broadcasts one A value and multiplies it with kNR/width B vectors per step. Two
// details of the source decide whether it does (on AVX2 a 6x16 block written as a plain loop nest
// compiles to 874 instructions with ~300 stack accesses, 4 GFLOP/s): the rows of a k
// step are a pack expansion, not a loop GCC may leave rolled, and the update of C tests
// first/beta once outside its loops, since a test inside the row loop split its store groups
// (8 + 4 + 2 + 1 + 1 floats) and that split reached back into the accumulators of the k loop. This
// file, like every other, is built with -ffp-contract=off: each multiply-add is written as
// madd(), fused exactly where the target has a single-precision FMA instruction
// (docs/numerics.md), so the rounding does not depend on what the compiler vectorises. Each
// accumulator sums its kc products in ascending p, whatever the block's position in C.
//
// 32-bit ARM with NEON: GCC does not vectorise float arithmetic there without
// -funsafe-math-optimizations (NEON flushes denormals to zero), which this project never uses; an
// intrinsics loop does the same products in the same order (vmla: multiply, round, add, round,
// as the VFP code of the portable loop) and the portable loop stays the fallback (RC_GEMM_PORTABLE
// or no NEON). The only difference: denormal products/sums become zero on the NEON path.
#include "kernels/gemm_micro.hpp"

#include <cstddef>
#include <utility>

#if defined(__ARM_NEON) && !defined(__aarch64__) && !defined(RC_GEMM_PORTABLE)
#include <arm_neon.h>
#define RC_GEMM_NEON32 1
#endif

namespace rc::kernels::detail {
namespace {

// a * b + c: one rounding where the target has a fused single-precision multiply-add
// (__FP_FAST_FMAF: x86-64 with FMA, AArch64, Cortex-M4/M7/M55; s390x has one but GCC does not
// say so), two elsewhere (x86-64 baseline, 32-bit ARM with VFPv3). The builtin, not std::fma: it
// stays one instruction under -ffreestanding, where std::fma would call libm.
#if defined(__FP_FAST_FMAF) || defined(__s390x__)
inline float madd(float a, float b, float c) { return __builtin_fmaf(a, b, c); }
#else
inline float madd(float a, float b, float c) { return a * b + c; }
#endif

// acc[I][j] += a(I) * b[j] for every row I of the block: one k step. `a(I)` is row I's A value
// of the step (from the packed panel, or from A's own rows, see gemm_micro_kernel_rows).
template <int MR, int NR, class AValue, std::size_t... I>
inline void block_step(float (&acc)[MR][NR], AValue a, const float* __restrict b, std::index_sequence<I...>) {
  auto row = [&](float (&r)[NR], float ai) {
    for (int j = 0; j < NR; ++j) r[j] = madd(ai, b[j], r[j]);
  };
  (row(acc[I], a(I)), ...);
}

// The first k step: acc[I][j] = madd(a[I], b[j], 0), the value block_step gives on zeroed
// accumulators (a +0 addend keeps the sign rule of a zero start: +0 + -0 is +0). Used for the 9x32
// AVX-512 block only: there `acc = {}` became a 1152-byte memset call per block, with the
// accumulators loaded back from the stack (5-8% of the samples of a batch-128 inference profile,
// whose adjacency products have kc = 63; about 2% of a training step). On the 4x8 blocks (x86-64
// baseline, aarch64) GCC zeroes registers for a zero start, and the peeled step made it spill.
template <int MR, int NR, class AValue, std::size_t... I>
inline void block_first_step(float (&acc)[MR][NR], AValue a, const float* __restrict b, std::index_sequence<I...>) {
  auto row = [&](float (&r)[NR], float ai) {
    for (int j = 0; j < NR; ++j) r[j] = madd(ai, b[j], 0.0f);
  };
  (row(acc[I], a(I)), ...);
}

// C update: one loop nest per case (see the top of this file for why the test is outside).
template <int MR, int NR>
inline void update_c(const float (&acc)[MR][NR], float* __restrict c, int64_t ldc, float alpha, float beta,
                     bool first) {
  if (!first) {
    for (int i = 0; i < MR; ++i)
      for (int j = 0; j < NR; ++j) c[i * ldc + j] = madd(alpha, acc[i][j], c[i * ldc + j]);
  } else if (beta == 0.0f) {  // BLAS: C's old contents (even NaN) are ignored
    for (int i = 0; i < MR; ++i)
      for (int j = 0; j < NR; ++j) c[i * ldc + j] = alpha * acc[i][j];
  } else {
    for (int i = 0; i < MR; ++i)
      for (int j = 0; j < NR; ++j) c[i * ldc + j] = madd(alpha, acc[i][j], beta * c[i * ldc + j]);
  }
}

// The portable k loop: acc[i][j] = sum_p a_at(p, i) * b[p*ldb + j], p ascending.
template <int MR, int NR, class AAt>
inline void k_loop(float (&acc)[MR][NR], int64_t kc, AAt a_at, const float* __restrict b_panel, int64_t ldb) {
#if defined(__AVX512F__)
  constexpr bool kPeelFirstStep = true;
#else
  constexpr bool kPeelFirstStep = false;
#endif
  int64_t p0 = 0;
  if (kPeelFirstStep && kc > 0) {  // kc = 0 never comes from the driver (K == 0 skips the kernel)
    block_first_step<MR, NR>(acc, [&](std::size_t i) { return a_at(0, i); }, b_panel, std::make_index_sequence<MR>{});
    p0 = 1;
  } else {
    for (int i = 0; i < MR; ++i)
      for (int j = 0; j < NR; ++j) acc[i][j] = 0.0f;
  }
  for (int64_t p = p0; p < kc; ++p)
    block_step<MR, NR>(acc, [&](std::size_t i) { return a_at(p, i); }, b_panel + p * ldb,
                       std::make_index_sequence<MR>{});
}

}  // namespace

void gemm_micro_kernel(int64_t kc, const float* __restrict a_panel, const float* __restrict b_panel, int64_t ldb,
                       float* __restrict c, int64_t ldc, float alpha, float beta, bool first) {
  constexpr int MR = kGemmMR;
  constexpr int NR = kGemmNR;
  float acc[MR][NR];
#if defined(RC_GEMM_NEON32)
  static_assert(MR == 4 && NR == 8, "the NEON loop is written for the 4x8 block");
  float32x4_t c0l = vdupq_n_f32(0.0f), c0h = c0l, c1l = c0l, c1h = c0l, c2l = c0l, c2h = c0l, c3l = c0l, c3h = c0l;
  // One vector load of the 4 A values per step, used by lane (vmla by scalar): no trips through
  // core registers; a pointer end test, not a 64-bit counter (two instructions on 32-bit ARM).
  const float* const a_end = a_panel + kc * MR;
  for (const float *ap = a_panel, *bp = b_panel; ap < a_end; ap += MR, bp += ldb) {
    const float32x4_t a = vld1q_f32(ap);
    const float32x2_t a01 = vget_low_f32(a), a23 = vget_high_f32(a);
    const float32x4_t bl = vld1q_f32(bp), bh = vld1q_f32(bp + 4);
    c0l = vmlaq_lane_f32(c0l, bl, a01, 0), c0h = vmlaq_lane_f32(c0h, bh, a01, 0);
    c1l = vmlaq_lane_f32(c1l, bl, a01, 1), c1h = vmlaq_lane_f32(c1h, bh, a01, 1);
    c2l = vmlaq_lane_f32(c2l, bl, a23, 0), c2h = vmlaq_lane_f32(c2h, bh, a23, 0);
    c3l = vmlaq_lane_f32(c3l, bl, a23, 1), c3h = vmlaq_lane_f32(c3h, bh, a23, 1);
  }
  vst1q_f32(acc[0], c0l), vst1q_f32(acc[0] + 4, c0h), vst1q_f32(acc[1], c1l), vst1q_f32(acc[1] + 4, c1h);
  vst1q_f32(acc[2], c2l), vst1q_f32(acc[2] + 4, c2h), vst1q_f32(acc[3], c3l), vst1q_f32(acc[3] + 4, c3h);
#else
  k_loop<MR, NR>(acc, kc, [&](int64_t p, std::size_t i) { return a_panel[p * MR + int64_t(i)]; }, b_panel, ldb);
#endif
  update_c<MR, NR>(acc, c, ldc, alpha, beta, first);
}

#if defined(__AVX512F__)
namespace {
// The block with A read in place: a_at(p, i) is row i's A value of k step p.
template <class AAt>
inline void in_place_block(int64_t kc, AAt a_at, const float* __restrict b_panel, int64_t ldb, float* __restrict c,
                           int64_t ldc, float alpha, float beta, bool first) {
  float acc[kGemmMR][kGemmNR];
  k_loop<kGemmMR, kGemmNR>(acc, kc, a_at, b_panel, ldb);
  update_c<kGemmMR, kGemmNR>(acc, c, ldc, alpha, beta, first);
}
}  // namespace

void gemm_micro_kernel_rows(int64_t kc, const float* __restrict a, int64_t lda, const float* __restrict b_panel,
                            int64_t ldb, float* __restrict c, int64_t ldc, float alpha, float beta, bool first) {
  in_place_block(kc, [&](int64_t p, std::size_t i) { return a[int64_t(i) * lda + p]; }, b_panel, ldb, c, ldc, alpha,
                 beta, first);
}

void gemm_micro_kernel_trans_a(int64_t kc, const float* __restrict a, int64_t lda, const float* __restrict b_panel,
                               int64_t ldb, float* __restrict c, int64_t ldc, float alpha, float beta, bool first) {
  in_place_block(kc, [&](int64_t p, std::size_t i) { return a[p * lda + int64_t(i)]; }, b_panel, ldb, c, ldc, alpha,
                 beta, first);
}
#endif

}  // namespace rc::kernels::detail

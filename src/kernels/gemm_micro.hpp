// Internal interface between the GEMM driver (gemm.cpp) and its micro-kernel (gemm_micro.cpp).
//
// The micro-kernel computes one kMR x kNR block of C from packed panels:
//   acc[i][j] = sum_{p = 0..kc-1} a_panel[p*kMR + i] * b_panel[p*ldb + j]   (p ascending)
//   first block of K:  C = alpha*acc (beta == 0)  or  alpha*acc + beta*C
//   later blocks:      C = C + alpha*acc
// Register-block sizes follow the vector registers the compiler targets: kGemmNR = two vectors of
// floats, kGemmMR rows such that the 2 kGemmMR accumulators, the 2 B vectors and the broadcast A
// value stay in the register file with room left for the compiler's temporaries (measured: a
// block that fills all 16 registers of AVX2 spilled accumulators on every k step). They change
// speed, never which products are summed in which order. Not part of the public API. The loop
// each target gets: data_tools/check_gemm_vectorised.sh; speeds: docs/inference.md "Speed".
#pragma once

#include <cstdint>

namespace rc::kernels::detail {

#if defined(__AVX512F__)
inline constexpr int kGemmVecFloats = 16;  // zmm; 32 registers
inline constexpr int kGemmMR = 9;          // 18 zmm accumulators + 2 B vectors + 1 broadcast
#elif defined(__AVX__)
inline constexpr int kGemmVecFloats = 8;   // ymm; 16 registers (AVX, AVX2, x86-64-v3)
// 8 ymm accumulators + 2 B vectors + 1 broadcast = 11 of 16. 6 rows (12 + 3 = 15) left no
// register to spare and spilled 5 accumulators per k step: 47 instead of 89 GFLOP/s.
inline constexpr int kGemmMR = 4;
#else
// 128-bit vectors (x86-64 SSE2 baseline, aarch64 NEON, armhf -mfpu=neon): 4x8 = 8 accumulators.
// GCC 12 keeps these in registers (8 multiply + 8 add, or 8 fmla, per k step); 6x8 made it
// spill and shuffle (1.2 GFLOP/s instead of ~10 on x86-64 baseline). data_tools/
// check_gemm_vectorised.sh shows the generated loop for each target.
inline constexpr int kGemmVecFloats = 4;
inline constexpr int kGemmMR = 4;
#endif
inline constexpr int kGemmNR = 2 * kGemmVecFloats;

// Every register block above (MR, NR), for sizes that must hold on any target (gemm.hpp's
// gemm_scratch_floats_any_target).
struct GemmBlock {
  int mr, nr;
};
inline constexpr GemmBlock kGemmBlocks[] = {{9, 32}, {4, 16}, {4, 8}};
static_assert([] {
  for (const GemmBlock& b : kGemmBlocks)
    if (b.mr == kGemmMR && b.nr == kGemmNR) return true;
  return false;
}(), "kGemmBlocks must list this target's register block");

// b_panel's rows are ldb floats apart: kGemmNR for a packed panel, or B's own row stride when
// the driver reads a non-transposed B in place (gemm.cpp).
void gemm_micro_kernel(int64_t kc, const float* a_panel, const float* b_panel, int64_t ldb, float* c, int64_t ldc,
                       float alpha, float beta, bool first);

// The same block with A read in place from kGemmMR rows of a row-major A, lda floats apart:
//   acc[i][j] = sum_p a[i*lda + p] * b_panel[p*ldb + j]   (the same products in the same order)
// It saves the driver packing a non-transposed A.
// AVX-512 only (kGemmReadsARows): there GCC 12 compiles it to the packed kernel's loop with the
// nine broadcasts from row addresses (31 instructions per k step, as check_gemm_vectorised.sh
// shows); for the 8- and 4-float blocks it vectorised the loop over k instead, with shuffles
// (2583 and 1114 instructions on x86-64-v3 and SSE2), so those targets keep packing A.
// Declared everywhere, defined only where kGemmReadsARows: callers guard it with `if constexpr`.
#if defined(__AVX512F__)
inline constexpr bool kGemmReadsARows = true;
#else
inline constexpr bool kGemmReadsARows = false;
#endif
void gemm_micro_kernel_rows(int64_t kc, const float* a, int64_t lda, const float* b_panel, int64_t ldb, float* c,
                            int64_t ldc, float alpha, float beta, bool first);

// The same block from a transposed A read in place, where a k step's kGemmMR values are
// consecutive in A's row p, lda floats apart:
//   acc[i][j] = sum_p a[p*lda + i] * b_panel[p*ldb + j]   (the same products in the same order)
// It saves packing the A of dW = H^T dY (131-138 -> 144-154 GFLOP/s on one thread). Like
// gemm_micro_kernel_rows: AVX-512 only (a run-time A stride gave the 8-float block a loop with
// shuffles, 24 instructions for 8 FMAs instead of 19 on x86-64-v3), declared everywhere.
void gemm_micro_kernel_trans_a(int64_t kc, const float* a, int64_t lda, const float* b_panel, int64_t ldb, float* c,
                               int64_t ldc, float alpha, float beta, bool first);

}  // namespace rc::kernels::detail

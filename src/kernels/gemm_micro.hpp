// Internal interface between the GEMM driver (gemm.cpp) and its micro-kernel (gemm_micro.cpp).
//
// The micro-kernel computes one kMR x kNR block of C from packed panels:
//   acc[i][j] = sum_{p = 0..kc-1} a_panel[p*kMR + i] * b_panel[p*ldb + j]   (p ascending)
//   first block of K:  C = alpha*acc (beta == 0)  or  alpha*acc + beta*C
//   later blocks:      C = C + alpha*acc
// Register-block sizes follow the vector width the compiler targets (AVX-512: 16 floats per
// register, AVX: 8, otherwise 4); they change speed, never which products are summed in which
// order. Not part of the public API.
#pragma once

#include <cstdint>

namespace rc::kernels::detail {

#if defined(__AVX512F__)
inline constexpr int kGemmMR = 9;    // 18 zmm accumulators + 2 B vectors + 1 broadcast
inline constexpr int kGemmNR = 32;
#elif defined(__AVX__)
inline constexpr int kGemmMR = 6;    // 12 ymm accumulators + 2 B vectors + 1 broadcast
inline constexpr int kGemmNR = 16;
#else
// 128-bit vectors (x86-64 SSE2 baseline, aarch64 NEON, armhf -mfpu=neon): 4x8 = 8 accumulators.
// GCC 12 keeps these in registers (8 multiply + 8 add, or 8 fmla, per k step); 6x8 made it
// spill and shuffle (1.2 GFLOP/s instead of ~10 on x86-64 baseline). data_tools/
// check_gemm_vectorised.sh shows the generated loop for each target.
inline constexpr int kGemmMR = 4;
inline constexpr int kGemmNR = 8;
#endif

// b_panel's rows are ldb floats apart: kGemmNR for a packed panel, or B's own row stride when
// the driver reads a non-transposed B in place (gemm.cpp).
void gemm_micro_kernel(int64_t kc, const float* a_panel, const float* b_panel, int64_t ldb, float* c, int64_t ldc,
                       float alpha, float beta, bool first);

}  // namespace rc::kernels::detail

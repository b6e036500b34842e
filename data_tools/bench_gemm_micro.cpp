// GFLOP/s of the GEMM micro-kernel alone (src/kernels/gemm_micro.cpp) on one block, packed panels
// in L1, kc = 256, CPU time: how close the register block a target gets comes to the core's
// arithmetic peak (docs/inference.md "Speed"). Build it with the flags of the build to measure:
//   g++ -std=c++20 -O3 -ffp-contract=off [-march=...] -Isrc src/kernels/gemm_micro.cpp \
//       data_tools/bench_gemm_micro.cpp -o /tmp/bench_gemm_micro && /tmp/bench_gemm_micro
#include <cstdio>
#include <ctime>
#include <vector>

#include "kernels/gemm_micro.hpp"

int main() {
  using namespace rc::kernels::detail;
  constexpr int kc = 256, MR = kGemmMR, NR = kGemmNR;
  std::vector<float> a(kc * MR), b(kc * NR), c(MR * 64);
  for (size_t i = 0; i < a.size(); ++i) a[i] = float(i % 7) * 0.01f;
  for (size_t i = 0; i < b.size(); ++i) b[i] = float(i % 5) * 0.01f;
  const long reps = 40000000000L / (2L * kc * MR * NR) + 1;  // 40 GFLOP
  const std::clock_t t0 = std::clock();
  for (long r = 0; r < reps; ++r) gemm_micro_kernel(kc, a.data(), b.data(), NR, c.data(), 64, 1.0f, 0.0f, r == 0);
  const double s = double(std::clock() - t0) / CLOCKS_PER_SEC;
  std::printf("block %dx%d: %.1f GFLOP/s (%.2f s CPU; c[0] = %g)\n", MR, NR, 2.0 * kc * MR * NR * double(reps) / s * 1e-9,
              s, double(c[0]));
  return 0;
}

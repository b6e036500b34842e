// GEMM entry points (contract: gemm.hpp): argument checks, the naive reference and the threaded
// driver. The blocked, packed micro-kernel lives in gemm_kernel.cpp.
// Provisional driver: row-parallel, each C element summed over k = 0..K-1 in order.
#include "core/gemm.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::core {
namespace {

void check_args(const GemmArgs& g, const char* who) {
  if (g.m < 0 || g.n < 0 || g.k < 0) fail(std::string(who) + ": negative dimension");
  const int64_t a_cols = g.trans_a ? g.m : g.k;
  const int64_t b_cols = g.trans_b ? g.k : g.n;
  if (g.lda < a_cols && (g.trans_a ? g.k : g.m) > 0) fail(std::string(who) + ": lda too small");
  if (g.ldb < b_cols && (g.trans_b ? g.n : g.k) > 0) fail(std::string(who) + ": ldb too small");
  if (g.ldc < g.n && g.m > 0) fail(std::string(who) + ": ldc too small");
}

inline float a_at(const GemmArgs& g, int64_t i, int64_t p) {
  return g.trans_a ? g.a[p * g.lda + i] : g.a[i * g.lda + p];
}
inline float b_at(const GemmArgs& g, int64_t p, int64_t j) {
  return g.trans_b ? g.b[j * g.ldb + p] : g.b[p * g.ldb + j];
}

void gemm_rows(const GemmArgs& g, int64_t row0, int64_t row1) {
  std::vector<float> acc(static_cast<size_t>(g.n));
  for (int64_t i = row0; i < row1; ++i) {
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int64_t p = 0; p < g.k; ++p) {
      const float a = a_at(g, i, p);
      for (int64_t j = 0; j < g.n; ++j) acc[static_cast<size_t>(j)] += a * b_at(g, p, j);
    }
    float* c = g.c + i * g.ldc;
    for (int64_t j = 0; j < g.n; ++j) {
      const float s = g.alpha * acc[static_cast<size_t>(j)];
      c[j] = g.beta == 0.0f ? s : s + g.beta * c[j];
    }
  }
}

}  // namespace

void gemm_naive(const GemmArgs& g) {
  check_args(g, "gemm_naive");
  for (int64_t i = 0; i < g.m; ++i) {
    for (int64_t j = 0; j < g.n; ++j) {
      float acc = 0.0f;
      for (int64_t p = 0; p < g.k; ++p) acc += a_at(g, i, p) * b_at(g, p, j);
      float* c = g.c + i * g.ldc + j;
      const float s = g.alpha * acc;
      *c = g.beta == 0.0f ? s : s + g.beta * *c;
    }
  }
}

void gemm(const GemmArgs& g) {
  check_args(g, "gemm");
  if (g.m == 0 || g.n == 0) return;
  parallel_for(g.m, 8, [&](int64_t r0, int64_t r1) { gemm_rows(g, r0, r1); });
}

void gemm_batched(const GemmArgs& args, int64_t count, int64_t stride_a, int64_t stride_b,
                  int64_t stride_c) {
  check_args(args, "gemm_batched");
  if (count < 0) fail("gemm_batched: negative batch count");
  if (args.m == 0 || args.n == 0 || count == 0) return;
  parallel_for(count * args.m, 8, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1;) {
      const int64_t item = r / args.m;
      const int64_t row = r % args.m;
      const int64_t row_end = std::min<int64_t>(args.m, row + (r1 - r));
      GemmArgs g = args;
      g.a = args.a + item * stride_a;
      g.b = args.b + item * stride_b;
      g.c = args.c + item * stride_c;
      gemm_rows(g, row, row_end);
      r += row_end - row;
    }
  });
}

}  // namespace rc::core

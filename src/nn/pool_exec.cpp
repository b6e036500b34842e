// The pool-backed kernel Exec and the checked GEMM (see pool_exec.hpp).
#include "nn/pool_exec.hpp"

#include <atomic>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::nn {
namespace {

void pool_run(void*, int64_t n, int64_t grain, kernels::RangeBody body, void* ctx) {
  core::parallel_for(n, grain, [&](int64_t b, int64_t e) { body(ctx, b, e); });
}

// Indices handed out one at a time from a shared counter: one range per thread, each taking the
// next index when its last is done.
void pool_run_each(void*, int64_t n, kernels::RangeBody body, void* ctx) {
  std::atomic<int64_t> next{0};
  core::parallel_for(core::num_threads(), 1, [&](int64_t, int64_t) {
    for (int64_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) body(ctx, i, i + 1);
  });
}

// Grown on demand, never shrunk; one per thread, so concurrent GEMM tiles never share it.
float* thread_scratch(void*, size_t floats) {
  thread_local std::vector<float> buf;
  if (buf.size() < floats) buf.resize(floats);
  return buf.data();
}

void check(const kernels::GemmArgs& g, const char* who, int64_t count, int64_t sa, int64_t sb, int64_t sc) {
  const kernels::GemmError e = kernels::gemm_check(g, count, sa, sb, sc);
  if (e == kernels::GemmError::Ok) return;
  rc::fail(std::string(who) + ": " + kernels::gemm_error_text(e) + " (m=" + std::to_string(g.m) +
           " n=" + std::to_string(g.n) + " k=" + std::to_string(g.k) + " lda=" + std::to_string(g.lda) +
           " ldb=" + std::to_string(g.ldb) + " ldc=" + std::to_string(g.ldc) + ")");
}

}  // namespace

kernels::Exec pool_exec() {
  kernels::Exec ex;
  ex.run = pool_run;
  ex.run_each = pool_run_each;
  ex.thread_scratch = thread_scratch;
  ex.threads = core::num_threads();
  return ex;
}

void gemm(const kernels::GemmArgs& args) {
  check(args, "gemm", 1, 0, 0, 0);
  kernels::gemm(pool_exec(), args);
}

void gemm_batched(const kernels::GemmArgs& args, int64_t count, int64_t stride_a, int64_t stride_b,
                  int64_t stride_c) {
  check(args, "gemm_batched", count, stride_a, stride_b, stride_c);
  kernels::gemm_batched(pool_exec(), args, count, stride_a, stride_b, stride_c);
}

}  // namespace rc::nn

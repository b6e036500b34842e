// How a kernel runs: the parallel-for hooks and the per-thread GEMM scratch hook.
//
// Every kernel in src/kernels takes an `const Exec&` first. A default-constructed Exec runs every
// loop serially on the caller and has no scratch (what the embedded core uses, with its own
// scratch hook over the caller's arena). The training stack passes an Exec bound to its thread
// pool (nn/pool_exec.hpp). Kernels cut loops so that each output element is computed whole by one
// range, in one fixed order: results never depend on how `run` splits [0, n) or on the thread
// count. Plain function pointers, no std::function: the layer needs no C++ runtime support.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace rc::kernels {

using RangeBody = void (*)(void* ctx, int64_t begin, int64_t end);

struct Exec {
  // Runs body(ctx, begin, end) over disjoint ranges covering [0, n), each of at least `grain`
  // indices where possible, possibly on several threads at once; returns when all are done.
  // nullptr: one call body(ctx, 0, n) on the caller.
  void (*run)(void* self, int64_t n, int64_t grain, RangeBody body, void* ctx) = nullptr;
  // Runs body(ctx, i, i + 1) once for every i in [0, n), handing the indices out one at a time to
  // whichever thread is free (GEMM tiles: a thread slowed down by other work takes fewer).
  // nullptr: GEMM runs its tiles serially on the caller. The work-sharing counter lives with the
  // thread pool (nn/pool_exec.cpp), so the kernel layer compiles no atomics.
  void (*run_each)(void* self, int64_t n, RangeBody body, void* ctx) = nullptr;
  // Scratch owned by the calling thread: at least `floats` floats, 64-byte aligned, valid until
  // the same thread asks again. Needed by gemm (gemm_scratch_floats(m, n, k)); nullptr = none.
  float* (*thread_scratch)(void* self, size_t floats) = nullptr;
  void* self = nullptr;
  int threads = 1;  // how many ranges may run at once (kernels use it only to size their tiles)
};

// for_range(ex, n, grain, [&](int64_t b, int64_t e) { ... }): the lambda over [0, n) via ex.run.
template <class Body>
void for_range(const Exec& ex, int64_t n, int64_t grain, Body&& body) {
  if (n <= 0) return;
  if (ex.run == nullptr || ex.threads <= 1 || n < 2 * grain) {
    body(int64_t{0}, n);
    return;
  }
  using Fn = std::remove_reference_t<Body>;
  ex.run(ex.self, n, grain, [](void* ctx, int64_t b, int64_t e) { (*static_cast<Fn*>(ctx))(b, e); },
         const_cast<void*>(static_cast<const void*>(&body)));
}

}  // namespace rc::kernels

// How the training stack runs kernels: an Exec bound to the thread pool (core/thread_pool.hpp)
// with per-thread GEMM scratch, and the checked GEMM entry points that throw rc::Error naming
// the bad argument (the kernel layer itself never throws; see kernels/gemm.hpp).
#pragma once

#include "kernels/exec.hpp"
#include "kernels/gemm.hpp"

namespace rc::nn {

// The pool-backed Exec for the current thread count (core::num_threads()).
kernels::Exec pool_exec();

// kernels::gemm / gemm_batched on pool_exec(), after checking the arguments (rc::Error).
void gemm(const kernels::GemmArgs& args);
void gemm_batched(const kernels::GemmArgs& args, int64_t count, int64_t stride_a, int64_t stride_b,
                  int64_t stride_c);

}  // namespace rc::nn

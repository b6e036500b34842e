// A small fixed pool of std::threads for data-parallel loops.
//
// parallel_for(n, fn) calls fn(begin, end) on disjoint ranges covering [0, n). How the range is
// cut depends on the thread count, so callers must make each index's result independent of the
// cut (write disjoint outputs, never share one reduction across ranges): that is what keeps the
// project's numbers identical for every thread count.
// The thread count comes from set_num_threads() (the CLI's --threads / RESCHUNK_THREADS);
// default: std::thread::hardware_concurrency(). With 1 thread everything runs inline.
#pragma once

#include <cstdint>
#include <functional>

namespace rc::core {

void set_num_threads(int n);   // n >= 1; rebuilds the pool
int num_threads();
// Reads RESCHUNK_THREADS if set (throws rc::Error on a bad value), else the hardware count.
int default_num_threads();

// Runs fn(begin, end) over [0, n) in chunks of at least `grain` indices. Exceptions thrown by fn
// are rethrown in the caller (the first one). Nested calls run inline.
void parallel_for(int64_t n, int64_t grain, const std::function<void(int64_t, int64_t)>& fn);

}  // namespace rc::core

// A small fixed pool of std::threads for data-parallel loops.
//
// parallel_for(n, fn) calls fn(begin, end) on disjoint ranges covering [0, n). How the range is
// cut depends on the thread count, so callers must make each index's result independent of the
// cut (write disjoint outputs, never share one reduction across ranges): that is what keeps the
// project's numbers identical for every thread count.
// The thread count is chosen explicitly and only through set_num_threads(): until then it is 1
// and everything runs inline, with no worker threads. The library never reads the environment;
// the `reschunk` program sets the count from --threads or RESCHUNK_THREADS (src/app), and code
// that changes it for a while (tests, benchmarks) uses ScopedThreads so it is restored.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace rc::core {

inline constexpr int kMaxThreads = 1024;

void set_num_threads(int n);   // n in [1, kMaxThreads]; rebuilds the pool (none for 1)
int num_threads();
// std::thread::hardware_concurrency(), clamped to [1, kMaxThreads].
int hardware_threads();
// Parses a thread count written as a decimal integer in [1, kMaxThreads]; rc::Error naming
// `what` (e.g. "RESCHUNK_THREADS") and the text otherwise.
int parse_thread_count(const std::string& text, const std::string& what);

// Sets the thread count for its lifetime and restores the previous one on destruction.
class ScopedThreads {
 public:
  explicit ScopedThreads(int n) : saved_(num_threads()) { set_num_threads(n); }
  ~ScopedThreads() { set_num_threads(saved_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_;
};

// Runs fn(begin, end) over [0, n) in chunks of at least `grain` indices. Exceptions thrown by fn
// are rethrown in the caller (the first one). Nested calls run inline.
void parallel_for(int64_t n, int64_t grain, const std::function<void(int64_t, int64_t)>& fn);

}  // namespace rc::core

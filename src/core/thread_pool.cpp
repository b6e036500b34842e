// The fixed std::thread pool behind parallel_for (contract: thread_pool.hpp).
//
// One global pool of (num_threads - 1) workers; the calling thread works too. A call cuts [0, n)
// into chunks whose boundaries depend only on (n, grain, thread count); which thread runs which
// chunk is dynamic, which is harmless because callers keep every index's result independent of
// the cut. Nested calls, calls while another thread holds the pool, and 1-thread pools run inline.
// Waiting is a short spin, then a block: a worker that has just finished a job watches for the
// next one for up to kSpin before it sleeps on the condition variable, and the caller watches for
// the workers to finish for as long before it sleeps. A training step makes ~1800 calls, often
// back to back; a condition-variable wake-up took 36 us on average here, about 2% of a step on
// each side of every call. Not done here: work stealing, priorities, thread affinity.
#include "core/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <charconv>
#include <condition_variable>
#include <exception>
#include <system_error>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::core {
namespace {

// One parallel_for call. The pool owns one and reuses it: a call returns only when every worker
// that joined it has left it (Pool::run), and a worker that wakes up later finds no job to join,
// so a job is never reset under a worker (and a call makes no heap allocation).
struct Job {
  const std::function<void(int64_t, int64_t)>* fn = nullptr;
  int64_t n = 0;
  int64_t chunks = 0;
  std::atomic<int64_t> next{0};   // next chunk to claim
  std::atomic<int64_t> done{0};   // chunks finished (run or skipped)
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
};

thread_local bool t_inside_pool = false;

constexpr std::chrono::microseconds kSpin{100};

// Polls done() until it is true or kSpin has passed (the caller then waits on its condition
// variable with the same predicate). Reads the clock every 64 polls.
template <class Done>
void spin_until(Done done) {
  const auto deadline = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return;
    }
    if (std::chrono::steady_clock::now() >= deadline) return;
  }
}

// Claims and runs chunks until none are left. Chunk c covers [n*c/chunks, n*(c+1)/chunks).
void run_chunks(Job& job) {
  for (;;) {
    const int64_t c = job.next.fetch_add(1);
    if (c >= job.chunks) return;
    if (!job.failed.load()) {
      const int64_t begin = job.n * c / job.chunks;
      const int64_t end = job.n * (c + 1) / job.chunks;
      try {
        (*job.fn)(begin, end);
      } catch (...) {
        std::lock_guard<std::mutex> lock(job.error_mutex);
        if (!job.error) job.error = std::current_exception();
        job.failed.store(true);
      }
    }
    job.done.fetch_add(1);
  }
}

class Pool {
 public:
  explicit Pool(int threads) : threads_(threads) {
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true);
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  int threads() const { return threads_; }

  // Runs fn over n indices in `chunks` chunks with the workers; returns when every chunk is done
  // and every worker that joined has left. Caller holds `busy`. Rethrows fn's first exception.
  void run(const std::function<void(int64_t, int64_t)>& fn, int64_t n, int64_t chunks) {
    Job& job = job_;  // no worker holds it (the last run waited for them) and current_ is null
    job.fn = &fn;
    job.n = n;
    job.chunks = chunks;
    job.next.store(0);
    job.done.store(0);
    job.failed.store(false);
    job.error = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_ = &job;
      generation_.fetch_add(1);
    }
    wake_.notify_all();
    t_inside_pool = true;
    run_chunks(job);
    t_inside_pool = false;
    auto finished = [&] { return job.done.load() == job.chunks && holders_.load() == 0; };
    spin_until(finished);
    {
      std::unique_lock<std::mutex> lock(mutex_);
      finished_.wait(lock, finished);
      current_ = nullptr;
    }
    if (job.error) {
      std::exception_ptr error = std::move(job.error);
      job.error = nullptr;
      std::rethrow_exception(error);
    }
  }

  std::mutex busy;   // held by the thread whose job the pool is running

 private:
  void worker_loop() {
    t_inside_pool = true;
    uint64_t seen = 0;
    for (;;) {
      Job* job = nullptr;
      auto woken = [&] { return stop_.load() || generation_.load() != seen; };
      spin_until(woken);
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, woken);
        if (stop_.load()) return;
        seen = generation_.load();
        job = current_;
        if (job) ++holders_;
      }
      if (!job) continue;
      run_chunks(*job);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        --holders_;
      }
      finished_.notify_all();
    }
  }

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  // Written under mutex_ (the condition variables' protocol); atomic so the spins may read them.
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
  Job job_;
  Job* current_ = nullptr;          // &job_ while a run accepts workers
  std::atomic<int> holders_{0};     // workers inside the current run
};

std::mutex g_pool_mutex;        // guards g_pool replacement
std::shared_ptr<Pool> g_pool;   // null while the count is 1; a replaced pool lives until its last user is done

std::atomic<int> g_thread_count{1};  // set only by set_num_threads()

std::shared_ptr<Pool> pool() {
  std::lock_guard<std::mutex> lock(g_pool_mutex);
  return g_pool;
}

}  // namespace

void set_num_threads(int n) {
  if (n < 1 || n > kMaxThreads) {
    fail("set_num_threads: thread count must be in [1, " + std::to_string(kMaxThreads) + "], got " +
         std::to_string(n));
  }
  if (t_inside_pool) fail("set_num_threads: cannot change the thread count inside parallel_for");
  std::lock_guard<std::mutex> lock(g_pool_mutex);
  if (g_thread_count.load() == n) return;
  g_pool = n > 1 ? std::make_shared<Pool>(n) : nullptr;
  g_thread_count.store(n);
}

int num_threads() { return g_thread_count.load(); }

int hardware_threads() {
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(std::min<unsigned>(hw, kMaxThreads));
}

int parse_thread_count(const std::string& text, const std::string& what) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || text.empty() || v < 1 || v > kMaxThreads) {
    fail(what + ": expected an integer in [1, " + std::to_string(kMaxThreads) + "], got " + quote_untrusted(text));
  }
  return v;
}

void parallel_for(int64_t n, int64_t grain, const std::function<void(int64_t, int64_t)>& fn) {
  if (n <= 0) return;
  if (grain < 1) grain = 1;
  if (t_inside_pool) {   // nested: the outer call already uses every thread
    fn(0, n);
    return;
  }
  const std::shared_ptr<Pool> holder = pool();
  if (!holder) {   // one thread: no pool, run inline
    fn(0, n);
    return;
  }
  Pool& p = *holder;
  const int64_t chunks = std::min<int64_t>(p.threads(), std::max<int64_t>(1, n / grain));
  if (chunks <= 1) {
    fn(0, n);
    return;
  }
  std::unique_lock<std::mutex> busy(p.busy, std::try_to_lock);
  if (!busy.owns_lock()) {   // another thread is using the pool: run here, same results
    fn(0, n);
    return;
  }
  p.run(fn, n, chunks);
}

}  // namespace rc::core

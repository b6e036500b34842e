// Tests for the thread pool: parallel_for covers [0, n) exactly once in disjoint ranges for any
// thread count and grain, the cut is a function of (n, grain, threads) only, exceptions reach
// the caller, nested and concurrent calls work, ScopedThreads restores the count and thread-count
// text is validated (the program reads RESCHUNK_THREADS: tests/app/threads_cli_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::core {
namespace {

std::vector<std::pair<int64_t, int64_t>> ranges_of(int64_t n, int64_t grain) {
  std::mutex m;
  std::vector<std::pair<int64_t, int64_t>> out;
  parallel_for(n, grain, [&](int64_t b, int64_t e) {
    std::lock_guard<std::mutex> lock(m);
    out.emplace_back(b, e);
  });
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ThreadPool, CoversEveryIndexOnceInDisjointRanges) {
  const ScopedThreads guard(num_threads());
  for (const int t : {1, 2, 3, 7}) {
    set_num_threads(t);
    EXPECT_EQ(num_threads(), t);
    for (const int64_t n : {0, 1, 2, 5, 64, 1000, 1001}) {
      for (const int64_t grain : {1, 3, 100, 5000}) {
        std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
        parallel_for(n, grain, [&](int64_t b, int64_t e) {
          ASSERT_LT(b, e);
          for (int64_t i = b; i < e; ++i) hits[static_cast<size_t>(i)]++;
        });
        for (int64_t i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<size_t>(i)].load(), 1) << "n=" << n << " i=" << i;
        const auto r = ranges_of(n, grain);
        if (n == 0) {
          EXPECT_TRUE(r.empty());
          continue;
        }
        EXPECT_LE(static_cast<int64_t>(r.size()), t);
        for (const auto& [b, e] : r) {
          // Chunks hold at least `grain` indices unless the whole range is smaller.
          if (n >= grain) {
            EXPECT_GE(e - b, grain);
          }
        }
      }
    }
  }
}

TEST(ThreadPool, CutDependsOnlyOnSizesAndThreadCount) {
  const ScopedThreads guard(num_threads());
  set_num_threads(3);
  const auto first = ranges_of(1000, 10);
  for (int rep = 0; rep < 20; ++rep) EXPECT_EQ(ranges_of(1000, 10), first);
  EXPECT_EQ(first, (std::vector<std::pair<int64_t, int64_t>>{{0, 333}, {333, 666}, {666, 1000}}));
}

TEST(ThreadPool, UsesSeveralThreads) {
  const ScopedThreads guard(num_threads());
  set_num_threads(4);
  std::mutex m;
  std::set<std::thread::id> ids;
  std::atomic<int> arrived{0};
  parallel_for(4, 1, [&](int64_t, int64_t) {
    {
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    }
    // Hold every chunk until all four have started or a short time passed, so one thread
    // cannot take them all.
    arrived++;
    for (int spin = 0; spin < 2000 && arrived.load() < 4; ++spin) std::this_thread::sleep_for(std::chrono::microseconds(100));
  });
  EXPECT_GE(ids.size(), 2u);
}

TEST(ThreadPool, ExceptionsReachTheCaller) {
  const ScopedThreads guard(num_threads());
  for (const int t : {1, 2, 5}) {
    set_num_threads(t);
    EXPECT_THROW(parallel_for(100, 1,
                              [](int64_t b, int64_t e) {
                                if (b <= 57 && 57 < e) rc::fail("bad index 57");
                              }),
                 rc::Error);
    try {
      parallel_for(10, 1, [](int64_t, int64_t) { throw std::runtime_error("boom"); });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "boom");
    }
    // The pool still works afterwards.
    std::atomic<int64_t> sum{0};
    parallel_for(100, 1, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) sum += i;
    });
    EXPECT_EQ(sum.load(), 4950);
  }
}

TEST(ThreadPool, NestedCallsRunInline) {
  const ScopedThreads guard(num_threads());
  set_num_threads(3);
  std::vector<std::atomic<int>> hits(30 * 40);
  parallel_for(30, 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const std::thread::id outer = std::this_thread::get_id();
      parallel_for(40, 1, [&](int64_t b2, int64_t e2) {
        EXPECT_EQ(b2, 0);
        EXPECT_EQ(e2, 40);
        EXPECT_EQ(std::this_thread::get_id(), outer);
        for (int64_t j = b2; j < e2; ++j) hits[static_cast<size_t>(i * 40 + j)]++;
      });
    }
  });
  for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
}

TEST(ThreadPool, ConcurrentCallersBothComplete) {
  const ScopedThreads guard(num_threads());
  set_num_threads(2);
  std::atomic<int64_t> total{0};
  auto work = [&] {
    for (int rep = 0; rep < 200; ++rep) {
      parallel_for(1000, 10, [&](int64_t b, int64_t e) { total += e - b; });
    }
  };
  std::thread other(work);
  work();
  other.join();
  EXPECT_EQ(total.load(), 2 * 200 * 1000);
}

TEST(ThreadPool, RejectsBadThreadCounts) {
  const ScopedThreads guard(num_threads());
  EXPECT_THROW(set_num_threads(0), rc::Error);
  EXPECT_THROW(set_num_threads(-3), rc::Error);
  EXPECT_THROW(set_num_threads(100000), rc::Error);
}

TEST(ThreadPool, ScopedThreadsRestoresTheCount) {
  const int before = num_threads();
  {
    const ScopedThreads outer(3);
    EXPECT_EQ(num_threads(), 3);
    {
      const ScopedThreads inner(1);
      EXPECT_EQ(num_threads(), 1);
    }
    EXPECT_EQ(num_threads(), 3);
  }
  EXPECT_EQ(num_threads(), before);
  EXPECT_GE(hardware_threads(), 1);
}

TEST(ThreadPool, ThreadCountTextIsValidated) {
  EXPECT_EQ(parse_thread_count("3", "RESCHUNK_THREADS"), 3);
  EXPECT_EQ(parse_thread_count("1024", "RESCHUNK_THREADS"), 1024);
  for (const char* bad : {"0", "-2", "abc", "3x", "2.5", " ", "", "+3", "1025", "99999999999999999999"}) {
    try {
      parse_thread_count(bad, "RESCHUNK_THREADS");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const rc::Error& e) {
      EXPECT_NE(std::string(e.what()).find("RESCHUNK_THREADS: expected an integer in [1, 1024]"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace rc::core

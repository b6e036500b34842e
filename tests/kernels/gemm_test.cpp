// Tests for kernels::gemm / gemm_batched (through the checked, pool-backed nn::gemm and on a
// serial Exec) against the plain triple loop gemm_naive: odd shapes (1,
// primes, sizes that are not multiples of the register or cache blocks), every transpose
// combination, alpha/beta (beta = 0 must ignore NaN in C), leading dimensions larger than the
// rows, K beyond one K block, and bit-identical results for 1, 2, 3 and 7 threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/thread_pool.hpp"
#include "kernels/gemm.hpp"
#include "kernels/gemm_micro.hpp"
#include "nn/pool_exec.hpp"

namespace rc::core {
namespace {

using kernels::GemmArgs;
using kernels::gemm_naive;
using nn::gemm;
using nn::gemm_batched;

// Restores the thread count a test changed.
class ThreadCountGuard {
 public:
  ThreadCountGuard() : saved_(num_threads()) {}
  ~ThreadCountGuard() { set_num_threads(saved_); }

 private:
  int saved_;
};

struct Problem {
  bool ta = false, tb = false;
  int64_t m = 0, n = 0, k = 0;
  int64_t pad = 0;          // extra columns in every stored row (lda/ldb/ldc > minimum)
  float alpha = 1.0f, beta = 0.0f;
  std::vector<float> a, b, c0;
  int64_t lda = 0, ldb = 0, ldc = 0;

  Problem(bool ta_, bool tb_, int64_t m_, int64_t n_, int64_t k_, int64_t pad_, float alpha_, float beta_,
          uint64_t seed)
      : ta(ta_), tb(tb_), m(m_), n(n_), k(k_), pad(pad_), alpha(alpha_), beta(beta_) {
    Rng rng(seed);
    const int64_t a_rows = ta ? k : m, a_cols = ta ? m : k;
    const int64_t b_rows = tb ? n : k, b_cols = tb ? k : n;
    lda = a_cols + pad;
    ldb = b_cols + pad;
    ldc = n + pad;
    a.resize(static_cast<size_t>(a_rows * lda));
    b.resize(static_cast<size_t>(b_rows * ldb));
    c0.resize(static_cast<size_t>(m * ldc));
    for (auto& v : a) v = rng.uniform() * 2.0f - 1.0f;
    for (auto& v : b) v = rng.uniform() * 2.0f - 1.0f;
    for (auto& v : c0) v = rng.uniform() * 2.0f - 1.0f;
  }

  GemmArgs args(std::vector<float>& c) const {
    return {.trans_a = ta, .trans_b = tb, .m = m, .n = n, .k = k, .alpha = alpha, .a = a.data(), .lda = lda,
            .b = b.data(), .ldb = ldb, .beta = beta, .c = c.data(), .ldc = ldc};
  }
  float a_at(int64_t i, int64_t p) const { return ta ? a[static_cast<size_t>(p * lda + i)] : a[static_cast<size_t>(i * lda + p)]; }
  float b_at(int64_t p, int64_t j) const { return tb ? b[static_cast<size_t>(j * ldb + p)] : b[static_cast<size_t>(p * ldb + j)]; }
};

// |fast - naive| <= bound, where bound is the standard float32 error bound of a length-K dot
// product, 2 * K * u * (|alpha| sum |a||b| + |beta c|), u = 2^-24, times 2 for the two
// implementations' independent errors, plus a few ulps for the alpha/beta update.
void expect_close_to_naive(const Problem& pr, const std::vector<float>& fast, const std::vector<float>& naive) {
  const double u = std::ldexp(1.0, -24);
  for (int64_t i = 0; i < pr.m; ++i) {
    for (int64_t j = 0; j < pr.n; ++j) {
      double mag = 0.0;
      for (int64_t p = 0; p < pr.k; ++p) mag += std::fabs(static_cast<double>(pr.a_at(i, p)) * pr.b_at(p, j));
      mag = std::fabs(pr.alpha) * mag +
            (pr.beta == 0.0f ? 0.0 : std::fabs(pr.beta * pr.c0[static_cast<size_t>(i * pr.ldc + j)]));
      const double bound = 4.0 * static_cast<double>(pr.k + 2) * u * mag + 1e-30;
      const size_t idx = static_cast<size_t>(i * pr.ldc + j);
      ASSERT_TRUE(std::isfinite(fast[idx])) << "i=" << i << " j=" << j;
      ASSERT_LE(std::fabs(static_cast<double>(fast[idx]) - naive[idx]), bound)
          << "m=" << pr.m << " n=" << pr.n << " k=" << pr.k << " ta=" << pr.ta << " tb=" << pr.tb << " at (" << i
          << "," << j << ") fast=" << fast[idx] << " naive=" << naive[idx];
    }
    // Padding columns of C are never touched (bitwise: they may hold NaN).
    for (int64_t j = pr.n; j < pr.ldc; ++j) {
      const size_t idx = static_cast<size_t>(i * pr.ldc + j);
      ASSERT_EQ(0, std::memcmp(&fast[idx], &pr.c0[idx], sizeof(float))) << "padding touched at " << i << "," << j;
    }
  }
}

void run_against_naive(const Problem& pr) {
  std::vector<float> fast = pr.c0, naive = pr.c0;
  gemm(pr.args(fast));
  gemm_naive(pr.args(naive));
  expect_close_to_naive(pr, fast, naive);
}

TEST(Gemm, NaiveMatchesHandComputedProduct) {
  // [[1,2],[3,4]] x [[5,6],[7,8]] = [[19,22],[43,50]]; then alpha=2, beta=0.5 on C=1.
  std::vector<float> a = {1, 2, 3, 4}, b = {5, 6, 7, 8}, c = {1, 1, 1, 1};
  GemmArgs g{.m = 2, .n = 2, .k = 2, .alpha = 2.0f, .a = a.data(), .lda = 2, .b = b.data(), .ldb = 2, .beta = 0.5f, .c = c.data(),
             .ldc = 2};
  gemm_naive(g);
  EXPECT_EQ(c, (std::vector<float>{38.5f, 44.5f, 86.5f, 100.5f}));
  c = {1, 1, 1, 1};
  gemm(g);
  EXPECT_EQ(c, (std::vector<float>{38.5f, 44.5f, 86.5f, 100.5f}));
  // A^T B^T: A^T = [[1,3],[2,4]], B^T = [[5,7],[6,8]] -> [[23,31],[34,46]]
  g.trans_a = g.trans_b = true;
  g.alpha = 1.0f;
  g.beta = 0.0f;
  gemm(g);
  EXPECT_EQ(c, (std::vector<float>{23, 31, 34, 46}));
}

TEST(Gemm, MatchesNaiveOverOddShapesAndAllTransposes) {
  ThreadCountGuard guard;
  set_num_threads(2);
  const int64_t sizes[] = {1, 2, 3, 7, 13, 31, 33, 64, 67};
  uint64_t seed = 1;
  for (int t = 0; t < 4; ++t) {
    const bool ta = (t & 1) != 0, tb = (t & 2) != 0;
    for (const int64_t m : sizes) {
      for (const int64_t n : sizes) {
        for (const int64_t k : {int64_t{1}, int64_t{5}, int64_t{37}}) {
          run_against_naive(Problem(ta, tb, m, n, k, 0, 1.0f, 0.0f, seed++));
        }
      }
    }
  }
}

TEST(Gemm, MatchesNaiveWithAlphaBetaPaddingAndLongK) {
  ThreadCountGuard guard;
  set_num_threads(3);
  uint64_t seed = 100;
  for (int t = 0; t < 4; ++t) {
    const bool ta = (t & 1) != 0, tb = (t & 2) != 0;
    // K = 600 spans three K blocks; 97 x 290 spans several macro tiles with ragged edges.
    run_against_naive(Problem(ta, tb, 97, 290, 600, 3, 0.75f, -1.5f, seed++));
    run_against_naive(Problem(ta, tb, 200, 45, 257, 1, -2.0f, 1.0f, seed++));
    run_against_naive(Problem(ta, tb, 1, 513, 300, 0, 1.0f, 0.25f, seed++));
    run_against_naive(Problem(ta, tb, 129, 1, 1000, 2, 0.5f, 0.0f, seed++));
  }
  // One thread: tiles of several row blocks (B packed once per tile and K block), ragged in
  // every direction, with accumulation across K blocks.
  set_num_threads(1);
  for (int t = 0; t < 4; ++t) {
    const bool ta = (t & 1) != 0, tb = (t & 2) != 0;
    run_against_naive(Problem(ta, tb, 611, 70, 700, 2, 0.5f, 1.0f, seed++));
    run_against_naive(Problem(ta, tb, 1300, 300, 90, 0, 1.0f, 0.0f, seed++));
  }
}

TEST(Gemm, BetaZeroIgnoresNaNInC) {
  for (int t = 0; t < 4; ++t) {
    Problem pr((t & 1) != 0, (t & 2) != 0, 19, 41, 300, 2, 1.25f, 0.0f, 7 + t);
    std::fill(pr.c0.begin(), pr.c0.end(), std::numeric_limits<float>::quiet_NaN());
    std::vector<float> fast = pr.c0, naive = pr.c0;
    gemm(pr.args(fast));
    gemm_naive(pr.args(naive));
    for (int64_t i = 0; i < pr.m; ++i) {
      for (int64_t j = 0; j < pr.n; ++j) {
        ASSERT_FALSE(std::isnan(fast[static_cast<size_t>(i * pr.ldc + j)]));
        ASSERT_FALSE(std::isnan(naive[static_cast<size_t>(i * pr.ldc + j)]));
      }
    }
    expect_close_to_naive(pr, fast, naive);
  }
}

TEST(Gemm, EmptyKScalesC) {
  Problem pr(false, false, 5, 6, 0, 0, 1.0f, 0.5f, 3);
  std::vector<float> c = pr.c0;
  gemm(pr.args(c));
  for (size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i], 0.5f * pr.c0[i]);
  pr.beta = 0.0f;
  gemm(pr.args(c));
  for (const float v : c) EXPECT_EQ(v, 0.0f);
  // m = 0 or n = 0: nothing to do, nothing touched.
  Problem empty(false, false, 0, 4, 3, 0, 1.0f, 0.0f, 4);
  std::vector<float> none;
  gemm(empty.args(none));
}

TEST(Gemm, BitIdenticalForAnyThreadCount) {
  ThreadCountGuard guard;
  std::vector<Problem> problems;
  problems.emplace_back(false, false, 504, 256, 256, 0, 1.0f, 0.0f, 11);   // H W, 8 samples
  problems.emplace_back(false, true, 504, 256, 256, 0, 1.0f, 1.0f, 12);    // dY W^T, accumulating
  problems.emplace_back(true, false, 256, 256, 1000, 0, 1.0f, 0.0f, 13);   // H^T dY
  problems.emplace_back(false, false, 63, 4096, 63, 0, 1.0f, 0.0f, 14);    // A H wide
  problems.emplace_back(false, true, 63, 63, 4096, 0, 1.0f, 0.0f, 15);     // dY H^T
  problems.emplace_back(true, true, 101, 177, 601, 5, 0.5f, 2.0f, 16);  // odd sizes, padded lda
  // Every problem is above gemm's 20 MFLOP cut-off, so the threaded path really runs.
  for (const Problem& pr : problems) {
    set_num_threads(1);
    std::vector<float> ref = pr.c0;
    gemm(pr.args(ref));
    for (const int t : {2, 3, 7}) {
      set_num_threads(t);
      std::vector<float> c = pr.c0;
      gemm(pr.args(c));
      ASSERT_EQ(0, std::memcmp(c.data(), ref.data(), c.size() * sizeof(float)))
          << "threads=" << t << " m=" << pr.m << " n=" << pr.n << " k=" << pr.k;
    }
  }
}

// [K,K] adjacency shared by a batch of [K,F] matrices (stride_a = 0), and a batch where every
// operand differs, compared with per-item naive products and across thread counts.
TEST(Gemm, BatchedMatchesPerItemNaiveAndIsThreadInvariant) {
  ThreadCountGuard guard;
  for (const int64_t stride_mode : {0, 1}) {
    const int64_t count = 40, m = 63, k = 63, n = 70;  // 22 MFLOP: above the threading cut-off
    Rng rng(21 + static_cast<uint64_t>(stride_mode));
    const int64_t stride_a = stride_mode == 0 ? 0 : m * k;
    std::vector<float> a(static_cast<size_t>(stride_mode == 0 ? m * k : count * m * k));
    std::vector<float> b(static_cast<size_t>(count * k * n)), c0(static_cast<size_t>(count * m * n));
    for (auto& v : a) v = rng.uniform() - 0.5f;
    for (auto& v : b) v = rng.uniform() - 0.5f;
    for (auto& v : c0) v = rng.uniform() - 0.5f;
    GemmArgs g{.m = m, .n = n, .k = k, .a = a.data(), .lda = k, .b = b.data(), .ldb = n, .beta = 0.5f, .ldc = n};
    std::vector<float> ref;
    for (const int t : {1, 2, 3, 7}) {
      set_num_threads(t);
      std::vector<float> c = c0;
      g.c = c.data();
      gemm_batched(g, count, stride_a, k * n, m * n);
      if (ref.empty()) {
        ref = c;
        for (int64_t item = 0; item < count; ++item) {
          std::vector<float> expect(c0.begin() + item * m * n, c0.begin() + (item + 1) * m * n);
          GemmArgs gi = g;
          gi.a = a.data() + item * stride_a;
          gi.b = b.data() + item * k * n;
          gi.c = expect.data();
          gemm_naive(gi);
          for (int64_t e = 0; e < m * n; ++e) {
            ASSERT_NEAR(c[static_cast<size_t>(item * m * n + e)], expect[static_cast<size_t>(e)], 1e-4)
                << "item " << item << " element " << e;
          }
        }
      } else {
        ASSERT_EQ(0, std::memcmp(c.data(), ref.data(), c.size() * sizeof(float))) << "threads=" << t;
      }
    }
  }
}

// The bias epilogue (GemmArgs::bias, a layer's bias added to each finished tile) gives the numbers
// of the product followed by a separate sweep C[i][j] += bias[j], bit for bit: edge tiles, K over
// several K blocks, alpha/beta, padded C, every transpose, batched with a shared bias, any thread
// count; and gemm_naive applies it the same way.
TEST(Gemm, BiasEpilogueEqualsASweepAfterTheProduct) {
  ThreadCountGuard guard;
  std::vector<Problem> problems;
  problems.emplace_back(false, false, 504, 256, 256, 0, 1.0f, 0.0f, 41);  // H W-like
  problems.emplace_back(false, true, 130, 77, 600, 3, 0.5f, 1.5f, 42);    // 3 K blocks, edges, padding
  problems.emplace_back(true, false, 63, 45, 63, 0, 1.0f, 0.0f, 43);
  problems.emplace_back(true, true, 9, 32, 1, 0, 2.0f, 0.0f, 44);         // one register block
  for (const Problem& pr : problems) {
    Rng rng(7);
    std::vector<float> bias(static_cast<size_t>(pr.n));
    for (auto& v : bias) v = rng.uniform() * 4.0f - 2.0f;
    auto sweep = [&](std::vector<float>& c) {
      for (int64_t i = 0; i < pr.m; ++i)
        for (int64_t j = 0; j < pr.n; ++j) c[static_cast<size_t>(i * pr.ldc + j)] += bias[static_cast<size_t>(j)];
    };
    set_num_threads(1);
    std::vector<float> expect = pr.c0;
    gemm(pr.args(expect));
    sweep(expect);
    std::vector<float> naive = pr.c0, naive_sweep = pr.c0;
    GemmArgs gn = pr.args(naive);
    gn.bias = bias.data();
    gemm_naive(gn);
    gemm_naive(pr.args(naive_sweep));
    sweep(naive_sweep);
    ASSERT_EQ(0, std::memcmp(naive.data(), naive_sweep.data(), naive.size() * sizeof(float))) << "naive, m=" << pr.m;
    for (const int t : {1, 2, 3, 7}) {
      set_num_threads(t);
      std::vector<float> c = pr.c0;
      GemmArgs g = pr.args(c);
      g.bias = bias.data();
      gemm(g);
      ASSERT_EQ(0, std::memcmp(c.data(), expect.data(), c.size() * sizeof(float)))
          << "threads=" << t << " m=" << pr.m << " n=" << pr.n << " k=" << pr.k;
    }
  }
  // batched, one bias shared by every item
  const int64_t count = 40, m = 63, k = 63, n = 70;
  Rng rng(45);
  std::vector<float> a(static_cast<size_t>(m * k)), b(static_cast<size_t>(count * k * n)), bias(static_cast<size_t>(n));
  for (auto& v : a) v = rng.uniform() - 0.5f;
  for (auto& v : b) v = rng.uniform() - 0.5f;
  for (auto& v : bias) v = rng.uniform() - 0.5f;
  GemmArgs g;
  g.m = m, g.n = n, g.k = k;
  g.a = a.data(), g.lda = k;
  g.b = b.data(), g.ldb = n;
  g.ldc = n;
  std::vector<float> expect(static_cast<size_t>(count * m * n));
  set_num_threads(1);
  g.c = expect.data();
  gemm_batched(g, count, 0, k * n, m * n);
  for (size_t e = 0; e < expect.size(); ++e) expect[e] += bias[e % static_cast<size_t>(n)];
  g.bias = bias.data();
  for (const int t : {1, 2, 3}) {
    set_num_threads(t);
    std::vector<float> c(expect.size());
    g.c = c.data();
    gemm_batched(g, count, 0, k * n, m * n);
    ASSERT_EQ(0, std::memcmp(c.data(), expect.data(), c.size() * sizeof(float))) << "batched, threads=" << t;
  }
}

TEST(Gemm, WideProductEqualsBatchedProductPerColumnBlock) {
  // att[K,K] @ h for a batch of [K,F] matrices laid side by side as one [K, B*F] matrix must give
  // the same values as the batched call (same K order per element).
  const int64_t kk = 63, f = 40, batch = 5;
  Rng rng(5);
  std::vector<float> att(static_cast<size_t>(kk * kk)), wide(static_cast<size_t>(kk * batch * f));
  for (auto& v : att) v = rng.uniform();
  for (auto& v : wide) v = rng.uniform();
  std::vector<float> items(static_cast<size_t>(batch * kk * f));
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t r = 0; r < kk; ++r)
      for (int64_t c = 0; c < f; ++c) items[static_cast<size_t>((b * kk + r) * f + c)] = wide[static_cast<size_t>(r * batch * f + b * f + c)];
  std::vector<float> c_wide(static_cast<size_t>(kk * batch * f)), c_items(items.size());
  GemmArgs g;
  g.m = kk;
  g.k = kk;
  g.n = batch * f;
  g.a = att.data();
  g.lda = kk;
  g.b = wide.data();
  g.ldb = batch * f;
  g.c = c_wide.data();
  g.ldc = batch * f;
  gemm(g);
  g.n = f;
  g.b = items.data();
  g.ldb = f;
  g.c = c_items.data();
  g.ldc = f;
  gemm_batched(g, batch, 0, kk * f, kk * f);
  for (int64_t b = 0; b < batch; ++b)
    for (int64_t r = 0; r < kk; ++r)
      for (int64_t c = 0; c < f; ++c)
        ASSERT_EQ(c_items[static_cast<size_t>((b * kk + r) * f + c)], c_wide[static_cast<size_t>(r * batch * f + b * f + c)]);
}

TEST(Gemm, RejectsBadArguments) {
  std::vector<float> a(6), b(6), c(4);
  GemmArgs g{.m = 2, .n = 2, .k = 3, .a = a.data(), .lda = 3, .b = b.data(), .ldb = 2, .c = c.data(), .ldc = 2};
  gemm(g);   // valid
  GemmArgs bad = g;
  bad.lda = 2;
  EXPECT_THROW(gemm(bad), rc::Error);
  bad = g;
  bad.ldb = 1;
  EXPECT_THROW(gemm(bad), rc::Error);
  bad = g;
  bad.ldc = 1;
  EXPECT_EQ(kernels::gemm_check(bad), kernels::GemmError::SmallLdc);
  EXPECT_THROW(gemm(bad), rc::Error);
  bad = g;
  bad.m = -1;
  EXPECT_THROW(gemm(bad), rc::Error);
  bad = g;
  bad.b = nullptr;
  EXPECT_THROW(gemm(bad), rc::Error);
  EXPECT_THROW(gemm_batched(g, -1, 0, 6, 4), rc::Error);
  EXPECT_THROW(gemm_batched(g, 2, 0, 6, 1), rc::Error);   // overlapping C matrices
}

// The embedded core's way: a default (serial) Exec whose only hook hands out one caller-owned
// scratch block. Same bits as the pool-backed call.
TEST(Gemm, SerialExecWithCallerScratchMatchesPool) {
  static std::vector<float> block(kernels::gemm_scratch_floats(97, 131, 300));
  kernels::Exec serial;
  serial.thread_scratch = [](void*, size_t floats) -> float* { return floats <= block.size() ? block.data() : nullptr; };
  Problem pr(false, true, 97, 131, 300, 3, 1.0f, 0.0f, 11);
  std::vector<float> via_pool = pr.c0, via_serial = pr.c0;
  gemm(pr.args(via_pool));
  kernels::gemm(serial, pr.args(via_serial));
  EXPECT_EQ(via_pool, via_serial);
}

// gemm_scratch_floats(m, n, k) bounds what a call asks for, serially and with tiles shared out
// (an Exec whose run_each runs the tiles in turn, as 4 threads would cut them), and is small for
// a small product: the embedded core sizes its arena from it.
TEST(Gemm, ScratchAskedIsAtMostTheBound) {
  static size_t most = 0;
  static std::vector<float> block;
  kernels::Exec serial;
  serial.thread_scratch = [](void*, size_t floats) -> float* {
    most = std::max(most, floats);
    return floats <= block.size() ? block.data() : nullptr;
  };
  kernels::Exec shared = serial;
  shared.threads = 4;
  shared.run_each = [](void*, int64_t n, kernels::RangeBody body, void* ctx) {
    for (int64_t i = 0; i < n; ++i) body(ctx, i, i + 1);
  };
  const int64_t shapes[][3] = {{1, 1, 1}, {3, 5, 7}, {63, 3, 6}, {63, 256, 256}, {97, 131, 300}, {300, 700, 600},
                               {2, 1000, 513}};
  for (const auto& s : shapes) {
    const int64_t m = s[0], n = s[1], k = s[2];
    block.assign(kernels::gemm_scratch_floats(m, n, k), 0.0f);
    for (const kernels::Exec* ex : {&serial, &shared}) {
      Problem pr(false, false, m, n, k, 1, 1.0f, 0.0f, 5);
      std::vector<float> expect = pr.c0, got = pr.c0;
      gemm(pr.args(expect));
      most = 0;
      kernels::gemm(*ex, pr.args(got));
      EXPECT_GT(most, 0u) << m << "x" << n << "x" << k;
      EXPECT_LE(most, block.size()) << m << "x" << n << "x" << k;
      EXPECT_EQ(got, expect) << m << "x" << n << "x" << k;
    }
  }
  // 3 x 5 x 7 packs at most one register block of A and of B for its 7 steps.
  EXPECT_LE(kernels::gemm_scratch_floats(3, 5, 7), size_t(7 * (kernels::detail::kGemmMR + kernels::detail::kGemmNR) + 16));
  EXPECT_EQ(kernels::gemm_scratch_floats(0, 5, 7), 0u);
}

}  // namespace
}  // namespace rc::core

// Tests for core::Rng (xoshiro256** + splitmix64 and the derived draws of docs/rng.md) and
// core::NumpyRandomState (numpy's legacy RandomState.randint on MT19937).
//
// Rng golden values come from data_tools/rng_golden.py, an independent Python transcription of
// docs/rng.md (not from this C++ code). randint values come from numpy itself; each block names
// the command that printed them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rc::core {
namespace {

TEST(Rng, GoldenRawOutputs) {
  // python3 data_tools/rng_golden.py  ("seed 0 next_u64", "seed 42 next_u64")
  Rng r0(0);
  EXPECT_EQ(r0.next_u64(), 11091344671253066420ULL);
  EXPECT_EQ(r0.next_u64(), 13793997310169335082ULL);
  EXPECT_EQ(r0.next_u64(), 1900383378846508768ULL);
  EXPECT_EQ(r0.next_u64(), 7684712102626143532ULL);
  Rng r42(42);
  EXPECT_EQ(r42.next_u64(), 1546998764402558742ULL);
  EXPECT_EQ(r42.next_u64(), 6990951692964543102ULL);
  EXPECT_EQ(r42.next_u64(), 12544586762248559009ULL);
  EXPECT_EQ(r42.next_u64(), 17057574109182124193ULL);
}

TEST(Rng, GoldenUniform) {
  // Exact: (next >> 40) * 2^-24 is a multiple of 2^-24; %.9g round-trips float32.
  Rng r0(0);
  EXPECT_EQ(r0.uniform(), 0.601262987f);
  EXPECT_EQ(r0.uniform(), 0.747774065f);
  EXPECT_EQ(r0.uniform(), 0.103019953f);
  Rng r42(42);
  EXPECT_EQ(r42.uniform(), 0.0838629603f);
  EXPECT_EQ(r42.uniform(), 0.378980219f);
  EXPECT_EQ(r42.uniform(), 0.680043399f);
}

TEST(Rng, UniformDoubleUsesTop53Bits) {
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) {
    const uint64_t raw = b.next_u64();
    EXPECT_EQ(a.uniform_double(), static_cast<double>(raw >> 11) / 9007199254740992.0);
  }
}

TEST(Rng, GoldenNormal) {
  // Box-Muller in double rounded to float; libm log/cos may differ from Python's by an ulp of a
  // double, far below float resolution, so the float results agree exactly.
  Rng r(7);
  EXPECT_EQ(r.normal(), -0.279024005f);
  EXPECT_EQ(r.normal(), 1.89976859f);
  EXPECT_EQ(r.normal(), 2.13630605f);
  EXPECT_EQ(r.normal(), 0.280522138f);
}

TEST(Rng, GoldenGumbel) {
  // Float32 logs: the Python side uses numpy's float32 log, which may differ from the C
  // library's logf by 1 ulp per call; two calls -> allow 4 ulp relative.
  Rng r(7);
  const float expected[] = {1.0332408f, -0.244854674f, 1.74413002f, 3.95894527f};
  for (const float e : expected) {
    const float g = r.gumbel();
    EXPECT_NEAR(g, e, 4.0f * 1.2e-7f * std::fabs(e)) << "expected " << e;
  }
}

TEST(Rng, GumbelIsFiniteAtTheExtremesOfU) {
  // U = 0 gives -log(eps - log(eps)) (finite thanks to eps); the largest U < 1 stays finite too.
  const float e = 1e-10f;
  const float at_zero = -std::log(e - std::log(0.0f + e));
  EXPECT_TRUE(std::isfinite(at_zero));
  Rng r(123);
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(std::isfinite(r.gumbel()));
}

TEST(Rng, GoldenBelow) {
  Rng r(3);
  const uint64_t expected[] = {0, 1, 3, 6, 6, 9, 4, 9, 8, 1};
  for (const uint64_t e : expected) EXPECT_EQ(r.below(10), e);
  EXPECT_EQ(r.below(uint64_t{1} << 40), 70566408390ULL);
  EXPECT_EQ(r.below(uint64_t{1} << 40), 500715987757ULL);
  EXPECT_EQ(r.below(1), 0u);
  EXPECT_THROW(r.below(0), rc::Error);
}

TEST(Rng, BernoulliAndMoments) {
  Rng r(99);
  int hits = 0;
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    hits += r.bernoulli(0.3f) ? 1 : 0;
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
  }
  // Binomial sd = sqrt(n p (1-p)) ~ 205: 5 sd.
  EXPECT_NEAR(hits, 0.3 * n, 1025.0);
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  Rng edge(1);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(edge.bernoulli(0.0f));
    EXPECT_TRUE(edge.bernoulli(1.0f));
  }
}

TEST(Rng, StateRoundTripResumesTheStream) {
  Rng a(2024);
  for (int i = 0; i < 10; ++i) a.next_u64();
  Rng b(0);
  b.set_state(a.state());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next_u64(), b.next_u64());
}

TEST(NumpyRandomState, Mt19937MatchesTheClassicGenerator) {
  // Spec (evaluation protocols, section 2): first five outputs for seed 1234567890.
  std::mt19937 g(1234567890u);
  const uint32_t expected[] = {2657703298u, 1462474751u, 2541004134u, 640082991u, 3816866956u};
  for (const uint32_t e : expected) EXPECT_EQ(g(), e);
  NumpyRandomState r(1234567890u);
  for (const uint32_t e : expected) EXPECT_EQ(r.next32(), e);
}

std::vector<int64_t> draws(uint32_t seed, int64_t low, int64_t high, int count) {
  NumpyRandomState r(seed);
  std::vector<int64_t> out;
  for (int i = 0; i < count; ++i) out.push_back(r.randint(low, high));
  return out;
}

TEST(NumpyRandomState, RandintMatchesNumpy) {
  // /usr/bin/python3 -c "import numpy as np
  // for lo,hi in [(16,1350),(0,64),(0,65),(5,6),(0,2),(-10,10),(0,1<<20),(0,1000000007)]:
  //     r=np.random.RandomState(1234567890); print([int(r.randint(lo,hi)) for _ in range(8)])"
  using V = std::vector<int64_t>;
  EXPECT_EQ(draws(1234567890u, 16, 1350, 8), (V{1087, 1180, 1329, 955, 1145, 332, 660, 304}));
  EXPECT_EQ(draws(1234567890u, 0, 64, 8), (V{2, 63, 38, 47, 12, 51, 33, 43}));          // r = 63 = mask
  EXPECT_EQ(draws(1234567890u, 0, 65, 8), (V{2, 47, 12, 51, 33, 43, 60, 14}));          // r = 64: rejections
  EXPECT_EQ(draws(1234567890u, 5, 6, 8), (V{5, 5, 5, 5, 5, 5, 5, 5}));                  // r = 0
  EXPECT_EQ(draws(1234567890u, 0, 2, 8), (V{0, 1, 0, 1, 0, 1, 1, 1}));
  EXPECT_EQ(draws(1234567890u, -10, 10, 8), (V{-8, -4, 5, 2, 9, -9, 1, -1}));
  EXPECT_EQ(draws(1234567890u, 0, 1 << 20, 8), (V{611714, 759807, 304486, 451631, 50316, 69427, 228641, 732075}));
  EXPECT_EQ(draws(1234567890u, 0, 1000000007, 8),
            (V{510219650, 388732927, 393520486, 640082991, 595641484, 998313779, 608402721, 780872619}));
  // /usr/bin/python3 -c "import numpy as np; r=np.random.RandomState(0); print([int(r.randint(0,100)) for _ in range(8)])"
  EXPECT_EQ(draws(0u, 0, 100, 8), (V{44, 47, 64, 67, 67, 9, 83, 21}));
}

TEST(NumpyRandomState, EmptyRangeConsumesNothing) {
  // /usr/bin/python3 -c "import numpy as np; r=np.random.RandomState(1234567890)
  // print([int(r.randint(16,1350)) if i%3 else int(r.randint(7,8)) for i in range(9)])"
  NumpyRandomState r(1234567890u);
  std::vector<int64_t> got;
  for (int i = 0; i < 9; ++i) got.push_back(i % 3 ? r.randint(16, 1350) : r.randint(7, 8));
  EXPECT_EQ(got, (std::vector<int64_t>{7, 1087, 1180, 7, 1329, 955, 7, 1145, 332}));
  EXPECT_THROW(r.randint(5, 5), rc::Error);
  EXPECT_THROW(r.randint(6, 5), rc::Error);
}

TEST(NumpyRandomState, Srnn8WalkingStartFrames) {
  // Evaluation protocols, section 3: walking, T1 = 1500, T2 = 1261, draws alternate sub 1 / sub 2.
  NumpyRandomState r(1234567890u);
  std::vector<int64_t> got;
  for (int i = 0; i < 8; ++i) got.push_back(i % 2 == 0 ? r.randint(16, 1500 - 150) : r.randint(16, 1261 - 150));
  EXPECT_EQ(got, (std::vector<int64_t>{1087, 955, 1145, 332, 660, 304, 201, 54}));
}

TEST(NumpyRandomState, CmuBasketballStartFrames) {
  // Evaluation protocols, section 4: CMU basketball, T = 289, 8 draws randint(0, T - 75).
  NumpyRandomState r(1234567890u);
  std::vector<int64_t> got;
  for (int i = 0; i < 8; ++i) got.push_back(r.randint(0, 289 - 75));
  EXPECT_EQ(got, (std::vector<int64_t>{130, 102, 47, 140, 51, 33, 171, 105}));
}

}  // namespace
}  // namespace rc::core

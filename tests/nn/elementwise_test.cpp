// The elementwise layer ops outside the fused layers: add's gradient, and inverted dropout
// (the model's own, kernels/dropout_mask.hpp): mask statistics and scaling, golden values of the
// counter stream (data_tools/rng_golden.py), one Rng draw per mask, the same mask for every
// thread count, the identity cases, the backward through the same mask, the p range, and that a
// seed fixes the mask.
#include "nn/elementwise.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"
#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "kernels/dropout_mask.hpp"

namespace rc::nn {
namespace {

TEST(Add, GradientsMatchFiniteDifferences) {
  core::Rng rng(3);
  const std::vector<core::Tensor> in{ad::uniform_tensor({3, 4}, rng), ad::uniform_tensor({3, 4}, rng)};
  const auto r = ad::gradcheck([](const std::vector<ad::Var>& v) { return nn::add(v[0], v[1]); }, in);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_THROW(nn::add(ad::Var(core::Tensor({2})), ad::Var(core::Tensor({3}))), rc::Error);
}

TEST(Dropout, MaskIsZeroOrScaledWithTheRightRate) {
  core::Rng rng(7);
  const float p = 0.3f;
  const core::Tensor m = dropout_mask({200, 500}, p, true, rng);
  ASSERT_EQ(m.numel(), 100000);
  const float keep = 1.0f / (1.0f - p);
  int64_t zeros = 0;
  for (float v : m.values()) {
    ASSERT_TRUE(v == 0.0f || v == keep) << v;
    zeros += v == 0.0f;
  }
  // Binomial(1e5, 0.3): sd = 145, so 5 sd is 725.
  EXPECT_NEAR(double(zeros), 30000.0, 725.0);
}

TEST(Dropout, ForwardScalesKeptValuesAndBackwardUsesTheSameMask) {
  core::Rng data(1);
  const core::Tensor x0 = ad::uniform_tensor({4, 50}, data, 0.5f, 1.5f);
  core::Rng rng(9), replay(9);
  ad::Var x(x0, true);
  const ad::Var y = dropout(x, 0.5f, true, rng);
  const core::Tensor mask = dropout_mask(x0.shape(), 0.5f, true, replay);  // the same draws
  bool some_dropped = false, some_kept = false;
  for (int64_t i = 0; i < x0.numel(); ++i) {
    EXPECT_EQ(y.value()[i], x0[i] * mask[i]) << i;
    some_dropped = some_dropped || mask[i] == 0.0f;
    some_kept = some_kept || mask[i] == 2.0f;
  }
  EXPECT_TRUE(some_dropped && some_kept);
  const core::Tensor seed = ad::uniform_tensor(x0.shape(), data);
  ad::tape().backward(y, seed);
  for (int64_t i = 0; i < x0.numel(); ++i) EXPECT_EQ(x.grad()[i], seed[i] * mask[i]) << i;
}

// Values printed by data_tools/rng_golden.py, an independent transcription of docs/rng.md.
TEST(Dropout, CounterStreamAndMaskMatchTheGoldenValues) {
  EXPECT_EQ(kernels::counter_bits(42, 0), 13679457532755275413ull);
  EXPECT_EQ(kernels::counter_bits(42, 1), 2949826092126892291ull);
  EXPECT_EQ(kernels::counter_bits(42, 2), 5139283748462763858ull);
  core::Rng rng(5), replay(5);
  EXPECT_EQ(replay.next_u64(), 5320248114040590185ull);  // the mask's key
  const core::Tensor m = dropout_mask({12}, 0.3f, true, rng);
  const float k = 1.42857146f;
  const float expected[] = {0, k, k, k, 0, k, k, k, 0, k, k, k};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(m[i], expected[i]) << i;
  EXPECT_EQ(rng.next_u64(), replay.next_u64());  // a mask consumes exactly one draw
}

// Each element's draw depends only on (key, index): masks, outputs and gradients are the same
// bits for every thread count (the tensor is large enough to be split).
TEST(Dropout, SameMaskAndGradientForEveryThreadCount) {
  core::Rng data(3);
  const core::Tensor x0 = ad::uniform_tensor({3, 70001}, data, -1.0f, 1.0f);
  const core::Tensor seed = ad::uniform_tensor(x0.shape(), data, -1.0f, 1.0f);
  std::vector<core::Tensor> masks, outs, grads;
  for (const int threads : {1, 2, 3, 7}) {
    const core::ScopedThreads scoped(threads);
    core::Rng rng(21);
    masks.push_back(dropout_mask(x0.shape(), 0.3f, true, rng));
    ad::Var x(x0, true);
    const ad::Var y = dropout(x, 0.3f, true, rng);
    ad::tape().backward(y, seed);
    outs.push_back(y.value());
    grads.push_back(x.grad());
  }
  for (size_t r = 1; r < masks.size(); ++r) {
    EXPECT_EQ(masks[0].values(), masks[r].values()) << r;
    EXPECT_EQ(outs[0].values(), outs[r].values()) << r;
    EXPECT_EQ(grads[0].values(), grads[r].values()) << r;
  }
}

// dropout keeps only the mask's key and regenerates the mask for the backward: values and
// gradients must equal the float-mask op fed the same draws, also for a scale (1/0.7) that is
// not a power of two and for negative upstream gradients.
TEST(Dropout, KeyedMaskEqualsTheFloatMaskOpBitForBit) {
  core::Rng data(2);
  const core::Tensor x0 = ad::uniform_tensor({8, 300}, data, -2.0f, 2.0f);
  const core::Tensor seed = ad::uniform_tensor(x0.shape(), data, -1.0f, 1.0f);
  core::Rng rng(11), replay(11);
  ad::Var xa(x0, true), xb(x0, true);
  const ad::Var ya = dropout(xa, 0.3f, true, rng);
  ad::tape().backward(ya, seed);  // one tape per backward: run each op's before the next
  const ad::Var yb = dropout_with_mask(xb, dropout_mask(x0.shape(), 0.3f, true, replay));
  ad::tape().backward(yb, seed);
  for (int64_t i = 0; i < x0.numel(); ++i) {
    ASSERT_EQ(ya.value()[i], yb.value()[i]) << i;
    ASSERT_EQ(std::signbit(xa.grad()[i]), std::signbit(xb.grad()[i])) << i;
    ASSERT_EQ(xa.grad()[i], xb.grad()[i]) << i;
  }
}

TEST(Dropout, IdentityInEvalModeOrWithZeroRateAndDrawsNothing) {
  core::Rng rng(5), untouched(5);
  const ad::Var x(core::Tensor({3}, {1.0f, 2.0f, 3.0f}));
  EXPECT_EQ(dropout(x, 0.4f, false, rng).node(), x.node());
  EXPECT_EQ(dropout(x, 0.0f, true, rng).node(), x.node());
  EXPECT_EQ(rng.uniform(), untouched.uniform());  // no draws were consumed
}

TEST(Dropout, RejectsRatesOutsideZeroToOne) {
  core::Rng rng(5);
  const ad::Var x(core::Tensor({3}));
  EXPECT_THROW(dropout(x, 1.0f, true, rng), rc::Error);
  EXPECT_THROW(dropout(x, -0.1f, true, rng), rc::Error);
  EXPECT_THROW(dropout(x, std::nanf(""), true, rng), rc::Error);
}

TEST(Dropout, GradientMatchesFiniteDifferencesForAFixedSeed) {
  core::Rng rng(6);
  const std::vector<core::Tensor> in{ad::uniform_tensor({5, 6}, rng)};
  const auto r = ad::gradcheck(
      [](const std::vector<ad::Var>& v) {
        core::Rng fixed(42);  // the same mask on every evaluation
        return dropout(v[0], 0.25f, true, fixed);
      },
      in);
  EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace rc::nn

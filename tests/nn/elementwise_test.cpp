// The elementwise layer ops outside the fused layers: add's gradient, and inverted dropout
// (the model's own, kernels/activations.cpp): mask statistics and scaling, the identity cases,
// the backward through the same mask, the p range, and that a seed fixes the mask.
#include "nn/elementwise.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "autodiff/gradcheck.hpp"
#include "core/error.hpp"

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

// KL to the [0.9, 0.1] prior (Eq. 7, code form) with known p, the Gaussian NLL (Eq. 8 term)
// with known numbers, and their gradients.
#include "model/losses.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"

namespace rc::model {
namespace {

TEST(Losses, KlWithKnownProbabilities) {
  // logits (0, 0) -> p = (0.5, 0.5); logits (log 9, 0) -> p = (0.9, 0.1) = the prior -> KL 0
  const core::Tensor l({1, 2, 2}, {0.0f, 0.0f, std::log(9.0f), 0.0f});
  const double lp0 = double(float(std::log(0.9))), lp1 = double(float(std::log(0.1)));
  const double e0 = 0.5 * (std::log(0.5) - lp0) + 0.5 * (std::log(0.5) - lp1);
  const double kl = kl_categorical(ad::Var(l), 0.9f, 1e-16f).value().item();
  EXPECT_NEAR(kl, e0 / 2.0, 1e-6);  // mean over the 2 edges (the second contributes ~0)
}

TEST(Losses, KlGradient) {
  core::Rng rng(4);
  const auto r = ad::gradcheck([](const std::vector<ad::Var>& v) { return kl_categorical(v[0], 0.9f, 1e-16f); },
                               {ad::uniform_tensor({3, 4, 2}, rng)});
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(Losses, NllSumsOverEverythingDividedByNodes) {
  // B = 2, K = 2, T = 1: squared errors 1, 4, 0, 9 -> sum 14 / (2 * 0.5) / K=2 = 7
  const core::Tensor a({2, 2, 1}, {1, 2, 0, 3});
  const core::Tensor p({2, 2, 1}, {0, 0, 0, 0});
  EXPECT_NEAR(gaussian_nll(a, ad::Var(p), 0.5f).value().item(), 7.0, 1e-6);
  core::Rng rng(5);
  const core::Tensor t = ad::uniform_tensor({2, 3, 4}, rng);
  const auto r = ad::gradcheck([&](const std::vector<ad::Var>& v) { return gaussian_nll(t, v[0], 0.5f); },
                               {ad::uniform_tensor({2, 3, 4}, rng)});
  EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace rc::model

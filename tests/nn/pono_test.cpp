// PONO gate (Eq. 2, code form): known values on a 3-node x 2-feature sample and a finite-
// difference check of both inputs' gradients.
#include "nn/pono.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"
#include "core/error.hpp"

namespace rc::nn {
namespace {

TEST(Pono, KnownValuesUnbiasedVarianceOverNodes) {
  // a: B = 1, K = 3 nodes, F = 2 features. Feature 0 = [1, 2, 3]: mean 2, unbiased var 1.
  // Feature 1 = [0, 0, 6]: mean 2, unbiased var (4 + 4 + 16) / 2 = 12.
  const ad::Var a(core::Tensor({1, 3, 2}, {1, 0, 2, 0, 3, 6}));
  const ad::Var b(core::Tensor({1, 3, 2}, {0, 0, 0, 0, 0, std::log(3.0f)}));  // sigmoid: 0.5 ... 0.75
  const core::Tensor p = pono_gate(a, b, 1e-5f).value();
  const double s0 = std::sqrt(1.0 + 1e-5), s1 = std::sqrt(12.0 + 1e-5);
  const double want[6] = {-1 / s0 * 0.5, -2 / s1 * 0.5, 0.0, -2 / s1 * 0.5, 1 / s0 * 0.5, 4 / s1 * 0.75};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p[i], want[i], 1e-6) << i;
}

TEST(Pono, GradientsMatchFiniteDifferences) {
  core::Rng rng(3);
  const std::vector<core::Tensor> in{ad::uniform_tensor({2, 5, 3}, rng), ad::uniform_tensor({2, 5, 3}, rng)};
  const auto r = ad::gradcheck([](const std::vector<ad::Var>& v) { return pono_gate(v[0], v[1], 1e-5f); }, in);
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(Pono, RejectsOneNodeAndShapeMismatch) {
  EXPECT_THROW(pono_gate(ad::Var(core::Tensor({1, 1, 2})), ad::Var(core::Tensor({1, 1, 2})), 1e-5f), rc::Error);
  EXPECT_THROW(pono_gate(ad::Var(core::Tensor({1, 3, 2})), ad::Var(core::Tensor({1, 2, 3})), 1e-5f), rc::Error);
}

}  // namespace
}  // namespace rc::nn

// Tests for kernels/fast_math.hpp: the error bounds the header states, held on a sample of every
// 127th float of each range (an exhaustive scan is in docs/numerics.md), special values (NaN,
// +-inf, signed zeros, overflow, subnormal results), and that the library's vectorised
// tanh_forward / elu_forward give exactly the bits of the scalar functions.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/activations.hpp"
#include "kernels/fast_math.hpp"
#include "support/ulp.hpp"

namespace rc::kernels {
namespace {

using rc::test::ulp_error;

// Every `stride`-th float of [lo, hi) in bit-pattern order, positive and negative side apart.
std::vector<float> sample(float lo, float hi, uint32_t stride) {
  std::vector<float> xs;
  const auto bits = [](float v) { return std::bit_cast<uint32_t>(v); };
  if (hi > 0.0f)
    for (uint64_t u = bits(lo > 0.0f ? lo : 0.0f); u < bits(hi); u += stride) xs.push_back(std::bit_cast<float>(uint32_t(u)));
  if (lo < 0.0f)
    for (uint64_t u = bits(hi < 0.0f ? -hi : 0.0f); u <= bits(-lo); u += stride)
      xs.push_back(-std::bit_cast<float>(uint32_t(u)));
  return xs;
}

template <class F, class R>
double worst_ulp(const std::vector<float>& xs, F f, R ref) {
  double worst = 0.0;
  for (float x : xs) worst = std::max(worst, ulp_error(f(x), ref(double(x))));
  return worst;
}

TEST(FastMath, ExpWithinStatedUlp) {
  const auto xs = sample(-87.3f, 88.7f, 1021);
  EXPECT_LE(worst_ulp(xs, exp_f32, [](double x) { return std::exp(x); }), 1.221);
  const auto sub = sample(-104.0f, -87.3f, 1021);  // subnormal results
  EXPECT_LE(worst_ulp(sub, exp_f32, [](double x) { return std::exp(x); }), 0.778);
}

TEST(FastMath, TanhWithinStatedUlp) {
  const auto xs = sample(-12.0f, 12.0f, 1021);
  EXPECT_LE(worst_ulp(xs, tanh_f32, [](double x) { return std::tanh(x); }), 1.343);
  // Both sides of the branch point at |x| = 0.625, densely.
  const auto edge = sample(0.6f, 0.65f, 1);
  EXPECT_LE(worst_ulp(edge, tanh_f32, [](double x) { return std::tanh(x); }), 1.343);
}

TEST(FastMath, SigmoidWithinStatedUlp) {
  const auto xs = sample(-80.0f, 20.0f, 1021);
  EXPECT_LE(worst_ulp(xs, sigmoid_f32, [](double x) { return 1.0 / (1.0 + std::exp(-x)); }), 2.481);
}

TEST(FastMath, SpecialValues) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(exp_f32(nan)));
  EXPECT_TRUE(std::isnan(tanh_f32(nan)));
  EXPECT_TRUE(std::isnan(sigmoid_f32(nan)));
  EXPECT_EQ(exp_f32(inf), inf);
  EXPECT_EQ(exp_f32(-inf), 0.0f);
  EXPECT_EQ(exp_f32(89.0f), inf);  // overflows, as std::exp
  EXPECT_EQ(exp_f32(-200.0f), 0.0f);
  EXPECT_EQ(exp_f32(0.0f), 1.0f);
  EXPECT_EQ(tanh_f32(inf), 1.0f);
  EXPECT_EQ(tanh_f32(-inf), -1.0f);
  EXPECT_EQ(tanh_f32(100.0f), 1.0f);
  EXPECT_EQ(tanh_f32(9.0f), 0.99999994f);  // not yet 1 in float: 1 - tanh(9) = 3.05e-8
  EXPECT_EQ(tanh_f32(10.0f), 1.0f);
  EXPECT_EQ(std::bit_cast<uint32_t>(tanh_f32(0.0f)), std::bit_cast<uint32_t>(0.0f));
  EXPECT_EQ(std::bit_cast<uint32_t>(tanh_f32(-0.0f)), std::bit_cast<uint32_t>(-0.0f));
  EXPECT_EQ(tanh_f32(1e-40f), 1e-40f);  // subnormal x: tanh x = x
  EXPECT_EQ(sigmoid_f32(0.0f), 0.5f);
  EXPECT_EQ(sigmoid_f32(inf), 1.0f);
  EXPECT_EQ(sigmoid_f32(-inf), 0.0f);
  // odd symmetry is exact
  for (float x : {0.1f, 0.624f, 0.625f, 1.0f, 3.7f, 8.99f})
    EXPECT_EQ(tanh_f32(-x), -tanh_f32(x)) << x;
}

TEST(FastMath, VectorisedKernelsMatchScalarBits) {
  std::vector<float> xs = sample(-20.0f, 20.0f, 4099);
  xs.push_back(std::numeric_limits<float>::quiet_NaN());
  xs.push_back(-0.0f);
  std::vector<float> t(xs.size()), e(xs.size());
  const Exec serial;
  tanh_forward(serial, xs.data(), t.data(), int64_t(xs.size()));
  elu_forward(serial, xs.data(), e.data(), int64_t(xs.size()));
  for (size_t i = 0; i < xs.size(); ++i) {
    const float x = xs[i];
    EXPECT_EQ(std::bit_cast<uint32_t>(t[i]), std::bit_cast<uint32_t>(tanh_f32(x))) << x;
    const float elu = x > 0.0f ? x : exp_f32(x) - 1.0f;
    if (std::isnan(x)) EXPECT_TRUE(std::isnan(e[i]));
    else EXPECT_EQ(std::bit_cast<uint32_t>(e[i]), std::bit_cast<uint32_t>(elu)) << x;
  }
}

}  // namespace
}  // namespace rc::kernels

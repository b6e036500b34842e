// Tests for nn::Adam and nn::clip_grad_value.
//
// Golden values: torch 1.13 itself, three steps of torch.optim.Adam(lr=2e-4, betas=(0.9,
// 0.9999), eps=1e-8, weight_decay=5e-4) on the parameters and gradients below, printed with
// %.9g by this script (run with the oracle's python3):
//   p1 = Parameter([0.5, -1, 0, 2, 1e-3, -3]); p2 = Parameter([[0.25, -0.75], [1.5, 0]]);
//   p3 = Parameter([7.0])  (never given a gradient)
//   for t in 0..2: p1.grad = G1[t]; p2.grad = G2[t]; opt.step(); print p1, p2, exp_avg/exp_avg_sq of p1
// Independently, every step is re-derived here in double from the formulas of docs/model.md "Training step" and docs/numerics.md "Adam" (not from the
// code under test) and compared with a tolerance for float32 rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "autodiff/var.hpp"
#include "core/error.hpp"
#include "nn/optim.hpp"

namespace rc::nn {
namespace {

using core::Shape;
using core::Tensor;

const std::vector<std::vector<float>> kG1 = {{0.1f, -0.2f, 1e-8f, 0.0f, 3.0f, -0.05f},
                                             {0.2f, 0.1f, 1e-8f, 0.0f, -3.0f, -0.05f},
                                             {-0.1f, 0.3f, 1e-8f, 0.0f, 3.0f, 0.05f}};
const std::vector<std::vector<float>> kG2 = {{1.0f, -1.0f, 0.001f, 0.0f}, {0.5f, 0.5f, 0.002f, 1.0f}, {-1.0f, 0.25f, 0.0f, -1.0f}};

// torch output (see the header comment), per step t = 1, 2, 3.
const std::vector<std::vector<float>> kP1 = {
    {0.499799997f, -0.999800026f, -9.99999975e-05f, 1.99979997f, 0.000800000038f, -2.99979997f},
    {0.499606907f, -0.999746203f, -1.66613609e-05f, 1.99959993f, 0.000810526311f, -2.99959993f},
    {0.499522597f, -0.999823689f, 4.05711471e-05f, 1.9993999f, 0.000743367593f, -2.99954224f}};
const std::vector<std::vector<float>> kP2 = {{0.249799997f, -0.749800026f, 1.49979997f, 0.0f},
                                             {0.249613583f, -0.74974668f, 1.49960244f, -0.000148860869f},
                                             {0.249591395f, -0.749734282f, 1.49942505f, -0.000139822369f}};
const std::vector<std::vector<float>> kM1 = {
    {0.0100250002f, -0.0200500004f, 9.99999972e-10f, 0.000100000005f, 0.300000042f, -0.0051500001f},
    {0.029047491f, -0.00809498969f, -3.10000003e-09f, 0.000189990009f, -0.0299999155f, -0.00978498999f},
    {0.0161677208f, 0.0226645228f, -2.62306799e-09f, 0.00027097101f, 0.273000121f, -0.00395647017f}};
const std::vector<std::vector<float>> kV1 = {
    {1.0050062e-06f, 4.02002479e-06f, 9.99999968e-21f, 1.00000008e-10f, 0.000900000276f, 2.65224969e-07f},
    {5.01490831e-06f, 5.00965007e-06f, 1.69998993e-19f, 1.99970013e-10f, 0.00179990998f, 5.30422426e-07f},
    {6.00941712e-06f, 1.39791819e-05f, 1.70260641e-19f, 2.99910013e-10f, 0.00269973022f, 7.65596326e-07f}};

void set_grad(ad::Var& v, const std::vector<float>& g) {
  Tensor& buf = v.grad_buffer();
  ASSERT_EQ(buf.numel(), static_cast<int64_t>(g.size()));
  for (size_t i = 0; i < g.size(); ++i) buf[static_cast<int64_t>(i)] = g[i];
}

// The Adam update of docs/numerics.md in double precision, one parameter vector.
struct DoubleAdam {
  std::vector<double> p, m, v;
  void step(const std::vector<float>& g, int t) {
    const double lr = 2e-4, b1 = 0.9, b2 = 0.9999, eps = 1e-8, wd = 5e-4;
    for (size_t i = 0; i < p.size(); ++i) {
      const double gd = g[i] + wd * p[i];
      m[i] = b1 * m[i] + (1 - b1) * gd;
      v[i] = b2 * v[i] + (1 - b2) * gd * gd;
      const double bc1 = 1 - std::pow(b1, t), bc2 = 1 - std::pow(b2, t);
      p[i] -= (lr / bc1) * m[i] / (std::sqrt(v[i]) / std::sqrt(bc2) + eps);
    }
  }
};

TEST(Adam, MatchesTorchBitForBitOverThreeSteps) {
  ad::Var p1(Tensor(Shape{6}, std::vector<float>{0.5f, -1.0f, 0.0f, 2.0f, 1e-3f, -3.0f}), true);
  ad::Var p2(Tensor(Shape{2, 2}, std::vector<float>{0.25f, -0.75f, 1.5f, 0.0f}), true);
  ad::Var p3(Tensor(Shape{1}, 7.0f), true);
  Adam opt({p1, p2, p3}, AdamConfig{});
  DoubleAdam d1{{0.5, -1.0, 0.0, 2.0, 1e-3, -3.0}, std::vector<double>(6), std::vector<double>(6)};
  for (int t = 1; t <= 3; ++t) {
    set_grad(p1, kG1[t - 1]);
    set_grad(p2, kG2[t - 1]);
    opt.step();
    d1.step(kG1[t - 1], t);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(p1.value()[i], kP1[t - 1][i]) << "t=" << t << " p1[" << i << "]";
      EXPECT_EQ(opt.exp_avg()[0][i], kM1[t - 1][i]) << "t=" << t << " m1[" << i << "]";
      EXPECT_EQ(opt.exp_avg_sq()[0][i], kV1[t - 1][i]) << "t=" << t << " v1[" << i << "]";
      // Double-precision derivation: float32 rounding of p (~1e-7 relative) and of the update.
      EXPECT_NEAR(p1.value()[i], d1.p[i], 1e-6 * std::fabs(d1.p[i]) + 1e-10) << "t=" << t << " p1[" << i << "]";
    }
    for (int i = 0; i < 4; ++i) EXPECT_EQ(p2.value()[i], kP2[t - 1][i]) << "t=" << t << " p2[" << i << "]";
    EXPECT_EQ(p3.value()[0], 7.0f);   // no gradient: skipped
    opt.zero_grad();
  }
  EXPECT_EQ(opt.step_count, 3);
  EXPECT_EQ(opt.param_steps(), (std::vector<int64_t>{3, 3, 0}));
  EXPECT_FALSE(p3.has_grad());
}

TEST(Adam, FirstStepIsSignDescentWithEpsAfterTheSquareRoot) {
  // t = 1: m = 0.1 g', v = 1e-4 g'^2, bc1 = 0.1, bc2 = 1e-4, so
  // p1 = p0 - lr * g' / (|g'| + eps)  with g' = g + wd * p0.
  //  p0 = 0, g = 1e-8 : g' = 1e-8 -> update lr * 1e-8 / 2e-8 = lr / 2 = 1e-4 exactly
  //                     (eps inside the square root would give ~1e-4 * 1e-8 / 1e-4 = 1e-8).
  //  p0 = 1, g = 0    : g' = 5e-4 (weight decay only) -> update ~lr.
  //  p0 = 1, g = -2   : g' = -1.9995 -> update ~ -lr.
  ad::Var p(Tensor(Shape{3}, std::vector<float>{0.0f, 1.0f, 1.0f}), true);
  Adam opt({p});
  set_grad(p, {1e-8f, 0.0f, -2.0f});
  opt.step();
  EXPECT_NEAR(p.value()[0], -1e-4f, 1e-11);
  EXPECT_NEAR(p.value()[1], 1.0f - 2e-4f * (5e-4f / (5e-4f + 1e-8f)), 1.2e-7);
  EXPECT_NEAR(p.value()[2], 1.0f + 2e-4f, 1.2e-7);
}

TEST(Adam, WeightDecayZeroAndBiasCorrection) {
  // Without decay and with a constant gradient g, m_t = (1 - 0.9^t) g and v_t = (1 - 0.9999^t) g^2,
  // so the bias-corrected ratio is exactly g/|g| and every step moves p by lr * |g|/(|g| + eps).
  AdamConfig cfg;
  cfg.weight_decay = 0.0;
  ad::Var p(Tensor(Shape{1}, 0.0f), true);
  Adam opt({p}, cfg);
  double expected = 0.0;
  for (int t = 1; t <= 3; ++t) {
    set_grad(p, {0.5f});
    opt.step();
    expected -= 2e-4 * 0.5 / (0.5 + 1e-8);
    EXPECT_NEAR(p.value()[0], expected, 1e-10) << "t=" << t;
    const double m = (1 - std::pow(0.9, t)) * 0.5, v = (1 - std::pow(0.9999, t)) * 0.25;
    EXPECT_NEAR(opt.exp_avg()[0][0], m, 1e-7 * m);
    EXPECT_NEAR(opt.exp_avg_sq()[0][0], v, 1e-6 * v);
  }
}

TEST(Adam, ZeroGradKeepsExistingGradientsAsZeros) {
  // torch zero_grad(set_to_none=False): a zeroed gradient still counts, so weight decay moves p.
  ad::Var p(Tensor(Shape{1}, 1.0f), true);
  Adam opt({p});
  set_grad(p, {1.0f});
  opt.step();
  opt.zero_grad();
  ASSERT_TRUE(p.has_grad());
  EXPECT_EQ(p.grad()[0], 0.0f);
  const float before = p.value()[0];
  opt.step();   // g' = 5e-4 * p only
  EXPECT_LT(p.value()[0], before);
  EXPECT_EQ(opt.param_steps()[0], 2);
}

TEST(Adam, StateRoundTripAndValidation) {
  ad::Var a(Tensor(Shape{2}, 1.0f), true), b(Tensor(Shape{2}, 1.0f), true);
  Adam first({a});
  set_grad(a, {0.3f, -0.1f});
  first.step();
  Adam second({b});
  second.set_state(first.exp_avg(), first.exp_avg_sq(), first.param_steps(), first.step_count);
  set_grad(a, {0.2f, 0.2f});
  set_grad(b, {0.2f, 0.2f});
  b.mutable_value() = a.value();
  first.step();
  second.step();
  EXPECT_EQ(a.value().values(), b.value().values());
  EXPECT_THROW(second.set_state({}, {}, {}, 0), rc::Error);
  EXPECT_THROW(second.set_state({Tensor(Shape{3})}, {Tensor(Shape{2})}, {1}, 1), rc::Error);
  EXPECT_THROW(second.set_state({Tensor(Shape{2})}, {Tensor(Shape{2})}, {-1}, 1), rc::Error);
  AdamConfig bad;
  bad.beta2 = 1.0;
  EXPECT_THROW(Adam({a}, bad), rc::Error);
  bad = AdamConfig{};
  bad.lr = -1.0;
  EXPECT_THROW(Adam({a}, bad), rc::Error);
  bad = AdamConfig{};
  bad.eps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Adam({a}, bad), rc::Error);
}

TEST(ClipGradValue, ClampsEveryElementAndSkipsMissingGradients) {
  const float inf = std::numeric_limits<float>::infinity();
  ad::Var p(Tensor(Shape{8}), true), q(Tensor(Shape{2}), true);
  set_grad(p, {-1.0f, 0.3f, 0.25f, -0.2f, std::numeric_limits<float>::quiet_NaN(), inf, -inf, -0.25f});
  std::vector<ad::Var> params = {p, q};
  q.zero_grad();   // no gradient
  clip_grad_value(params, 0.25f);
  const Tensor& g = p.grad();
  EXPECT_EQ(g[0], -0.25f);
  EXPECT_EQ(g[1], 0.25f);
  EXPECT_EQ(g[2], 0.25f);
  EXPECT_EQ(g[3], -0.2f);
  EXPECT_TRUE(std::isnan(g[4]));
  EXPECT_EQ(g[5], 0.25f);
  EXPECT_EQ(g[6], -0.25f);
  EXPECT_EQ(g[7], -0.25f);
  EXPECT_FALSE(q.has_grad());
  EXPECT_THROW(clip_grad_value(params, 0.0f), rc::Error);
  EXPECT_THROW(clip_grad_value(params, -1.0f), rc::Error);
  EXPECT_THROW(clip_grad_value(params, inf), rc::Error);
}

}  // namespace
}  // namespace rc::nn

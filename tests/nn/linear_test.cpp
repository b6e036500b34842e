// Linear layer (torch layout, weight [out, in]) against loops, and its gradients.
#include "nn/linear.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"
#include "nn/elementwise.hpp"
#include "nn/elu_mlp.hpp"

namespace rc::nn {
namespace {

TEST(Linear, RowsOfAnyLeadingShape) {
  core::Rng rng(1);
  const core::Tensor x = ad::uniform_tensor({2, 3, 4}, rng), w = ad::uniform_tensor({5, 4}, rng),
                     b = ad::uniform_tensor({5}, rng);
  const core::Tensor y = nn::linear(ad::Var(x), ad::Var(w), ad::Var(b)).value();
  ASSERT_EQ(y.shape(), (core::Shape{2, 3, 5}));
  for (int r = 0; r < 6; ++r)
    for (int o = 0; o < 5; ++o) {
      double s = b[o];
      for (int i = 0; i < 4; ++i) s += double(x[r * 4 + i]) * w[o * 4 + i];
      EXPECT_NEAR(y[r * 5 + o], s, 1e-6);
    }
}

TEST(Linear, Gradients) {
  core::Rng rng(2);
  const std::vector<core::Tensor> in{ad::uniform_tensor({3, 4}, rng), ad::uniform_tensor({2, 4}, rng),
                                     ad::uniform_tensor({2}, rng)};
  const auto r = ad::gradcheck([](const std::vector<ad::Var>& v) { return nn::linear(v[0], v[1], v[2]); }, in);
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(Linear, XavierNormalSpread) {
  core::Rng rng(3);
  Linear l(200, 100);
  l.init_xavier(rng, 0.1f);
  double s2 = 0;
  for (float v : l.weight.value().values()) s2 += double(v) * v;
  EXPECT_NEAR(std::sqrt(s2 / 20000.0), std::sqrt(2.0 / 300.0), 0.003);
  EXPECT_EQ(l.bias.value()[7], 0.1f);
}

TEST(EluMlp, ElementwiseGradientsAwayFromTheKink) {
  core::Rng rng(4);
  std::vector<core::Tensor> in{ad::uniform_tensor({6, 3}, rng)};
  for (float& v : in[0].values()) v += v > 0 ? 0.05f : -0.05f;  // keep |x| >= 0.05 (ELU kink at 0)
  const auto r = ad::gradcheck([](const std::vector<ad::Var>& v) { return nn::elu(v[0]); }, in);
  EXPECT_TRUE(r.ok) << r.message;
  const auto t = ad::gradcheck([](const std::vector<ad::Var>& v) { return nn::tanh(v[0]); }, in);
  EXPECT_TRUE(t.ok) << t.message;
}

TEST(EluMlp, ShapesAndBatchNormOverRows) {
  core::Rng rng(5);
  EluMLP m(6, 4, 3, 1e-5f, 0.1);
  m.init(rng);
  const ad::Var u(ad::uniform_tensor({2, 5, 6}, rng));
  const core::Tensor y = m.forward(u, true, 0.0f, rng).value();
  ASSERT_EQ(y.shape(), (core::Shape{2, 5, 3}));
  double mean0 = 0;  // BN over the 10 rows: each channel has mean ~0
  for (int r = 0; r < 10; ++r) mean0 += y[r * 3];
  EXPECT_NEAR(mean0 / 10, 0.0, 1e-5);
  EXPECT_EQ(m.bn.buffers.num_batches_tracked, 1);
}

// The fused Linear + ELU must give the composite chain's numbers bit for bit: values, BN
// running statistics and every gradient, with dropout active between the two layers.
TEST(EluMlp, FusedEqualsCompositeBitForBit) {
  core::Rng init(6), data(7);
  EluMLP fused(8, 16, 12, 1e-5f, 0.1), composite(8, 16, 12, 1e-5f, 0.1);
  fused.init(init);
  composite = fused;
  const core::Tensor u0 = ad::uniform_tensor({3, 20, 8}, data, -3.0f, 3.0f);
  const core::Tensor seed = ad::uniform_tensor({3, 20, 12}, data, -1.0f, 1.0f);
  auto run = [&](EluMLP& m, bool is_fused) {
    for (Linear* l : {&m.l0, &m.l3}) l->weight.zero_grad(), l->bias.zero_grad();
    ad::Var u(u0, true);
    core::Rng drop(8);
    const ad::Var y = m.forward(u, true, 0.3f, drop, is_fused);
    ad::tape().backward(y, seed);
    return std::vector<core::Tensor>{y.value(), u.grad(), m.l0.weight.grad(), m.l0.bias.grad(), m.l3.weight.grad(),
                                     m.l3.bias.grad(), m.bn.weight.grad(), m.bn.bias.grad(),
                                     m.bn.buffers.running_mean, m.bn.buffers.running_var};
  };
  // fresh parameter Vars for the composite copy (the copy shares the fused one's nodes)
  for (Linear* l : {&composite.l0, &composite.l3}) {
    l->weight = ad::Var(l->weight.value(), true);
    l->bias = ad::Var(l->bias.value(), true);
  }
  composite.bn.weight = ad::Var(composite.bn.weight.value(), true);
  composite.bn.bias = ad::Var(composite.bn.bias.value(), true);
  const std::vector<core::Tensor> a = run(fused, true), b = run(composite, false);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].shape(), b[k].shape()) << k;
    for (int64_t i = 0; i < a[k].numel(); ++i) ASSERT_EQ(a[k][i], b[k][i]) << "tensor " << k << " index " << i;
  }
}

}  // namespace
}  // namespace rc::nn

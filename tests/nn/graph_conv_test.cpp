// GraphConv (Eq. 1: att (h W) + bias) against plain loops in double, its gradients by finite
// differences, and the fused GraphConv+flatBN+tanh+dropout layer against the composition of
// the separate ops (values and every gradient bit-identical, with and without dropout).
#include "nn/graph_conv.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"
#include "core/thread_pool.hpp"
#include "nn/gc_block.hpp"

namespace rc::nn {
namespace {

TEST(GraphConv, MatchesPlainLoops) {
  core::Rng rng(11);
  const int B = 3, K = 7, A = 5, G = 4;
  const core::Tensor h = ad::uniform_tensor({B, K, A}, rng), w = ad::uniform_tensor({A, G}, rng),
                     att = ad::uniform_tensor({K, K}, rng), bias = ad::uniform_tensor({G}, rng);
  const core::Tensor out = graph_conv(ad::Var(h), ad::Var(w), ad::Var(att), ad::Var(bias)).value();
  for (int b = 0; b < B; ++b)
    for (int i = 0; i < K; ++i)
      for (int g = 0; g < G; ++g) {
        double s = bias[g];
        for (int j = 0; j < K; ++j)
          for (int a = 0; a < A; ++a) s += double(att[i * K + j]) * h[(b * K + j) * A + a] * w[a * G + g];
        EXPECT_NEAR(out[(b * K + i) * G + g], s, 1e-5) << b << " " << i << " " << g;
      }
}

TEST(GraphConv, GradientsMatchFiniteDifferences) {
  core::Rng rng(12);
  const std::vector<core::Tensor> in{ad::uniform_tensor({2, 5, 3}, rng), ad::uniform_tensor({3, 4}, rng),
                                     ad::uniform_tensor({5, 5}, rng), ad::uniform_tensor({4}, rng)};
  const auto r = ad::gradcheck(
      [](const std::vector<ad::Var>& v) { return graph_conv(v[0], v[1], v[2], v[3]); }, in);
  EXPECT_TRUE(r.ok) << r.message;
}

// Runs one layer + a weighted sum + backward; returns output and all gradients.
// Eval mode (training = false) uses running statistics set to non-trivial values.
std::vector<core::Tensor> run_layer(bool fused, float p_drop, const core::Tensor& h0, int threads,
                                    bool training = true) {
  const core::ScopedThreads scoped(threads);
  core::Rng init(21);
  GraphConv gc(4, 6, 5);
  gc.init_uniform(init);
  BatchNorm1d bn(5 * 6, 1e-5f, 0.1);
  bn.weight.mutable_value() = ad::uniform_tensor({30}, init, 0.5f, 1.5f);
  if (!training) {
    bn.buffers.running_mean = ad::uniform_tensor({30}, init, -0.5f, 0.5f);
    bn.buffers.running_var = ad::uniform_tensor({30}, init, 0.5f, 2.0f);
  }
  ad::Var h(h0, true);
  core::Rng drop(5);
  ad::Var y = gc_layer(h, gc, bn, training, p_drop, drop, fused ? LayerPath::Fused : LayerPath::Composite);
  ad::tape().backward(y, ad::uniform_tensor(y.shape(), init));  // d/d. of sum(y * w)
  return {y.value(), h.grad(), gc.weight.grad(), gc.att.grad(), gc.bias.grad(), bn.weight.grad(), bn.bias.grad(),
          bn.buffers.running_mean, bn.buffers.running_var};
}

TEST(GcLayer, FusedEqualsCompositeBitForBit) {
  core::Rng rng(13);
  const core::Tensor h0 = ad::uniform_tensor({6, 5, 4}, rng);
  for (float p : {0.0f, 0.3f}) {
    const auto a = run_layer(true, p, h0, 2), b = run_layer(false, p, h0, 2);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].values(), b[i].values()) << "tensor " << i << " p " << p;
      bool nonzero = false;
      for (float v : a[i].values()) nonzero = nonzero || v != 0.0f;
      EXPECT_TRUE(nonzero) << "tensor " << i << " is all zeros";
    }
  }
}

// Eval mode with a tape (the fused layer's backward recomputes xhat from the running statistics).
TEST(GcLayer, FusedEqualsCompositeBitForBitInEvalMode) {
  core::Rng rng(15);
  const core::Tensor h0 = ad::uniform_tensor({6, 5, 4}, rng);
  const auto a = run_layer(true, 0.3f, h0, 2, false), b = run_layer(false, 0.3f, h0, 2, false);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].values(), b[i].values()) << "tensor " << i;
    bool nonzero = false;
    for (float v : a[i].values()) nonzero = nonzero || v != 0.0f;
    EXPECT_TRUE(nonzero) << "tensor " << i << " is all zeros";
  }
}

TEST(GcLayer, SameNumbersForAnyThreadCount) {
  core::Rng rng(14);
  const core::Tensor h0 = ad::uniform_tensor({6, 5, 4}, rng);
  const auto a = run_layer(true, 0.0f, h0, 1), b = run_layer(true, 0.0f, h0, 3);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].values(), b[i].values()) << i;
}

TEST(GcLayer, GradientsMatchFiniteDifferences) {
  core::Rng rng(15);
  const std::vector<core::Tensor> in{ad::uniform_tensor({4, 3, 2}, rng), ad::uniform_tensor({2, 3}, rng),
                                     ad::uniform_tensor({3, 3}, rng)};
  const auto r = ad::gradcheck(
      [](const std::vector<ad::Var>& v) {
        GraphConv gc;
        gc.weight = v[1], gc.att = v[2], gc.bias = ad::Var(core::Tensor({3}, 0.1f), true);
        BatchNorm1d bn(9, 1e-5f, 0.1);
        core::Rng unused(0);
        return gc_layer(v[0], gc, bn, true, 0.0f, unused);
      },
      in);
  EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace rc::nn

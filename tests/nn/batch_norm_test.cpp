// BatchNorm1d over rows: known train/eval values, running-statistics update (unbiased
// variance, momentum 0.1), gradients by finite differences in both modes.
#include "nn/batch_norm.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"
#include "core/error.hpp"

namespace rc::nn {
namespace {

TEST(BatchNorm, TrainValuesAndRunningStats) {
  BatchNorm1d bn(2, 1e-5f, 0.1);
  bn.weight.mutable_value() = core::Tensor({2}, {2.0f, 1.0f});
  bn.bias.mutable_value() = core::Tensor({2}, {0.5f, 0.0f});
  // rows: channel 0 = [1, 3] (mean 2, biased var 1, unbiased 2), channel 1 = [4, 4] (var 0)
  const ad::Var x(core::Tensor({2, 2}, {1, 4, 3, 4}));
  const core::Tensor y = bn.forward(x, true).value();
  const double is = 1.0 / std::sqrt(1.0 + 1e-5);
  EXPECT_NEAR(y[0], -2 * is + 0.5, 1e-6);
  EXPECT_NEAR(y[2], 2 * is + 0.5, 1e-6);
  EXPECT_NEAR(y[1], 0.0, 1e-6);
  EXPECT_NEAR(bn.buffers.running_mean[0], 0.9 * 0 + 0.1 * 2, 1e-7);
  EXPECT_NEAR(bn.buffers.running_mean[1], 0.4, 1e-7);
  EXPECT_NEAR(bn.buffers.running_var[0], 0.9 * 1 + 0.1 * 2, 1e-7);  // unbiased batch variance
  EXPECT_NEAR(bn.buffers.running_var[1], 0.9, 1e-7);
  EXPECT_EQ(bn.buffers.num_batches_tracked, 1);
}

TEST(BatchNorm, EvalUsesRunningStatsAndDoesNotUpdate) {
  BatchNorm1d bn(1, 1e-5f, 0.1);
  bn.buffers.running_mean[0] = 1.0f;
  bn.buffers.running_var[0] = 4.0f;
  const core::Tensor y = bn.forward(ad::Var(core::Tensor({1, 1}, {5.0f})), false).value();
  EXPECT_NEAR(y[0], 4.0 / std::sqrt(4.0 + 1e-5), 1e-6);
  EXPECT_EQ(bn.buffers.num_batches_tracked, 0);
  EXPECT_EQ(bn.buffers.running_mean[0], 1.0f);
}

TEST(BatchNorm, ChannelsAreTheLastAxisOfEveryRow) {
  // [2, 3, 2] with 2 channels = 6 rows; with 6 channels = 2 rows (flatBN): different statistics
  core::Rng rng(5);
  const core::Tensor t = ad::uniform_tensor({2, 3, 2}, rng);
  BatchNorm1d a(2, 1e-5f, 0.1), b(6, 1e-5f, 0.1);
  a.forward(ad::Var(t), true);
  b.forward(ad::Var(t), true);
  double m0 = 0;
  for (int r = 0; r < 6; ++r) m0 += t[2 * r];
  EXPECT_NEAR(a.buffers.running_mean[0], 0.1 * m0 / 6, 1e-7);
  EXPECT_NEAR(b.buffers.running_mean[0], 0.1 * (t[0] + t[6]) / 2, 1e-7);
}

TEST(BatchNorm, GradientsTrainAndEval) {
  core::Rng rng(7);
  const std::vector<core::Tensor> in{ad::uniform_tensor({5, 4}, rng), ad::uniform_tensor({4}, rng, 0.5f, 1.5f),
                                     ad::uniform_tensor({4}, rng)};
  for (bool train : {true, false}) {
    BatchNormBuffers buf{core::Tensor({4}, 0.1f), core::Tensor({4}, 0.7f), 0};
    const auto r = ad::gradcheck(
        [&](const std::vector<ad::Var>& v) { return batch_norm(v[0], v[1], v[2], buf, 4, train, 1e-5f, 0.1); }, in);
    EXPECT_TRUE(r.ok) << (train ? "train: " : "eval: ") << r.message;
  }
}

TEST(BatchNorm, TrainNeedsTwoRowsAndMatchingChannels) {
  BatchNorm1d bn(3, 1e-5f, 0.1);
  EXPECT_THROW(bn.forward(ad::Var(core::Tensor({1, 3})), true), rc::Error);
  EXPECT_THROW(bn.forward(ad::Var(core::Tensor({2, 4})), true), rc::Error);
}

TEST(BatchNorm, DecimalOfFloatConstants) {
  EXPECT_EQ(decimal_of(0.1f), 0.1);
  EXPECT_EQ(decimal_of(1e-5f), 1e-5);
  EXPECT_EQ(decimal_of(0.9999f), 0.9999);
}

}  // namespace
}  // namespace rc::nn

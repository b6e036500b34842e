// Reductions: finite-difference checks for sum/mean/var (biased and unbiased, keepdim, every
// axis), known values, double accumulation, errors.
#include <gtest/gtest.h>

#include "autodiff/ops.hpp"
#include "core/error.hpp"
#include "gradcheck_util.hpp"

namespace rc::ad {
namespace {

using testing::expect_values;
using testing::grad_ok;
using testing::rand;

TEST(AutodiffReduce, Gradients) {
  const Tensor x = rand({3, 4, 5}, 1);
  for (int axis : {0, 1, 2, -1}) {
    for (bool keep : {false, true}) {
      SCOPED_TRACE("axis " + std::to_string(axis) + (keep ? " keepdim" : ""));
      EXPECT_TRUE(grad_ok([=](const std::vector<Var>& v) { return sum(v[0], axis, keep); }, {x}));
      EXPECT_TRUE(grad_ok([=](const std::vector<Var>& v) { return mean(v[0], axis, keep); }, {x}));
      EXPECT_TRUE(grad_ok([=](const std::vector<Var>& v) { return var(v[0], axis, true, keep); }, {x}));
      EXPECT_TRUE(grad_ok([=](const std::vector<Var>& v) { return var(v[0], axis, false, keep); }, {x}));
    }
  }
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return sum_all(v[0]); }, {x}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return mean_all(v[0]); }, {x}));
}

TEST(AutodiffReduce, KnownValues) {
  Var x(Tensor({2, 3}, {1, 2, 3, 4, 6, 8}));
  expect_values(sum(x, 0).value(), {5, 8, 11}, 0.0f);
  expect_values(sum(x, 1).value(), {6, 18}, 0.0f);
  EXPECT_EQ(sum(x, 1, true).shape(), (Shape{2, 1}));
  EXPECT_EQ(sum(x, 0, false).shape(), (Shape{3}));
  expect_values(mean(x, 1).value(), {2, 6}, 0.0f);
  expect_values(var(x, 1, true).value(), {1, 4}, 0.0f);           // (1+0+1)/2, (4+0+4)/2
  expect_values(var(x, 1, false).value(), {2.0f / 3.0f, 8.0f / 3.0f}, 1e-7f);
  EXPECT_EQ(sum_all(x).value().item(), 24.0f);
  EXPECT_EQ(sum_all(x).shape(), Shape{});
  EXPECT_EQ(mean_all(x).value().item(), 4.0f);
}

TEST(AutodiffReduce, AccumulatesInDouble) {
  // 1 + 2^24 ones: a float running sum would stop growing at 2^24.
  const int64_t n = (int64_t{1} << 24) + 8;
  Var x(Tensor({n}, 1.0f));
  EXPECT_EQ(sum_all(x).value().item(), static_cast<float>(n));
  EXPECT_EQ(sum(x, 0).value().item(), static_cast<float>(n));
  // Variance of a large offset plus small noise: two-pass in double is exact here.
  Var y(Tensor({4}, {1e4f + 1, 1e4f - 1, 1e4f + 1, 1e4f - 1}));
  EXPECT_EQ(var(y, 0, false).value().item(), 1.0f);
}

TEST(AutodiffReduce, Errors) {
  Var x(Tensor({2, 1}));
  EXPECT_THROW(sum(x, 2), rc::Error);
  EXPECT_THROW(var(x, 1, true), rc::Error);  // unbiased over one element
  EXPECT_NO_THROW(var(x, 1, false));
}

}  // namespace
}  // namespace rc::ad

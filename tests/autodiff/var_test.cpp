// Tape mechanics: reuse of a value, long chains, no-grad mode, zero_grad, accumulation over two
// backward calls, detach, error messages of the Var API.
#include "autodiff/var.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "gradcheck_util.hpp"
#include "test_ops.hpp"

namespace rc::ad {
namespace {

using namespace testing;  // the test-only ops (test_ops.hpp) and helpers

TEST(AutodiffVar, ValueUsedTwice) {
  // b = a + a; c = b * b = 4 a^2 -> dc/da = 8 a.
  Var a(Tensor({2}, {1.5f, -2.0f}), true);
  Var b = a + a;
  Var c = b * b;
  backward(sum_all(c));
  expect_values(a.grad(), {12.0f, -16.0f}, 0.0f);
  // b = a + a; c = b + b = 4 a -> 4.
  Var a2(Tensor({1}, {3.0f}), true);
  Var b2 = a2 + a2;
  backward(sum_all(b2 + b2));
  expect_values(a2.grad(), {4.0f}, 0.0f);
}

TEST(AutodiffVar, LongChainHasNoRecursion) {
  Var x(Tensor({1}, {1.0f}), true);
  Var y = x;
  const int n = 100000;
  for (int i = 0; i < n; ++i) y = add_scalar(y, 1e-5f);
  EXPECT_EQ(tape().size(), static_cast<size_t>(n));
  backward(sum_all(y));
  EXPECT_EQ(tape().size(), 0u);
  expect_values(x.grad(), {1.0f}, 0.0f);
  // A chain of products: d/dx prod of 1e5 factors (1 each) is still 1; exercises node release.
  Var z = x;
  for (int i = 0; i < n; ++i) z = mul_scalar(z, 1.0f);
  x.zero_grad();
  backward(sum_all(z));
  expect_values(x.grad(), {1.0f}, 0.0f);
}

TEST(AutodiffVar, NoGradRecordsNothing) {
  Var a(Tensor({3}, {1.0f, 2.0f, 3.0f}), true);
  tape().clear();
  {
    NoGradGuard guard;
    EXPECT_FALSE(grad_enabled());
    Var b = exp(a * a);
    EXPECT_FALSE(b.requires_grad());
    {
      NoGradGuard nested;
    }
    EXPECT_FALSE(grad_enabled());  // the nested guard restores "off", not "on"
  }
  EXPECT_TRUE(grad_enabled());
  EXPECT_EQ(tape().size(), 0u);
}

TEST(AutodiffVar, AccumulatesUntilZeroGrad) {
  Var w(Tensor({2}, {2.0f, 3.0f}), true);
  Var x(Tensor({2}, {5.0f, 7.0f}));
  backward(sum_all(w * x));
  expect_values(w.grad(), {5.0f, 7.0f}, 0.0f);
  backward(sum_all(w * x));
  expect_values(w.grad(), {10.0f, 14.0f}, 0.0f);
  EXPECT_FALSE(x.has_grad());  // a constant gets no gradient
  w.zero_grad();
  EXPECT_FALSE(w.has_grad());
  EXPECT_THROW(w.grad(), rc::Error);
  backward(sum_all(square(w)));
  expect_values(w.grad(), {4.0f, 6.0f}, 0.0f);
}

TEST(AutodiffVar, DetachStopsGradient) {
  Var a(Tensor({2}, {1.0f, 2.0f}), true);
  Var d = detach(a * a);
  EXPECT_FALSE(d.requires_grad());
  expect_values(d.value(), {1.0f, 4.0f}, 0.0f);
  // y = a * detach(a^2): dy/da = a^2 only (the detached factor is a constant).
  backward(sum_all(a * d));
  expect_values(a.grad(), {1.0f, 4.0f}, 0.0f);
}

TEST(AutodiffVar, UnusedBranchGetsNoGradient) {
  Var a(Tensor({2}, {1.0f, 2.0f}), true);
  Var used = mul_scalar(a, 3.0f);
  Var unused = exp(a);  // recorded, but no gradient reaches it
  backward(sum_all(used));
  expect_values(a.grad(), {3.0f, 3.0f}, 0.0f);
  EXPECT_FALSE(unused.has_grad());
}

TEST(AutodiffVar, BackwardWithSeed) {
  Var a(Tensor({2}, {1.0f, 2.0f}), true);
  Var y = square(a);
  tape().backward(y, Tensor({2}, {1.0f, -1.0f}));
  expect_values(a.grad(), {2.0f, -4.0f}, 0.0f);
}

TEST(AutodiffVar, Errors) {
  Var undefined;
  EXPECT_THROW(undefined.value(), rc::Error);
  Var a(Tensor({2}, {1.0f, 2.0f}), true);
  Var y = square(a);
  try {
    backward(y);
    FAIL() << "backward of a non-scalar root must throw";
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("[2]"), std::string::npos) << e.what();
  }
  tape().clear();
  Var c(Tensor({1}, {1.0f}));
  EXPECT_THROW(backward(sum_all(c)), rc::Error);  // nothing requires a gradient
  EXPECT_EQ(tape().size(), 0u);
}

TEST(AutodiffVar, LeafFlags) {
  Var a(Tensor({1}, {1.0f}));
  EXPECT_FALSE(a.requires_grad());
  a.set_requires_grad(true);
  EXPECT_TRUE(a.requires_grad());
  EXPECT_TRUE(needs_grad({&a}));
  Var undefined;
  EXPECT_FALSE(needs_grad({&undefined}));
  Var r = make_result(Tensor({1}, {2.0f}), true, "test");
  EXPECT_TRUE(r.requires_grad());
  EXPECT_STREQ(r.node()->op, "test");
  tape().clear();
}

}  // namespace
}  // namespace rc::ad

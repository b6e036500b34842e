// Elementwise ops: finite-difference checks for every broadcasting pattern and unary op (inputs
// kept away from kinks), known forward values, softmax stability, shape-error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "autodiff/ops.hpp"
#include "core/error.hpp"
#include "gradcheck_util.hpp"

namespace rc::ad {
namespace {

using testing::expect_same_function;
using testing::expect_values;
using testing::grad_ok;
using testing::rand;

using BinaryOp = Var (*)(const Var&, const Var&);

struct Pattern {
  Shape a, b;
};

// Same shape, bias-like suffix [.., C] + [C], scalar, leading ones, stretched middle and last
// axes, both sides stretched, and the mirrored cases.
const Pattern kPatterns[] = {
    {{3, 4}, {3, 4}},       {{2, 3, 4}, {4}},       {{4}, {2, 3, 4}},    {{2, 3}, {}},
    {{}, {2, 3}},           {{2, 3}, {1}},          {{2, 3, 4}, {1, 3, 4}}, {{2, 3, 4}, {2, 1, 4}},
    {{2, 3, 4}, {2, 3, 1}}, {{3, 1}, {1, 4}},       {{2, 1, 4}, {3, 1}},   {{1, 3, 4}, {2, 1, 1}},
};

void check_binary(BinaryOp op, const char* name, bool positive_b) {
  uint64_t seed = 10;
  for (const Pattern& p : kPatterns) {
    Tensor a = rand(p.a, seed++);
    Tensor b = positive_b ? rand(p.b, seed++, 0.5f, 2.0f) : rand(p.b, seed++);
    SCOPED_TRACE(std::string(name) + " " + core::shape_str(p.a) + " with " + core::shape_str(p.b));
    EXPECT_TRUE(grad_ok([op](const std::vector<Var>& v) { return op(v[0], v[1]); }, {a, b}));
  }
}

TEST(AutodiffElementwise, AddGradients) { check_binary(add, "add", false); }
TEST(AutodiffElementwise, SubGradients) { check_binary(sub, "sub", false); }
TEST(AutodiffElementwise, MulGradients) { check_binary(mul, "mul", false); }
TEST(AutodiffElementwise, DivGradients) { check_binary(div, "div", true); }

TEST(AutodiffElementwise, BroadcastForwardValues) {
  Var a(Tensor({2, 3}, {1, 2, 3, 4, 5, 6}));
  Var bias(Tensor({3}, {10, 20, 30}));
  expect_values((a + bias).value(), {11, 22, 33, 14, 25, 36}, 0.0f);
  Var col(Tensor({2, 1}, {100, 200}));
  expect_values((a + col).value(), {101, 102, 103, 204, 205, 206}, 0.0f);
  Var row(Tensor({1, 3}, {1, 2, 3}));
  Var outer = mul(col, row);
  EXPECT_EQ(outer.shape(), (Shape{2, 3}));
  expect_values(outer.value(), {100, 200, 300, 200, 400, 600}, 0.0f);
  expect_values(sub(Var(Tensor::scalar(1.0f)), a).value(), {0, -1, -2, -3, -4, -5}, 0.0f);
  // Bias gradient of a [.., C] + [C] add is the column sum.
  Var x(Tensor({2, 3}, {1, 2, 3, 4, 5, 6}), true);
  Var b(Tensor({3}, {0, 0, 0}), true);
  backward(sum_all(mul(x + b, Var(Tensor({2, 3}, {1, 2, 3, 4, 5, 6})))));
  expect_values(b.grad(), {5, 7, 9}, 0.0f);
}

TEST(AutodiffElementwise, BroadcastLargeMatchesSmallPath) {
  // Big enough to take the parallel path; compare with a hand loop.
  Tensor a = rand({64, 63, 17}, 1), b = rand({17}, 2);
  Var y = add(Var(a), Var(b));
  for (int64_t i = 0; i < a.numel(); ++i) ASSERT_EQ(y.value()[i], a[i] + b[i % 17]);
}

TEST(AutodiffElementwise, ShapeErrorNamesOpAndShapes) {
  Var a(Tensor({2, 3})), b(Tensor({4}));
  try {
    add(a, b);
    FAIL() << "expected a shape error";
  } catch (const rc::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("add"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[2, 3]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[4]"), std::string::npos) << msg;
  }
  EXPECT_THROW(mul(Var(Tensor({2, 3})), Var(Tensor({3, 2}))), rc::Error);
}

using UnaryFn = GradcheckFn;

TEST(AutodiffElementwise, UnaryGradients) {
  const Shape s{3, 5};
  struct Case {
    const char* name;
    UnaryFn f;
    Tensor x;
  };
  const Case cases[] = {
      {"add_scalar", [](const std::vector<Var>& v) { return add_scalar(v[0], 0.7f); }, rand(s, 1)},
      {"mul_scalar", [](const std::vector<Var>& v) { return mul_scalar(v[0], -1.3f); }, rand(s, 2)},
      {"neg", [](const std::vector<Var>& v) { return neg(v[0]); }, rand(s, 3)},
      {"exp", [](const std::vector<Var>& v) { return exp(v[0]); }, rand(s, 4)},
      {"log", [](const std::vector<Var>& v) { return log(v[0]); }, rand(s, 5, 0.5f, 2.0f)},
      {"tanh", [](const std::vector<Var>& v) { return tanh(v[0]); }, rand(s, 6, -2.0f, 2.0f)},
      {"sigmoid", [](const std::vector<Var>& v) { return sigmoid(v[0]); }, rand(s, 7, -3.0f, 3.0f)},
      // ELU has a kink in the second derivative at 0: keep |x| >= 0.1 (> step).
      {"elu", [](const std::vector<Var>& v) { return elu(v[0], 1.0f); },
       testing::rand_away_from_zero(s, 8, -2.0f, 2.0f, 0.1f)},
      {"elu_alpha", [](const std::vector<Var>& v) { return elu(v[0], 0.5f); },
       testing::rand_away_from_zero(s, 9, -2.0f, 2.0f, 0.1f)},
      {"square", [](const std::vector<Var>& v) { return square(v[0]); }, rand(s, 10)},
      {"sqrt", [](const std::vector<Var>& v) { return sqrt(v[0]); }, rand(s, 11, 0.5f, 2.0f)},
      {"softmax", [](const std::vector<Var>& v) { return softmax(v[0]); }, rand(s, 12, -2.0f, 2.0f)},
      {"log_softmax", [](const std::vector<Var>& v) { return log_softmax(v[0]); }, rand(s, 13, -2.0f, 2.0f)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(grad_ok(c.f, {c.x}));
  }
}

TEST(AutodiffElementwise, ClampGradientAwayFromBounds) {
  // Values strictly inside, below and above [-0.5, 0.5], none within the step of a bound.
  Tensor x({6}, {-0.9f, -0.3f, 0.0f, 0.2f, 0.8f, 1.5f});
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return clamp(v[0], -0.5f, 0.5f); }, {x}));
  // Exactly at the bounds the gradient is defined as 0.
  Var at(Tensor({2}, {-0.5f, 0.5f}), true);
  backward(sum_all(clamp(at, -0.5f, 0.5f)));
  expect_values(at.grad(), {0.0f, 0.0f}, 0.0f);
  EXPECT_THROW(clamp(at, 1.0f, 0.0f), rc::Error);
}

TEST(AutodiffElementwise, EluGradientAtZeroAndValues) {
  // At x = 0 the x <= 0 branch applies: derivative alpha exp(0) = alpha (torch's choice).
  Var x(Tensor({3}, {0.0f, -1.0f, 2.0f}), true);
  Var y = elu(x, 0.5f);
  expect_values(y.value(), {0.0f, 0.5f * (std::exp(-1.0f) - 1.0f), 2.0f}, 1e-7f);
  backward(sum_all(y));
  expect_values(x.grad(), {0.5f, 0.5f * std::exp(-1.0f), 1.0f}, 1e-7f);
}

TEST(AutodiffElementwise, SoftmaxKnownValuesAndStability) {
  Var x(Tensor({1, 2}, {0.0f, std::log(3.0f)}));
  expect_values(softmax(x).value(), {0.25f, 0.75f}, 1e-7f);
  expect_values(log_softmax(x).value(), {std::log(0.25f), std::log(0.75f)}, 1e-6f);
  // Huge logits must not overflow.
  Var big(Tensor({2, 2}, {1000.0f, 1000.0f + std::log(3.0f), -1000.0f, -1000.0f}));
  expect_values(softmax(big).value(), {0.25f, 0.75f, 0.5f, 0.5f}, 1e-4f);
  Tensor ls = log_softmax(big).value();
  for (int64_t i = 0; i < ls.numel(); ++i) EXPECT_TRUE(std::isfinite(ls[i]));
  EXPECT_NEAR(ls[2], std::log(0.5f), 1e-6f);
  EXPECT_THROW(softmax(Var(Tensor::scalar(1.0f))), rc::Error);
}

TEST(AutodiffElementwise, UnaryKnownValues) {
  Var x(Tensor({3}, {-1.0f, 0.0f, 2.0f}));
  expect_values(sigmoid(x).value(), {1.0f / (1.0f + std::exp(1.0f)), 0.5f, 1.0f / (1.0f + std::exp(-2.0f))}, 1e-7f);
  expect_values(tanh(x).value(), {std::tanh(-1.0f), 0.0f, std::tanh(2.0f)}, 0.0f);
  expect_values(clamp(x, -0.5f, 1.0f).value(), {-0.5f, 0.0f, 1.0f}, 0.0f);
  expect_values(sigmoid(Var(Tensor({2}, {-200.0f, 200.0f}))).value(), {0.0f, 1.0f}, 0.0f);
}

TEST(AutodiffElementwise, FusedSoftmaxMatchesComposite) {
  // Tolerance: float32 rounding of values and gradients of size ~1 through ~6 ops.
  const Tensor x = rand({4, 7}, 31, -3.0f, 3.0f);
  expect_same_function([](const std::vector<Var>& v) { return softmax(v[0]); },
                       [](const std::vector<Var>& v) {
                         Var e = exp(v[0]);
                         return div(e, sum(e, -1, true));
                       },
                       {x}, 1e-6f);
  expect_same_function([](const std::vector<Var>& v) { return log_softmax(v[0]); },
                       [](const std::vector<Var>& v) { return sub(v[0], log(sum(exp(v[0]), -1, true))); }, {x},
                       2e-6f);
}

}  // namespace
}  // namespace rc::ad

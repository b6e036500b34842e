// The checker itself must be able to fail: a wrong derivative, a vacuous all-zero gradient.
#include "support/gradcheck.hpp"

#include <gtest/gtest.h>

#include "gradcheck_util.hpp"
#include "test_ops.hpp"

namespace rc::ad {
namespace {

// y = x^2 with a deliberately wrong backward (dx = g x instead of 2 g x).
Var bad_square(const Var& x) {
  Tensor out(x.shape());
  for (int64_t i = 0; i < out.numel(); ++i) out[i] = x.value()[i] * x.value()[i];
  const bool rec = needs_grad({&x});
  Var res = make_result(std::move(out), rec, "bad_square");
  if (rec) {
    auto xn = x.node();
    record(res, [xn](const Node& o) {
      Tensor g(xn->value.shape());
      for (int64_t i = 0; i < g.numel(); ++i) g[i] = o.grad[i] * xn->value[i];
      xn->accumulate_grad(std::move(g));
    });
  }
  return res;
}

TEST(AutodiffGradcheck, DetectsWrongDerivative) {
  const Tensor x = testing::rand({4}, 1, 0.5f, 1.0f);
  const GradcheckResult r = gradcheck([](const std::vector<Var>& v) { return bad_square(v[0]); }, {x});
  EXPECT_FALSE(r.ok) << r.message;
  EXPECT_GT(r.worst_error, 0.3);
  EXPECT_GE(r.index, 0);
  EXPECT_NEAR(r.numeric, 2.0 * r.analytic, 1e-2 * std::fabs(r.numeric));
}

TEST(AutodiffGradcheck, RejectsAllZeroGradient) {
  // clamp far outside its range: gradient exactly 0 everywhere (and numerically 0 too).
  const Tensor x({3}, {5.0f, 6.0f, 7.0f});
  const GradcheckResult r = gradcheck([](const std::vector<Var>& v) { return testing::clamp(v[0], -1.0f, 1.0f); }, {x});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("all zeros"), std::string::npos) << r.message;
}

TEST(AutodiffGradcheck, AcceptsCorrectDerivativeAndReportsWorst) {
  const Tensor x = testing::rand({4}, 2);
  const GradcheckResult r = gradcheck([](const std::vector<Var>& v) { return testing::square(v[0]); }, {x});
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.worst_error, 1e-3);
  EXPECT_EQ(r.input, 0u);
}

}  // namespace
}  // namespace rc::ad

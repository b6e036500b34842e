// Shared helpers for the autodiff tests: a gradcheck assertion that prints the worst element,
// and seeded random inputs. RESCHUNK_GRADCHECK_VERBOSE=1 prints every check's worst element.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/gradcheck.hpp"

namespace rc::ad::testing {

inline ::testing::AssertionResult grad_ok(const GradcheckFn& f, const std::vector<Tensor>& inputs,
                                          const GradcheckOptions& options = {}) {
  const GradcheckResult r = gradcheck(f, inputs, options);
  if (std::getenv("RESCHUNK_GRADCHECK_VERBOSE")) std::fprintf(stderr, "%s\n", r.message.c_str());
  if (r.ok) return ::testing::AssertionSuccess() << r.message;
  return ::testing::AssertionFailure() << r.message;
}

// Uniform in [lo, hi), from a per-test seed.
inline Tensor rand(const Shape& shape, uint64_t seed, float lo = -1.0f, float hi = 1.0f) {
  core::Rng rng(seed);
  return uniform_tensor(shape, rng, lo, hi);
}

// Values in [lo, hi) with |x| >= gap (keeps inputs away from a kink at 0).
inline Tensor rand_away_from_zero(const Shape& shape, uint64_t seed, float lo, float hi, float gap) {
  Tensor t = rand(shape, seed, lo, hi);
  for (int64_t i = 0; i < t.numel(); ++i)
    if (t[i] > -gap && t[i] < gap) t[i] = t[i] < 0.0f ? -gap - 0.1f : gap + 0.1f;
  return t;
}

inline void expect_values(const Tensor& t, const std::vector<float>& expected, float tol) {
  ASSERT_EQ(t.numel(), static_cast<int64_t>(expected.size()));
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(t[static_cast<int64_t>(i)], expected[i], tol) << "at flat index " << i;
}
inline std::vector<float> values_of(const Tensor& t) { return std::vector<float>(t.values().begin(), t.values().end()); }

// Values and input gradients of two formulations of the same function must agree.
inline void expect_same_function(const GradcheckFn& fused, const GradcheckFn& composite, const std::vector<Tensor>& inputs,
                          float tol) {
  std::vector<std::vector<Tensor>> grads(2);
  std::vector<Tensor> values;
  const GradcheckFn* fns[2] = {&fused, &composite};
  for (int k = 0; k < 2; ++k) {
    std::vector<Var> leaves;
    for (const Tensor& t : inputs) leaves.emplace_back(t, true);
    Var y = (*fns[k])(leaves);
    tape().backward(y, rand(y.shape(), 77));  // gradients of sum(y * w)
    values.push_back(y.value());
    for (const Var& l : leaves) grads[static_cast<size_t>(k)].push_back(l.grad());
  }
  SCOPED_TRACE("value");
  expect_values(values[0], values_of(values[1]), tol);
  for (size_t i = 0; i < inputs.size(); ++i) {
    SCOPED_TRACE("gradient of input " + std::to_string(i));
    expect_values(grads[0][i], values_of(grads[1][i]), tol);
  }
}

}  // namespace rc::ad::testing

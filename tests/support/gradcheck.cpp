// Finite-difference gradient checker (see gradcheck.hpp).
//
// Tolerance reasoning. Values are float32 (unit roundoff u = 2^-24 ~ 6e-8). For one input element
// x_i the numeric derivative (L(x+h) - L(x-h)) / 2h has
//   * truncation error ~ h^2 |L'''| / 6: with h = 1e-2 and O(1) third derivatives, ~2e-5;
//   * rounding error ~ c u S_i / h, S_i = sum of |w_j f_j| over the outputs that x_i changes (the
//     other outputs are computed identically in both forwards and cancel exactly): for an
//     elementwise op (S_i ~ 1) ~1e-5, for a sum over ~50 elements of size 1 ~ 3e-4.
// Normalising by the input's largest analytic entry keeps tiny entries from dominating. A wrong
// derivative rule (a missing factor, a sign, a dropped broadcast term) gives errors of order 1,
// so the default 2e-3 separates the two cases by two orders of magnitude. L is summed in double.
#include "support/gradcheck.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"

namespace rc::ad {

namespace {

double weighted_sum(const Tensor& y, const Tensor& w) {
  double s = 0.0;
  for (int64_t j = 0; j < y.numel(); ++j) s += static_cast<double>(w[j]) * y[j];
  return s;
}

}  // namespace

Tensor uniform_tensor(const Shape& shape, core::Rng& rng, float lo, float hi) {
  Tensor t(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t[i] = lo + (hi - lo) * rng.uniform();
  return t;
}

GradcheckResult gradcheck(const GradcheckFn& f, const std::vector<Tensor>& inputs, const GradcheckOptions& options) {
  GradcheckResult result;
  // Forward once without recording to learn the output shape, then draw the weights.
  Tensor y0;
  {
    NoGradGuard guard;
    std::vector<Var> vars;
    for (const Tensor& t : inputs) vars.emplace_back(t, false);
    y0 = f(vars).value();
  }
  core::Rng rng(options.seed);
  Tensor w(y0.shape());
  for (int64_t j = 0; j < w.numel(); ++j) {
    const float mag = 0.5f + rng.uniform();
    w[j] = rng.uniform() < 0.5f ? -mag : mag;
  }

  // Analytic gradients of L = sum(f(x) * w): backward seeded with w.
  std::vector<Var> leaves;
  for (const Tensor& t : inputs) leaves.emplace_back(t, true);
  Var y = f(leaves);
  if (!y.requires_grad()) {
    result.message = "gradcheck: the function's output does not depend on any input on the tape";
    return result;
  }
  if (y.shape() != w.shape()) {
    result.message = "gradcheck: output shape changed between calls";
    return result;
  }
  tape().backward(y, w);

  result.ok = true;
  std::vector<Var> probe;
  for (const Tensor& t : inputs) probe.emplace_back(t, false);
  NoGradGuard guard;
  for (size_t k = 0; k < inputs.size(); ++k) {
    const Tensor analytic = leaves[k].has_grad() ? leaves[k].grad() : Tensor(inputs[k].shape(), 0.0f);
    double scale = 1e-3;
    for (int64_t i = 0; i < analytic.numel(); ++i) scale = std::max(scale, std::fabs(static_cast<double>(analytic[i])));
    const bool all_zero = std::all_of(analytic.values().begin(), analytic.values().end(), [](float v) { return v == 0.0f; });
    if (options.require_nonzero && all_zero && analytic.numel() > 0) {
      result.ok = false;
      result.input = k;
      std::ostringstream msg;
      msg << "gradcheck: analytic gradient of input " << k << " " << core::shape_str(inputs[k].shape())
          << " is all zeros (the check would pass vacuously)";
      result.message = msg.str();
      return result;
    }
    Tensor& x = probe[k].mutable_value();
    for (int64_t i = 0; i < x.numel(); ++i) {
      const float orig = x[i];
      const double h = options.step * std::max(1.0, std::fabs(static_cast<double>(orig)));
      const float xp = static_cast<float>(orig + h), xm = static_cast<float>(orig - h);
      x[i] = xp;
      const double lp = weighted_sum(f(probe).value(), w);
      x[i] = xm;
      const double lm = weighted_sum(f(probe).value(), w);
      x[i] = orig;
      const double numeric = (lp - lm) / (static_cast<double>(xp) - static_cast<double>(xm));
      const double a = analytic[i];
      const double err = std::fabs(a - numeric) / std::max({std::fabs(a), std::fabs(numeric), scale});
      const double e = std::isnan(err) ? std::numeric_limits<double>::infinity() : err;
      if (result.index < 0 || e > result.worst_error) {
        result.worst_error = e;
        result.input = k;
        result.index = i;
        result.analytic = a;
        result.numeric = numeric;
      }
    }
  }
  result.ok = result.worst_error <= options.tolerance;
  std::ostringstream msg;
  msg << "gradcheck " << (result.ok ? "ok" : "FAILED") << ": worst normalised error " << result.worst_error
      << " (tolerance " << options.tolerance << ") at input " << result.input << " "
      << core::shape_str(inputs.empty() ? Shape{} : inputs[result.input].shape()) << " index " << result.index
      << ": analytic " << result.analytic << ", numeric " << result.numeric;
  result.message = msg.str();
  return result;
}

}  // namespace rc::ad

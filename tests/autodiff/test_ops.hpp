// Test-only ops for exercising the tape itself (reuse, long chains, seeds, the gradient
// checker): tiny same-shape ops recorded with ad::record, each with its derivative next to it.
// The model's ops live in src/nn and src/model over src/kernels; none of these is used there.
#pragma once

#include <cmath>
#include <memory>

#include "autodiff/var.hpp"

namespace rc::ad::testing {

// y = f(x) elementwise with dy/dx = df(x, y).
template <class F, class DF>
Var unary(const Var& x, F f, DF df, const char* name) {
  Tensor y(x.shape());
  for (int64_t i = 0; i < y.numel(); ++i) y[i] = f(x.value()[i]);
  const bool rec = needs_grad({&x});
  Var out = make_result(std::move(y), rec, name);
  if (rec)
    record(out, [xn = x.node(), df](const Node& o) {
      Tensor g(o.value.shape());
      for (int64_t i = 0; i < g.numel(); ++i) g[i] = o.grad[i] * df(xn->value[i], o.value[i]);
      give_grad(xn, std::move(g));
    });
  return out;
}

inline Var square(const Var& x) {
  return unary(x, [](float v) { return v * v; }, [](float v, float) { return 2.0f * v; }, "test::square");
}
inline Var exp(const Var& x) {
  return unary(x, [](float v) { return std::exp(v); }, [](float, float y) { return y; }, "test::exp");
}
inline Var add_scalar(const Var& x, float s) {
  return unary(x, [s](float v) { return v + s; }, [](float, float) { return 1.0f; }, "test::add_scalar");
}
inline Var mul_scalar(const Var& x, float s) {
  return unary(x, [s](float v) { return v * s; }, [s](float, float) { return s; }, "test::mul_scalar");
}
// gradient 1 strictly inside (lo, hi), else 0
inline Var clamp(const Var& x, float lo, float hi) {
  return unary(
      x, [lo, hi](float v) { return v < lo ? lo : (v > hi ? hi : v); },
      [lo, hi](float v, float) { return v > lo && v < hi ? 1.0f : 0.0f; }, "test::clamp");
}
inline Var detach(const Var& x) { return Var(x.value(), false); }

// a * b, same shapes.
inline Var mul(const Var& a, const Var& b) {
  Tensor y(a.shape());
  for (int64_t i = 0; i < y.numel(); ++i) y[i] = a.value()[i] * b.value()[i];
  const bool rec = needs_grad({&a, &b});
  Var out = make_result(std::move(y), rec, "test::mul");
  if (rec)
    record(out, [an = a.node(), bn = b.node()](const Node& o) {
      Tensor ga(o.value.shape()), gb(o.value.shape());
      for (int64_t i = 0; i < ga.numel(); ++i) {
        ga[i] = o.grad[i] * bn->value[i];
        gb[i] = o.grad[i] * an->value[i];
      }
      give_grad(an, std::move(ga));
      give_grad(bn, std::move(gb));
    });
  return out;
}

// a + b, same shapes.
inline Var add(const Var& a, const Var& b) {
  Tensor y(a.shape());
  for (int64_t i = 0; i < y.numel(); ++i) y[i] = a.value()[i] + b.value()[i];
  const bool rec = needs_grad({&a, &b});
  Var out = make_result(std::move(y), rec, "test::add");
  if (rec)
    record(out, [an = a.node(), bn = b.node()](const Node& o) {
      if (wants_grad(an)) an->accumulate_grad(o.grad);
      if (wants_grad(bn)) bn->accumulate_grad(o.grad);
    });
  return out;
}

// Sum of all elements -> scalar.
inline Var sum_all(const Var& x) {
  double s = 0.0;
  for (int64_t i = 0; i < x.numel(); ++i) s += x.value()[i];
  const bool rec = needs_grad({&x});
  Var out = make_result(Tensor::scalar(float(s)), rec, "test::sum_all");
  if (rec)
    record(out, [xn = x.node()](const Node& o) { give_grad(xn, Tensor(xn->value.shape(), o.grad[0])); });
  return out;
}

inline Var operator+(const Var& a, const Var& b) { return add(a, b); }
inline Var operator*(const Var& a, const Var& b) { return mul(a, b); }

}  // namespace rc::ad::testing

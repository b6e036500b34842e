// Elementwise ops with numpy/torch broadcasting, the unary activations and softmax.
//
// Binary ops: the output is iterated row by row (row = last output axis); each operand maps a row
// to (offset, stride) -- stride 1 for a full-size or trailing-suffix operand (the [.., C] + [C]
// bias case), 0 for a stretched last axis. Gradients of a broadcast operand are summed back over
// the stretched axes in double. softmax/log_softmax act on the last axis, max-shifted for
// stability. Derivative rules are written next to each forward (docs/autodiff.md lists them).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "autodiff/op_util.hpp"
#include "autodiff/ops.hpp"

namespace rc::ad {

using detail::NodePtr;
using detail::parallel_range;
using detail::record;

namespace {

// ---- broadcasting ----------------------------------------------------------------------------

// How one operand of a binary op is addressed while iterating the output.
struct Side {
  enum Kind { kFull, kSuffix, kScalar, kGeneral } kind = kFull;
  int64_t numel = 0;
  std::vector<int64_t> strides;  // kGeneral: element stride per output axis (0 = stretched)
};

struct Plan {
  Shape out;
  int64_t n = 0;        // output element count
  int64_t row_len = 1;  // length of the last output axis (1 for a scalar output)
  Side a, b;
};

Shape strip_leading_ones(const Shape& s) {
  size_t i = 0;
  while (i < s.size() && s[i] == 1) ++i;
  return Shape(s.begin() + static_cast<std::ptrdiff_t>(i), s.end());
}

bool is_suffix(const Shape& small, const Shape& big) {
  if (small.size() > big.size()) return false;
  return std::equal(small.begin(), small.end(), big.end() - static_cast<std::ptrdiff_t>(small.size()));
}

Side make_side(const Shape& s, const Shape& out) {
  Side side;
  side.numel = core::shape_numel(s);
  if (s == out) {
    side.kind = Side::kFull;
  } else if (side.numel == 1) {
    side.kind = Side::kScalar;
  } else if (is_suffix(strip_leading_ones(s), out)) {
    side.kind = Side::kSuffix;
  } else {
    side.kind = Side::kGeneral;
    const size_t nd = out.size();
    side.strides.assign(nd, 0);
    int64_t stride = 1;
    for (size_t k = 0; k < s.size(); ++k) {
      const size_t src_axis = s.size() - 1 - k;
      const size_t out_axis = nd - 1 - k;
      if (s[src_axis] != 1) side.strides[out_axis] = stride;
      stride *= s[src_axis];
    }
  }
  return side;
}

Plan plan_broadcast(const Shape& a, const Shape& b, const char* op) {
  Plan p;
  const size_t nd = std::max(a.size(), b.size());
  p.out.assign(nd, 1);
  for (size_t k = 0; k < nd; ++k) {
    const int64_t da = k < a.size() ? a[a.size() - 1 - k] : 1;
    const int64_t db = k < b.size() ? b[b.size() - 1 - k] : 1;
    if (da != db && da != 1 && db != 1)
      detail::shape_fail(op, a, b, "cannot broadcast: trailing dims must match or be 1");
    p.out[nd - 1 - k] = (da == 1) ? db : da;
  }
  p.n = core::shape_numel(p.out);
  p.row_len = nd == 0 ? 1 : p.out.back();
  p.a = make_side(a, p.out);
  p.b = make_side(b, p.out);
  return p;
}

// (offset of the row's first element, stride along the row) of `side` for output row r.
struct RowAddr {
  int64_t offset, stride;
};

RowAddr row_addr(const Side& side, const Plan& p, int64_t r) {
  switch (side.kind) {
    case Side::kFull: return {r * p.row_len, 1};
    case Side::kScalar: return {0, 0};
    case Side::kSuffix: return {(r * p.row_len) % side.numel, 1};
    case Side::kGeneral: break;
  }
  int64_t offset = 0, rem = r;
  for (size_t axis = p.out.size() - 1; axis-- > 0;) {
    const int64_t idx = rem % p.out[axis];
    rem /= p.out[axis];
    offset += idx * side.strides[axis];
  }
  return {offset, side.strides.back()};
}

// out[i] = f(x[ix(i)], y[iy(i)]) for the output of plan p.
template <class F>
void broadcast_map(const Plan& p, const Side& sx, const float* x, const Side& sy, const float* y,
                   float* out, F f) {
  const int64_t rows = p.row_len == 0 ? 0 : p.n / p.row_len;
  const int64_t len = p.row_len;
  const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(len, 1));
  parallel_range(rows, grain, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      const RowAddr ax = row_addr(sx, p, r), ay = row_addr(sy, p, r);
      const float* px = x + ax.offset;
      const float* py = y + ay.offset;
      float* po = out + r * len;
      if (ax.stride == 1 && ay.stride == 1) {
        for (int64_t j = 0; j < len; ++j) po[j] = f(px[j], py[j]);
      } else if (ax.stride == 1 && ay.stride == 0) {
        const float vy = py[0];
        for (int64_t j = 0; j < len; ++j) po[j] = f(px[j], vy);
      } else if (ax.stride == 0 && ay.stride == 1) {
        const float vx = px[0];
        for (int64_t j = 0; j < len; ++j) po[j] = f(vx, py[j]);
      } else {
        for (int64_t j = 0; j < len; ++j) po[j] = f(px[j * ax.stride], py[j * ay.stride]);
      }
    }
  });
}

const Side kFullSide{};  // an output-shaped operand (gradients, the forward result)

// Sums an output-shaped tensor back onto the operand described by `side` (shape `target`).
// Every target element is one double sum in output order, so the result is thread-independent.
Tensor reduce_to(Tensor full, const Side& side, const Plan& p, const Shape& target) {
  if (side.kind == Side::kFull) return full;
  Tensor out(target, 0.0f);
  const float* g = full.data();
  if (side.kind == Side::kScalar) {
    double acc = 0.0;
    for (int64_t i = 0; i < p.n; ++i) acc += g[i];
    out[0] = static_cast<float>(acc);
  } else if (side.kind == Side::kSuffix) {
    const int64_t cols = side.numel, rows = p.n / cols;
    float* o = out.data();
    const int64_t grain = std::max<int64_t>(16, detail::kParallelGrain / std::max<int64_t>(rows, 1));
    parallel_range(cols, grain, [&](int64_t c0, int64_t c1) {
      std::vector<double> acc(static_cast<size_t>(c1 - c0), 0.0);
      for (int64_t r = 0; r < rows; ++r) {
        const float* gr = g + r * cols;
        for (int64_t c = c0; c < c1; ++c) acc[static_cast<size_t>(c - c0)] += gr[c];
      }
      for (int64_t c = c0; c < c1; ++c) o[c] = static_cast<float>(acc[static_cast<size_t>(c - c0)]);
    });
  } else {
    std::vector<double> acc(static_cast<size_t>(side.numel), 0.0);
    const int64_t len = p.row_len, rows = len == 0 ? 0 : p.n / len;
    for (int64_t r = 0; r < rows; ++r) {
      const RowAddr a = row_addr(side, p, r);
      for (int64_t j = 0; j < len; ++j) acc[static_cast<size_t>(a.offset + j * a.stride)] += g[r * len + j];
    }
    for (int64_t i = 0; i < side.numel; ++i) out[i] = static_cast<float>(acc[static_cast<size_t>(i)]);
  }
  return out;
}

// Output-shaped tensor t[i] = f(g[i], v[iv(i)]) where v is an operand addressed by `side`.
template <class F>
Tensor map_with(const Plan& p, const Tensor& g, const Side& side, const Tensor& v, F f) {
  Tensor t(p.out);
  broadcast_map(p, kFullSide, g.data(), side, v.data(), t.data(), f);
  return t;
}

// Common skeleton of the four binary ops. grad_a / grad_b build the output-shaped gradient
// contributions (before reduction) from (plan, g, a, b, out).
template <class F, class GA, class GB>
Var binary(const Var& a, const Var& b, const char* op, F f, GA grad_a, GB grad_b) {
  Plan p = plan_broadcast(a.shape(), b.shape(), op);
  Tensor out(p.out);
  broadcast_map(p, p.a, a.value().data(), p.b, b.value().data(), out.data(), f);
  const bool rec = needs_grad({&a, &b});
  Var res = make_result(std::move(out), rec, op);
  if (rec) {
    NodePtr an = a.node(), bn = b.node();
    const bool ga = a.requires_grad(), gb = b.requires_grad();
    record(res, [p = std::move(p), an, bn, ga, gb, grad_a, grad_b](const Node& o) {
      if (ga) an->accumulate_grad(reduce_to(grad_a(p, o, *an, *bn), p.a, p, an->value.shape()));
      if (gb) bn->accumulate_grad(reduce_to(grad_b(p, o, *an, *bn), p.b, p, bn->value.shape()));
    });
  }
  return res;
}

// Common skeleton of the unary ops: y = f(x); dx = df(x, y, g) elementwise.
template <class F, class DF>
Var unary(const Var& a, const char* op, F f, DF df) {
  const Tensor& x = a.value();
  Tensor out(x.shape());
  const float* px = x.data();
  float* py = out.data();
  parallel_range(x.numel(), detail::kParallelGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) py[i] = f(px[i]);
  });
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, op);
  if (rec) {
    NodePtr an = a.node();
    record(res, [an, df](const Node& o) {
      Tensor gx(an->value.shape());
      const float* xv = an->value.data();
      const float* yv = o.value.data();
      const float* g = o.grad.data();
      float* d = gx.data();
      parallel_range(gx.numel(), detail::kParallelGrain, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) d[i] = df(xv[i], yv[i], g[i]);
      });
      an->accumulate_grad(std::move(gx));
    });
  }
  return res;
}

}  // namespace

// ---- binary ----------------------------------------------------------------------------------

// y = a + b;  da = g, db = g (each summed over its broadcast axes)
Var add(const Var& a, const Var& b) {
  auto pass = [](const Plan&, const Node& o, const Node&, const Node&) { return o.grad; };
  return binary(a, b, "add", [](float x, float y) { return x + y; }, pass, pass);
}

// y = a - b;  da = g, db = -g
Var sub(const Var& a, const Var& b) {
  return binary(
      a, b, "sub", [](float x, float y) { return x - y; },
      [](const Plan&, const Node& o, const Node&, const Node&) { return o.grad; },
      [](const Plan& p, const Node& o, const Node&, const Node&) {
        Tensor t(p.out);
        for (int64_t i = 0; i < p.n; ++i) t[i] = -o.grad[i];
        return t;
      });
}

// y = a * b;  da = g b, db = g a
Var mul(const Var& a, const Var& b) {
  return binary(
      a, b, "mul", [](float x, float y) { return x * y; },
      [](const Plan& p, const Node& o, const Node&, const Node& bn) {
        return map_with(p, o.grad, p.b, bn.value, [](float g, float v) { return g * v; });
      },
      [](const Plan& p, const Node& o, const Node& an, const Node&) {
        return map_with(p, o.grad, p.a, an.value, [](float g, float v) { return g * v; });
      });
}

// y = a / b;  da = g / b, db = -g a / b^2 = -(g / b) y
Var div(const Var& a, const Var& b) {
  return binary(
      a, b, "div", [](float x, float y) { return x / y; },
      [](const Plan& p, const Node& o, const Node&, const Node& bn) {
        return map_with(p, o.grad, p.b, bn.value, [](float g, float v) { return g / v; });
      },
      [](const Plan& p, const Node& o, const Node&, const Node& bn) {
        Tensor t = map_with(p, o.grad, p.b, bn.value, [](float g, float v) { return g / v; });
        for (int64_t i = 0; i < p.n; ++i) t[i] = -t[i] * o.value[i];
        return t;
      });
}

// ---- unary -----------------------------------------------------------------------------------

// y = a + s;  da = g
Var add_scalar(const Var& a, float s) {
  return unary(a, "add_scalar", [s](float x) { return x + s; }, [](float, float, float g) { return g; });
}

// y = s a;  da = s g
Var mul_scalar(const Var& a, float s) {
  return unary(a, "mul_scalar", [s](float x) { return x * s; }, [s](float, float, float g) { return s * g; });
}

// y = -a;  da = -g
Var neg(const Var& a) {
  return unary(a, "neg", [](float x) { return -x; }, [](float, float, float g) { return -g; });
}

// y = exp(a);  da = g y
Var exp(const Var& a) {
  return unary(a, "exp", [](float x) { return std::exp(x); }, [](float, float y, float g) { return g * y; });
}

// y = log(a);  da = g / a
Var log(const Var& a) {
  return unary(a, "log", [](float x) { return std::log(x); }, [](float x, float, float g) { return g / x; });
}

// y = tanh(a);  da = g (1 - y^2)
Var tanh(const Var& a) {
  return unary(a, "tanh", [](float x) { return std::tanh(x); },
               [](float, float y, float g) { return g * (1.0f - y * y); });
}

// y = 1 / (1 + exp(-a));  da = g y (1 - y)
Var sigmoid(const Var& a) {
  return unary(
      a, "sigmoid",
      [](float x) {
        // Split by sign so exp never overflows.
        if (x >= 0.0f) return 1.0f / (1.0f + std::exp(-x));
        const float e = std::exp(x);
        return e / (1.0f + e);
      },
      [](float, float y, float g) { return g * y * (1.0f - y); });
}

// y = a > 0 ? a : alpha (exp(a) - 1);  da = g if a > 0 else g (y + alpha) (= g alpha exp(a))
Var elu(const Var& a, float alpha) {
  return unary(
      a, "elu", [alpha](float x) { return x > 0.0f ? x : alpha * std::expm1(x); },
      [alpha](float x, float y, float g) { return x > 0.0f ? g : g * (y + alpha); });
}

// y = a^2;  da = 2 a g
Var square(const Var& a) {
  return unary(a, "square", [](float x) { return x * x; }, [](float x, float, float g) { return 2.0f * x * g; });
}

// y = sqrt(a);  da = g / (2 y)
Var sqrt(const Var& a) {
  return unary(a, "sqrt", [](float x) { return std::sqrt(x); },
               [](float, float y, float g) { return g / (2.0f * y); });
}

// y = min(max(a, lo), hi);  da = g strictly inside (lo, hi), 0 outside and at the bounds
Var clamp(const Var& a, float lo, float hi) {
  if (!(lo <= hi)) detail::arg_fail("clamp", "needs lo <= hi, got lo " + std::to_string(lo) + ", hi " + std::to_string(hi));
  return unary(
      a, "clamp", [lo, hi](float x) { return std::min(std::max(x, lo), hi); },
      [lo, hi](float x, float, float g) { return (x > lo && x < hi) ? g : 0.0f; });
}

// Same value, cut from the graph: nothing is recorded.
Var detach(const Var& a) { return make_result(a.value(), false, "detach"); }

// ---- softmax over the last axis -----------------------------------------------------------------

namespace {

// Calls body(row_in, row_out, len) for every row of the last axis.
template <class Body>
void for_rows(const Tensor& x, Tensor& y, const char* op, Body body) {
  if (x.ndim() == 0) detail::arg_fail(op, "needs at least one axis, got a scalar");
  const int64_t len = x.dim(-1);
  const int64_t rows = len == 0 ? 0 : x.numel() / len;
  const float* px = x.data();
  float* py = y.data();
  const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(len, 1));
  parallel_range(rows, grain, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) body(px + r * len, py + r * len, len);
  });
}

}  // namespace

// y = exp(a - max) / sum exp(a - max);  da = y (g - sum(g y))   (row-wise)
Var softmax(const Var& a) {
  Tensor out(a.shape());
  for_rows(a.value(), out, "softmax", [](const float* x, float* y, int64_t len) {
    float mx = -std::numeric_limits<float>::infinity();
    for (int64_t j = 0; j < len; ++j) mx = std::max(mx, x[j]);
    double s = 0.0;
    for (int64_t j = 0; j < len; ++j) {
      y[j] = std::exp(x[j] - mx);
      s += y[j];
    }
    const float inv = static_cast<float>(1.0 / s);
    for (int64_t j = 0; j < len; ++j) y[j] *= inv;
  });
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "softmax");
  if (rec) {
    NodePtr an = a.node();
    record(res, [an](const Node& o) {
      Tensor gx(o.value.shape());
      const int64_t len = o.value.dim(-1);
      const int64_t rows = len == 0 ? 0 : o.value.numel() / len;
      const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(len, 1));
      parallel_range(rows, grain, [&](int64_t r0, int64_t r1) {
        for (int64_t r = r0; r < r1; ++r) {
          const float* y = o.value.data() + r * len;
          const float* g = o.grad.data() + r * len;
          float* d = gx.data() + r * len;
          double dot = 0.0;
          for (int64_t j = 0; j < len; ++j) dot += static_cast<double>(g[j]) * y[j];
          const float fd = static_cast<float>(dot);
          for (int64_t j = 0; j < len; ++j) d[j] = y[j] * (g[j] - fd);
        }
      });
      an->accumulate_grad(std::move(gx));
    });
  }
  return res;
}

// y = a - max - log sum exp(a - max);  da = g - exp(y) sum(g)   (row-wise)
Var log_softmax(const Var& a) {
  Tensor out(a.shape());
  for_rows(a.value(), out, "log_softmax", [](const float* x, float* y, int64_t len) {
    float mx = -std::numeric_limits<float>::infinity();
    for (int64_t j = 0; j < len; ++j) mx = std::max(mx, x[j]);
    double s = 0.0;
    for (int64_t j = 0; j < len; ++j) s += std::exp(static_cast<double>(x[j] - mx));
    const float lse = static_cast<float>(std::log(s));
    for (int64_t j = 0; j < len; ++j) y[j] = (x[j] - mx) - lse;
  });
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "log_softmax");
  if (rec) {
    NodePtr an = a.node();
    record(res, [an](const Node& o) {
      Tensor gx(o.value.shape());
      const int64_t len = o.value.dim(-1);
      const int64_t rows = len == 0 ? 0 : o.value.numel() / len;
      const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(len, 1));
      parallel_range(rows, grain, [&](int64_t r0, int64_t r1) {
        for (int64_t r = r0; r < r1; ++r) {
          const float* y = o.value.data() + r * len;
          const float* g = o.grad.data() + r * len;
          float* d = gx.data() + r * len;
          double gs = 0.0;
          for (int64_t j = 0; j < len; ++j) gs += g[j];
          const float fgs = static_cast<float>(gs);
          for (int64_t j = 0; j < len; ++j) d[j] = g[j] - std::exp(y[j]) * fgs;
        }
      });
      an->accumulate_grad(std::move(gx));
    });
  }
  return res;
}

}  // namespace rc::ad

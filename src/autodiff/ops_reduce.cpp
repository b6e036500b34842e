// Reductions over one axis (sum, mean, variance) and over everything (sum_all, mean_all).
//
// The input is viewed as [outer, n, inner] around the reduced axis. Every output element is one
// double accumulation over n in index order, rounded once to float, so results do not depend on
// blocking or on the thread count. The variance is two-pass (mean first), not the naive
// E[x^2] - E[x]^2 that cancels catastrophically.
#include <algorithm>
#include <string>
#include <vector>

#include "autodiff/op_util.hpp"
#include "autodiff/ops.hpp"

namespace rc::ad {

using detail::NodePtr;
using detail::parallel_range;
using detail::record;

namespace {

struct AxisView {
  int axis = 0;
  int64_t outer = 1, n = 1, inner = 1;
  Shape out_shape;
};

AxisView axis_view(const Shape& s, int axis, bool keepdim, const char* op) {
  AxisView v;
  v.axis = core::normalize_axis(axis, static_cast<int>(s.size()), op);
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    const int64_t d = s[static_cast<size_t>(i)];
    if (i < v.axis) v.outer *= d;
    else if (i == v.axis) v.n = d;
    else v.inner *= d;
    if (i != v.axis) v.out_shape.push_back(d);
    else if (keepdim) v.out_shape.push_back(1);
  }
  return v;
}

// out[o, i] = scale * sum_j x[o, j, i], accumulated in double.
void reduce_sum(const float* x, const AxisView& v, double scale, float* out) {
  const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(v.n * v.inner, 1));
  parallel_range(v.outer, grain, [&](int64_t o0, int64_t o1) {
    std::vector<double> acc(static_cast<size_t>(v.inner));
    for (int64_t o = o0; o < o1; ++o) {
      std::fill(acc.begin(), acc.end(), 0.0);
      const float* xo = x + o * v.n * v.inner;
      for (int64_t j = 0; j < v.n; ++j)
        for (int64_t i = 0; i < v.inner; ++i) acc[static_cast<size_t>(i)] += xo[j * v.inner + i];
      for (int64_t i = 0; i < v.inner; ++i) out[o * v.inner + i] = static_cast<float>(acc[static_cast<size_t>(i)] * scale);
    }
  });
}

// dx[o, j, i] = scale * g[o, i]  (the gradient of a (scaled) sum is a broadcast)
Tensor broadcast_back(const Tensor& g, const AxisView& v, const Shape& in_shape, float scale) {
  Tensor dx(in_shape);
  const float* pg = g.data();
  float* pd = dx.data();
  const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(v.n * v.inner, 1));
  parallel_range(v.outer, grain, [&](int64_t o0, int64_t o1) {
    for (int64_t o = o0; o < o1; ++o)
      for (int64_t j = 0; j < v.n; ++j)
        for (int64_t i = 0; i < v.inner; ++i) pd[(o * v.n + j) * v.inner + i] = scale * pg[o * v.inner + i];
  });
  return dx;
}

Var scaled_sum(const Var& a, int axis, bool keepdim, bool average, const char* op) {
  AxisView v = axis_view(a.shape(), axis, keepdim, op);
  if (average && v.n == 0) detail::arg_fail(op, "cannot average over an empty axis of " + core::shape_str(a.shape()));
  const double scale = average ? 1.0 / static_cast<double>(v.n) : 1.0;
  Tensor out(v.out_shape);
  reduce_sum(a.value().data(), v, scale, out.data());
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, op);
  if (rec) {
    NodePtr an = a.node();
    record(res, [an, v, scale](const Node& o) {
      an->accumulate_grad(broadcast_back(o.grad, v, an->value.shape(), static_cast<float>(scale)));
    });
  }
  return res;
}

}  // namespace

// y = sum_j a_j;  da_j = g
Var sum(const Var& a, int axis, bool keepdim) { return scaled_sum(a, axis, keepdim, false, "sum"); }

// y = sum_j a_j / n;  da_j = g / n
Var mean(const Var& a, int axis, bool keepdim) { return scaled_sum(a, axis, keepdim, true, "mean"); }

// y = sum_j (a_j - mu)^2 / (n - u), u = 1 if unbiased;  da_j = g 2 (a_j - mu) / (n - u)
// (the mu-dependence drops out because sum_j (a_j - mu) = 0)
Var var(const Var& a, int axis, bool unbiased, bool keepdim) {
  AxisView v = axis_view(a.shape(), axis, keepdim, "var");
  const int64_t denom = v.n - (unbiased ? 1 : 0);
  if (denom <= 0)
    detail::arg_fail("var", std::string(unbiased ? "unbiased" : "biased") + " variance over axis " +
                                std::to_string(v.axis) + " of " + core::shape_str(a.shape()) + " needs at least " +
                                (unbiased ? "2" : "1") + " elements");
  Tensor mu(v.out_shape);
  reduce_sum(a.value().data(), v, 1.0 / static_cast<double>(v.n), mu.data());
  Tensor out(v.out_shape);
  const float* x = a.value().data();
  {
    const float* pm = mu.data();
    float* po = out.data();
    const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(v.n * v.inner, 1));
    parallel_range(v.outer, grain, [&](int64_t o0, int64_t o1) {
      std::vector<double> acc(static_cast<size_t>(v.inner));
      for (int64_t o = o0; o < o1; ++o) {
        std::fill(acc.begin(), acc.end(), 0.0);
        const float* xo = x + o * v.n * v.inner;
        for (int64_t j = 0; j < v.n; ++j)
          for (int64_t i = 0; i < v.inner; ++i) {
            const double d = static_cast<double>(xo[j * v.inner + i]) - pm[o * v.inner + i];
            acc[static_cast<size_t>(i)] += d * d;
          }
        for (int64_t i = 0; i < v.inner; ++i)
          po[o * v.inner + i] = static_cast<float>(acc[static_cast<size_t>(i)] / static_cast<double>(denom));
      }
    });
  }
  const bool rec = needs_grad({&a});
  Var res = make_result(std::move(out), rec, "var");
  if (rec) {
    NodePtr an = a.node();
    record(res, [an, v, denom, mu = std::move(mu)](const Node& o) {
      Tensor dx(an->value.shape());
      const float* px = an->value.data();
      const float* pg = o.grad.data();
      const float* pm = mu.data();
      float* pd = dx.data();
      const float c = 2.0f / static_cast<float>(denom);
      for (int64_t oo = 0; oo < v.outer; ++oo)
        for (int64_t j = 0; j < v.n; ++j)
          for (int64_t i = 0; i < v.inner; ++i) {
            const int64_t idx = (oo * v.n + j) * v.inner + i;
            pd[idx] = c * pg[oo * v.inner + i] * (px[idx] - pm[oo * v.inner + i]);
          }
      an->accumulate_grad(std::move(dx));
    });
  }
  return res;
}

namespace {

// Double sum of all elements: fixed-size blocks summed in parallel, then in block order.
double total(const Tensor& t) {
  constexpr int64_t kBlock = 1 << 14;
  const int64_t n = t.numel();
  const int64_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> part(static_cast<size_t>(blocks), 0.0);
  const float* p = t.data();
  parallel_range(blocks, 2, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      double acc = 0.0;
      for (int64_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) acc += p[i];
      part[static_cast<size_t>(b)] = acc;
    }
  });
  double s = 0.0;
  for (double v : part) s += v;
  return s;
}

Var total_op(const Var& a, bool average, const char* op) {
  const int64_t n = a.numel();
  if (average && n == 0) detail::arg_fail(op, "cannot average an empty tensor");
  const double scale = average ? 1.0 / static_cast<double>(n) : 1.0;
  const bool rec = needs_grad({&a});
  Var res = make_result(Tensor::scalar(static_cast<float>(total(a.value()) * scale)), rec, op);
  if (rec) {
    NodePtr an = a.node();
    record(res, [an, scale](const Node& o) {
      an->accumulate_grad(Tensor(an->value.shape(), static_cast<float>(scale) * o.grad[0]));
    });
  }
  return res;
}

}  // namespace

// y = sum_i a_i;  da_i = g
Var sum_all(const Var& a) { return total_op(a, false, "sum_all"); }
// y = sum_i a_i / n;  da_i = g / n
Var mean_all(const Var& a) { return total_op(a, true, "mean_all"); }

}  // namespace rc::ad

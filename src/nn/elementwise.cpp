// Elementwise layer ops (see elementwise.hpp).
#include "nn/elementwise.hpp"

#include <cmath>
#include <memory>

#include "core/thread_pool.hpp"
#include "nn/op_util.hpp"

namespace rc::nn {
namespace {
constexpr int64_t kGrain = 1 << 14;

template <class F>
void for_each_index(int64_t n, F&& fn) {
  core::parallel_for(n, kGrain, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) fn(i);
  });
}
}  // namespace

ad::Var add(const ad::Var& a, const ad::Var& b) {
  core::check_same_shape(a.shape(), b.shape(), "nn::add");
  core::Tensor y(a.shape());
  const float* pa = a.value().data();
  const float* pb = b.value().data();
  float* py = y.data();
  for_each_index(y.numel(), [&](int64_t i) { py[i] = pa[i] + pb[i]; });
  const bool rec = ad::needs_grad({&a, &b});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::add");
  if (!rec) return out;
  detail::NodePtr an = a.node(), bn = b.node(), on = out.node();
  ad::tape().record([an, bn, on]() {
    if (!detail::out_grad(on)) return;
    if (an->requires_grad) an->accumulate_grad(on->grad);
    if (bn->requires_grad) bn->accumulate_grad(on->grad);
  });
  return out;
}

ad::Var elu(const ad::Var& x) {
  core::Tensor y(x.shape());
  const float* px = x.value().data();
  float* py = y.data();
  for_each_index(y.numel(), [&](int64_t i) { py[i] = px[i] > 0.0f ? px[i] : std::exp(px[i]) - 1.0f; });
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::elu");
  if (!rec) return out;
  detail::NodePtr xn = x.node(), on = out.node();
  ad::tape().record([xn, on]() {
    const core::Tensor* dy = detail::out_grad(on);
    if (!dy) return;
    core::Tensor g(on->value.shape());
    const float* y = on->value.data();
    const float* d = dy->data();
    float* pg = g.data();
    for_each_index(g.numel(), [&](int64_t i) { pg[i] = y[i] > 0.0f ? d[i] : d[i] * (y[i] + 1.0f); });
    detail::give_grad(xn, std::move(g));
  });
  return out;
}

ad::Var tanh(const ad::Var& x) {
  core::Tensor y(x.shape());
  const float* px = x.value().data();
  float* py = y.data();
  for_each_index(y.numel(), [&](int64_t i) { py[i] = std::tanh(px[i]); });
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::tanh");
  if (!rec) return out;
  detail::NodePtr xn = x.node(), on = out.node();
  ad::tape().record([xn, on]() {
    const core::Tensor* dy = detail::out_grad(on);
    if (!dy) return;
    core::Tensor g(on->value.shape());
    const float* y = on->value.data();
    const float* d = dy->data();
    float* pg = g.data();
    for_each_index(g.numel(), [&](int64_t i) { pg[i] = d[i] * (1.0f - y[i] * y[i]); });
    detail::give_grad(xn, std::move(g));
  });
  return out;
}

core::Tensor dropout_mask(const core::Shape& shape, float p, bool training, core::Rng& rng) {
  if (!training || p == 0.0f) return core::Tensor();
  if (!(p > 0.0f && p < 1.0f)) rc::fail("dropout: p must be in [0, 1), got " + std::to_string(p));
  core::Tensor m(shape);
  const float keep = 1.0f / (1.0f - p);
  for (int64_t i = 0; i < m.numel(); ++i) m[i] = rng.uniform() >= p ? keep : 0.0f;
  return m;
}

ad::Var dropout(const ad::Var& x, float p, bool training, core::Rng& rng) {
  core::Tensor mask = dropout_mask(x.shape(), p, training, rng);
  if (mask.numel() == 0) return x;  // identity: no copy, no tape entry
  core::Tensor y(x.shape());
  const float* px = x.value().data();
  const float* pm = mask.data();
  float* py = y.data();
  for_each_index(y.numel(), [&](int64_t i) { py[i] = px[i] * pm[i]; });
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::dropout");
  if (!rec) return out;
  detail::NodePtr xn = x.node(), on = out.node();
  auto saved = std::make_shared<core::Tensor>(std::move(mask));
  ad::tape().record([xn, on, saved]() {
    const core::Tensor* dy = detail::out_grad(on);
    if (!dy) return;
    core::Tensor g(on->value.shape());
    const float* d = dy->data();
    const float* pm = saved->data();
    float* pg = g.data();
    for_each_index(g.numel(), [&](int64_t i) { pg[i] = d[i] * pm[i]; });
    detail::give_grad(xn, std::move(g));
  });
  return out;
}

}  // namespace rc::nn

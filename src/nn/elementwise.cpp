// Elementwise layer ops on the tape (see elementwise.hpp); the math is kernels/activations.cpp.
#include "nn/elementwise.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "kernels/activations.hpp"
#include "kernels/dropout_mask.hpp"
#include "nn/pool_exec.hpp"

namespace rc::nn {
ad::Var add(const ad::Var& a, const ad::Var& b) {
  core::check_same_shape(a.shape(), b.shape(), "nn::add");
  core::Tensor y = core::Tensor::uninit(a.shape());  // every output below is written whole by its kernel
  kernels::add_forward(pool_exec(), a.value().data(), b.value().data(), y.data(), y.numel());
  const bool rec = ad::needs_grad({&a, &b});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::add");
  if (!rec) return out;
  ad::record(out, [an = a.node(), bn = b.node()](const ad::Node& o) {
    if (an->requires_grad) an->accumulate_grad(o.grad);
    if (bn->requires_grad) bn->accumulate_grad(o.grad);
  });
  return out;
}

ad::Var elu(const ad::Var& x) {
  core::Tensor y = core::Tensor::uninit(x.shape());
  kernels::elu_forward(pool_exec(), x.value().data(), y.data(), y.numel());
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::elu");
  if (!rec) return out;
  ad::record(out, [xn = x.node()](const ad::Node& o) {
    if (!ad::wants_grad(xn)) return;
    core::Tensor g = core::Tensor::uninit(o.value.shape());
    kernels::elu_backward(pool_exec(), o.grad.data(), o.value.data(), g.data(), false, g.numel());
    ad::give_grad(xn, std::move(g));
  });
  return out;
}

ad::Var tanh(const ad::Var& x) {
  core::Tensor y = core::Tensor::uninit(x.shape());
  kernels::tanh_forward(pool_exec(), x.value().data(), y.data(), y.numel());
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::tanh");
  if (!rec) return out;
  ad::record(out, [xn = x.node()](const ad::Node& o) {
    if (!ad::wants_grad(xn)) return;
    core::Tensor g = core::Tensor::uninit(o.value.shape());
    kernels::tanh_backward(pool_exec(), o.grad.data(), o.value.data(), g.data(), false, g.numel());
    ad::give_grad(xn, std::move(g));
  });
  return out;
}

bool dropout_active(float p, bool training) {
  if (!training || p == 0.0f) return false;
  if (!(p > 0.0f && p < 1.0f)) rc::fail("dropout: p must be in [0, 1), got " + std::to_string(p));
  return true;
}

kernels::DropoutKey draw_dropout_key(float p, core::Rng& rng) { return kernels::make_dropout_key(rng.next_u64(), p); }

core::Tensor dropout_mask(const core::Shape& shape, float p, bool training, core::Rng& rng) {
  if (!dropout_active(p, training)) return core::Tensor();
  core::Tensor m = core::Tensor::uninit(shape);
  kernels::dropout_draw_mask(pool_exec(), draw_dropout_key(p, rng), m.data(), m.numel());
  return m;
}

ad::Var dropout_with_mask(const ad::Var& x, const core::Tensor& mask) {
  core::check_same_shape(mask.shape(), x.shape(), "nn::dropout (mask vs x)");
  core::Tensor y = core::Tensor::uninit(x.shape());
  kernels::dropout_forward(pool_exec(), x.value().data(), mask.data(), y.data(), y.numel());
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::dropout");
  if (!rec) return out;
  ad::record(out, [xn = x.node(), saved = core::make_recycled_shared<core::Tensor>(mask)](const ad::Node& o) {
    if (!ad::wants_grad(xn)) return;
    core::Tensor g = core::Tensor::uninit(o.value.shape());
    kernels::dropout_backward(pool_exec(), o.grad.data(), saved->data(), g.data(), false, g.numel());
    ad::give_grad(xn, std::move(g));
  });
  return out;
}

ad::Var dropout(const ad::Var& x, float p, bool training, core::Rng& rng) {
  if (!dropout_active(p, training)) return x;  // identity: no copy, no tape entry
  // Same draws and products as dropout_with_mask(x, dropout_mask(...)), the mask generated in the
  // sweep that applies it; the tape keeps its key and regenerates it for the backward.
  const kernels::DropoutKey d = draw_dropout_key(p, rng);
  core::Tensor y = core::Tensor::uninit(x.shape());
  kernels::dropout_apply(pool_exec(), d, x.value().data(), y.data(), y.numel());
  const bool rec = ad::needs_grad({&x});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::dropout");
  if (!rec) return out;
  ad::record(out, [xn = x.node(), d](const ad::Node& o) {
    if (!ad::wants_grad(xn)) return;
    core::Tensor g = core::Tensor::uninit(o.value.shape());
    kernels::dropout_apply_backward(pool_exec(), d, o.grad.data(), g.data(), false, g.numel());
    ad::give_grad(xn, std::move(g));
  });
  return out;
}

}  // namespace rc::nn

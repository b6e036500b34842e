// Linear layer on the tape (see linear.hpp); the math is kernels/linear.cpp.
#include "nn/linear.hpp"

#include <cmath>

#include "kernels/activations.hpp"
#include "kernels/linear.hpp"
#include "nn/elementwise.hpp"
#include "nn/op_util.hpp"
#include "nn/pool_exec.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {

namespace {

// linear, or linear_elu when `elu` is set (see linear.hpp).
ad::Var linear_impl(const ad::Var& x, const ad::Var& weight, const ad::Var& bias, bool elu) {
  const char* op = elu ? "nn::linear_elu" : "nn::linear";
  const core::Tensor& xv = x.value();
  const core::Tensor& w = weight.value();
  detail::check_ndim(w, 2, op, "weight");
  const int64_t out = w.dim(0), in = w.dim(1);
  if (xv.ndim() < 1) rc::fail("nn::linear: x must have at least 1 dim");
  detail::check_dim(xv.dim(-1), in, op, "last dim of x");
  if (bias.defined()) detail::check_dim(bias.value().numel(), out, op, "bias length");
  const int64_t rows = xv.numel() / in;
  core::Shape shape = xv.shape();
  shape.back() = out;
  core::Tensor y = core::Tensor::uninit(shape);  // written whole by the GEMM (beta 0)
  const float* bp = bias.defined() ? bias.value().data() : nullptr;
  kernels::linear_forward(pool_exec(), xv.data(), rows, in, out, w.data(), bp, y.data());
  // ELU in place: the pre-activation is dead once ELU has read it (its backward needs y only)
  if (elu) kernels::elu_forward(pool_exec(), y.data(), y.data(), y.numel());
  const bool rec = ad::needs_grad({&x, &weight, &bias});
  ad::Var result = ad::make_result(std::move(y), rec, op);
  if (!rec) return result;
  ad::record(result, [xn = x.node(), wn = weight.node(), bn = bias.defined() ? bias.node() : nullptr, rows, in,
                      out, elu](const ad::Node& o) {
    core::Tensor* dx = ad::grad_target(xn);
    core::Tensor* dw = ad::grad_target(wn);
    core::Tensor* db = ad::grad_target(bn);
    // d pre-activation = dy (y > 0 ? 1 : y + 1), the values nn::elu's backward would pass on
    ScratchLease dz(elu ? size_t(o.grad.numel()) : 0);
    const float* dpre = o.grad.data();
    if (elu) {
      kernels::elu_backward(pool_exec(), o.grad.data(), o.value.data(), dz.data(), false, o.grad.numel());
      dpre = dz.data();
    }
    kernels::linear_backward(pool_exec(), dpre, xn->value.data(), rows, in, out, wn->value.data(),
                             dx ? dx->data() : nullptr, dw ? dw->data() : nullptr, db ? db->data() : nullptr);
  });
  return result;
}

}  // namespace

ad::Var linear(const ad::Var& x, const ad::Var& weight, const ad::Var& bias) { return linear_impl(x, weight, bias, false); }

ad::Var linear_elu(const ad::Var& x, const ad::Var& weight, const ad::Var& bias) {
  return linear_impl(x, weight, bias, true);
}

ad::Var linear_then_elu(const Linear& l, const ad::Var& x, bool fused) {
  return fused ? linear_elu(x, l.weight, l.bias) : elu(l.forward(x));
}

Linear::Linear(int in, int out)
    : weight(core::Tensor({out, in}), true), bias(core::Tensor({out}), true) {}

void Linear::init_xavier(core::Rng& rng, float bias_value) {
  core::Tensor& w = weight.mutable_value();
  const double std = std::sqrt(2.0 / double(w.dim(0) + w.dim(1)));
  for (int64_t i = 0; i < w.numel(); ++i) w[i] = static_cast<float>(std * rng.normal());
  bias.mutable_value().fill(bias_value);
}

void Linear::visit(StateVisitor& v, const std::string& prefix) {
  v.param(prefix + "weight", weight);
  v.param(prefix + "bias", bias);
}

}  // namespace rc::nn

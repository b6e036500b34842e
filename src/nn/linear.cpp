// Linear layer forward/backward (see linear.hpp).
#include "nn/linear.hpp"

#include <cmath>

#include "core/gemm.hpp"
#include "nn/op_util.hpp"
#include "nn/reduce.hpp"

namespace rc::nn {

ad::Var linear(const ad::Var& x, const ad::Var& weight, const ad::Var& bias) {
  const char* op = "nn::linear";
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
  core::Tensor y(shape);
  // y = x W^T (one GEMM over all rows), then + b
  core::GemmArgs g;
  g.trans_b = true;
  g.m = rows, g.n = out, g.k = in;
  g.a = xv.data(), g.lda = in;
  g.b = w.data(), g.ldb = in;
  g.c = y.data(), g.ldc = out;
  core::gemm(g);
  if (bias.defined()) {
    const float* b = bias.value().data();
    float* yp = y.data();
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t o = 0; o < out; ++o) yp[r * out + o] += b[o];
  }
  const bool rec = ad::needs_grad({&x, &weight, &bias});
  ad::Var result = ad::make_result(std::move(y), rec, op);
  if (!rec) return result;
  detail::NodePtr xn = x.node(), wn = weight.node(), bn = bias.defined() ? bias.node() : nullptr,
                  on = result.node();
  ad::tape().record([xn, wn, bn, on, rows, in, out]() {
    const core::Tensor* dy = detail::out_grad(on);
    if (!dy) return;
    if (core::Tensor* dx = detail::grad_target(xn)) {  // dx += dy W
      core::GemmArgs g;
      g.m = rows, g.n = in, g.k = out;
      g.a = dy->data(), g.lda = out;
      g.b = wn->value.data(), g.ldb = in;
      g.beta = 1.0f, g.c = dx->data(), g.ldc = in;
      core::gemm(g);
    }
    if (core::Tensor* dw = detail::grad_target(wn)) {  // dW += dy^T x
      core::GemmArgs g;
      g.trans_a = true;
      g.m = out, g.n = in, g.k = rows;
      g.a = dy->data(), g.lda = out;
      g.b = xn->value.data(), g.ldb = in;
      g.beta = 1.0f, g.c = dw->data(), g.ldc = in;
      core::gemm(g);
    }
    if (core::Tensor* db = detail::grad_target(bn)) add_column_sums(dy->data(), rows, out, db->data());
  });
  return result;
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

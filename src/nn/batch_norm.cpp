// BatchNorm1d on the tape (see batch_norm.hpp); the math is kernels/batch_norm.cpp.
#include "nn/batch_norm.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "kernels/batch_norm.hpp"
#include "nn/op_util.hpp"
#include "nn/pool_exec.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {
double decimal_of(float f) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), f);
  *res.ptr = '\0';
  return std::strtod(buf, nullptr);
}

void check_batch_norm_state(const BatchNormBuffers& buf, int64_t rows, int64_t channels, bool training) {
  if (training && rows < 2)
    rc::fail("batch_norm: train mode needs at least 2 rows per channel, got " + std::to_string(rows));
  if (buf.running_mean.numel() != channels || buf.running_var.numel() != channels)
    rc::fail("batch_norm: running statistics have " + std::to_string(buf.running_mean.numel()) +
             " channels, input has " + std::to_string(channels));
}

ad::Var batch_norm(const ad::Var& x, const ad::Var& weight, const ad::Var& bias,
                   BatchNormBuffers& buf, int64_t channels, bool training, float eps,
                   double momentum) {
  const core::Tensor& xv = x.value();
  if (channels <= 0 || xv.numel() % channels != 0)
    rc::fail("batch_norm: input " + core::shape_str(xv.shape()) + " is not a whole number of rows of " +
             std::to_string(channels) + " channels");
  detail::check_dim(weight.value().numel(), channels, "batch_norm", "weight length");
  detail::check_dim(bias.value().numel(), channels, "batch_norm", "bias length");
  const int64_t rows = xv.numel() / channels;
  check_batch_norm_state(buf, rows, channels, training);
  const bool rec = ad::needs_grad({&x, &weight, &bias});
  core::Tensor y = core::Tensor::uninit(xv.shape());  // batch_norm_forward writes every y
  const double e = decimal_of(eps);
  const kernels::BnRunningUpdate update{buf.running_mean.data(), buf.running_var.data(), momentum};
  kernels::batch_norm_forward(pool_exec(), xv.data(), rows, channels, weight.value().data(), bias.value().data(),
                              buf.running_mean.data(), buf.running_var.data(), training ? &update : nullptr, e,
                              nullptr, y.data(), nullptr);
  if (training) ++buf.num_batches_tracked;
  ad::Var out = ad::make_result(std::move(y), rec, "nn::batch_norm");
  if (!rec) return out;
  // Keeps nothing but x (its node holds it anyway) and, for eval mode, the running statistics
  // the forward read: the backward runs the forward kernel again for xhat and 1/std, the same
  // values bit for bit, instead of keeping a tensor of x's size (docs/memory.md). Train mode
  // takes the statistics from x; the recomputation's running-statistic update goes to scratch.
  core::Tensor eval_mean = training ? core::Tensor() : buf.running_mean;
  core::Tensor eval_var = training ? core::Tensor() : buf.running_var;
  auto stats = core::make_recycled_shared<std::pair<core::Tensor, core::Tensor>>(std::move(eval_mean),
                                                                                  std::move(eval_var));
  ad::record(out, [xn = x.node(), wn = weight.node(), bn = bias.node(), stats, rows, channels, training, e,
                   momentum](const ad::Node& o) {
    core::Tensor* dx = ad::grad_target(xn);
    core::Tensor* dw = ad::grad_target(wn);
    core::Tensor* db = ad::grad_target(bn);
    ScratchLease scratch(size_t(rows * channels + 3 * channels));
    float* xhat = scratch.data();
    float* invstd = xhat + rows * channels;
    // Train mode: the recomputation's running-statistic update goes to scratch.
    float* rm = invstd + channels;
    float* rv = rm + channels;
    if (training) std::fill(rm, rm + channels, 0.0f), std::fill(rv, rv + channels, 1.0f);
    const kernels::BnRunningUpdate discard{rm, rv, momentum};
    kernels::batch_norm_forward(pool_exec(), xn->value.data(), rows, channels, wn->value.data(), bn->value.data(),
                                stats->first.data(), stats->second.data(), training ? &discard : nullptr, e, xhat,
                                nullptr, invstd);
    kernels::batch_norm_backward(pool_exec(), o.grad.data(), xhat, invstd, wn->value.data(), rows, channels,
                                 training, dx ? dx->data() : nullptr, true, dw ? dw->data() : nullptr,
                                 db ? db->data() : nullptr);
  });
  return out;
}

BatchNorm1d::BatchNorm1d(int64_t channels, float eps_, double momentum_)
    : weight(core::Tensor({channels}, 1.0f), true),
      bias(core::Tensor({channels}, 0.0f), true),
      eps(eps_),
      momentum(momentum_) {
  buffers.running_mean = core::Tensor({channels}, 0.0f);
  buffers.running_var = core::Tensor({channels}, 1.0f);
  buffers.num_batches_tracked = 0;
}

void BatchNorm1d::visit(StateVisitor& v, const std::string& prefix) {
  v.param(prefix + "weight", weight);
  v.param(prefix + "bias", bias);
  v.buffer(prefix + "running_mean", buffers.running_mean);
  v.buffer(prefix + "running_var", buffers.running_var);
  v.count(prefix + "num_batches_tracked", buffers.num_batches_tracked);
}

}  // namespace rc::nn

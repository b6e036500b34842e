// BatchNorm1d forward/backward (see batch_norm.hpp). Statistics per channel in double.
#include "nn/batch_norm.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core/thread_pool.hpp"
#include "nn/op_util.hpp"

namespace rc::nn {
namespace {
constexpr int64_t kBlock = 64;  // channels per task: each task owns whole columns

template <class F>
void for_channel_blocks(int64_t channels, F&& fn) {
  const int64_t blocks = (channels + kBlock - 1) / kBlock;
  core::parallel_for(blocks, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t blk = b0; blk < b1; ++blk) fn(blk * kBlock, std::min(channels, (blk + 1) * kBlock));
  });
}
}  // namespace

double decimal_of(float f) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), f);
  *res.ptr = '\0';
  return std::strtod(buf, nullptr);
}

void batch_norm_forward(const float* x, int64_t rows, int64_t channels, const float* weight,
                        const float* bias, BatchNormBuffers& buf, bool training, float eps,
                        double momentum, float* xhat, float* y, float* invstd) {
  if (training && rows < 2)
    rc::fail("batch_norm: train mode needs at least 2 rows per channel, got " + std::to_string(rows));
  if (buf.running_mean.numel() != channels || buf.running_var.numel() != channels)
    rc::fail("batch_norm: running statistics have " + std::to_string(buf.running_mean.numel()) +
             " channels, input has " + std::to_string(channels));
  float* rm = buf.running_mean.data();
  float* rv = buf.running_var.data();
  const double deps = decimal_of(eps);
  for_channel_blocks(channels, [&](int64_t c0, int64_t c1) {
    double mean[kBlock], var[kBlock], istd[kBlock];
    const int64_t w = c1 - c0;
    if (training) {
      for (int64_t c = 0; c < w; ++c) mean[c] = var[c] = 0.0;
      for (int64_t r = 0; r < rows; ++r)
        for (int64_t c = 0; c < w; ++c) mean[c] += double(x[r * channels + c0 + c]);
      for (int64_t c = 0; c < w; ++c) mean[c] /= double(rows);
      for (int64_t r = 0; r < rows; ++r)
        for (int64_t c = 0; c < w; ++c) {
          const double d = double(x[r * channels + c0 + c]) - mean[c];
          var[c] += d * d;
        }
      for (int64_t c = 0; c < w; ++c) {
        const double biased = var[c] / double(rows);
        istd[c] = 1.0 / std::sqrt(biased + deps);
        // running stats: (1 - m) old + m new, the variance unbiased
        rm[c0 + c] = float((1.0 - momentum) * double(rm[c0 + c]) + momentum * mean[c]);
        rv[c0 + c] = float((1.0 - momentum) * double(rv[c0 + c]) +
                           momentum * var[c] / double(rows - 1));
      }
    } else {
      for (int64_t c = 0; c < w; ++c) {
        mean[c] = double(rm[c0 + c]);
        istd[c] = 1.0 / std::sqrt(double(rv[c0 + c]) + deps);
      }
    }
    for (int64_t c = 0; c < w; ++c) invstd[c0 + c] = float(istd[c]);
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t c = 0; c < w; ++c) {
        const int64_t i = r * channels + c0 + c;
        const float xh = float((double(x[i]) - mean[c]) * istd[c]);
        xhat[i] = xh;
        y[i] = xh * weight[c0 + c] + bias[c0 + c];
      }
  });
  if (training) ++buf.num_batches_tracked;
}

void batch_norm_backward(const float* dy, const float* xhat, const float* invstd,
                         const float* weight, int64_t rows, int64_t channels, bool training,
                         float* dx, bool accumulate, float* dweight, float* dbias) {
  for_channel_blocks(channels, [&](int64_t c0, int64_t c1) {
    double sdy[kBlock] = {}, sdyx[kBlock] = {};
    const int64_t w = c1 - c0;
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t c = 0; c < w; ++c) {
        const int64_t i = r * channels + c0 + c;
        sdy[c] += double(dy[i]);
        sdyx[c] += double(dy[i]) * double(xhat[i]);
      }
    for (int64_t c = 0; c < w; ++c) {
      if (dweight) dweight[c0 + c] += float(sdyx[c]);
      if (dbias) dbias[c0 + c] += float(sdy[c]);
    }
    if (!dx) return;
    double scale[kBlock], mdy[kBlock], mdyx[kBlock];
    for (int64_t c = 0; c < w; ++c) {
      scale[c] = double(weight[c0 + c]) * double(invstd[c0 + c]);
      mdy[c] = training ? sdy[c] / double(rows) : 0.0;
      mdyx[c] = training ? sdyx[c] / double(rows) : 0.0;
    }
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t c = 0; c < w; ++c) {
        const int64_t i = r * channels + c0 + c;
        // train: dx = w invstd (dy - mean(dy) - xhat mean(dy xhat)); eval: dx = w invstd dy
        const float g = float(scale[c] * (double(dy[i]) - mdy[c] - double(xhat[i]) * mdyx[c]));
        dx[i] = accumulate ? dx[i] + g : g;
      }
  });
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
  core::Tensor xhat(xv.shape()), y(xv.shape()), invstd({channels});
  batch_norm_forward(xv.data(), rows, channels, weight.value().data(), bias.value().data(), buf,
                     training, eps, momentum, xhat.data(), y.data(), invstd.data());
  const bool rec = ad::needs_grad({&x, &weight, &bias});
  ad::Var out = ad::make_result(std::move(y), rec, "nn::batch_norm");
  if (!rec) return out;
  detail::NodePtr xn = x.node(), wn = weight.node(), bn = bias.node(), on = out.node();
  auto saved = std::make_shared<std::pair<core::Tensor, core::Tensor>>(std::move(xhat), std::move(invstd));
  ad::tape().record([xn, wn, bn, on, saved, rows, channels, training]() {
    const core::Tensor* dy = detail::out_grad(on);
    if (!dy) return;
    core::Tensor* dx = detail::grad_target(xn);
    core::Tensor* dw = detail::grad_target(wn);
    core::Tensor* db = detail::grad_target(bn);
    batch_norm_backward(dy->data(), saved->first.data(), saved->second.data(), wn->value.data(),
                        rows, channels, training, dx ? dx->data() : nullptr, true,
                        dw ? dw->data() : nullptr, db ? db->data() : nullptr);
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

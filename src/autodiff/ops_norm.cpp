// torch.nn.BatchNorm1d on [N, C] (train and eval, running statistics) and inverted dropout.
//
// Batch statistics are double sums per column, rounded once; the running update follows torch:
// running_var uses the unbiased variance, num_batches_tracked counts train-mode calls. The
// backward recomputes x_hat from x and the saved per-column (mean, inv_std) instead of storing an
// [N, C] copy. Columns are processed in blocks on the thread pool (disjoint outputs).
// Dropout masks come from core::Rng in row-major order, or are passed in (dropout_with_mask).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "autodiff/op_util.hpp"
#include "autodiff/ops.hpp"

namespace rc::ad {

using detail::NodePtr;
using detail::record;

namespace {

// Columns per block: wide enough for a contiguous inner loop, small enough to spread the work.
constexpr int64_t kColBlock = 256;

// Runs body(c0, c1) over column blocks of [0, cols) on the pool.
template <class Body>
void for_col_blocks(int64_t rows, int64_t cols, Body&& body) {
  const int64_t blocks = (cols + kColBlock - 1) / kColBlock;
  const int64_t grain = std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(rows * kColBlock, 1));
  detail::parallel_range(blocks, grain, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) body(b * kColBlock, std::min(cols, (b + 1) * kColBlock));
  });
}

void check_vec(const Tensor& t, int64_t c, const char* what, const Shape& xs) {
  if (t.shape() != Shape{c})
    detail::shape_fail("batch_norm1d", xs, t.shape(), std::string(what) + " must be [C] with C = x.shape[1]");
}

}  // namespace

// Train:  mu = mean_n x, s2 = mean_n (x - mu)^2, x_hat = (x - mu) / sqrt(s2 + eps), y = x_hat w + b
//   dx = inv_std / N (N dx_hat - sum_n dx_hat - x_hat sum_n dx_hat x_hat), dx_hat = g w
// Eval:   x_hat = (x - running_mean) / sqrt(running_var + eps), y = x_hat w + b;  dx = g w inv_std
// Both:   dw = sum_n g x_hat,  db = sum_n g
Var batch_norm1d(const Var& x, const Var& weight, const Var& bias, BatchNormBuffers& buffers, bool training,
                 float momentum, float eps) {
  const Shape& xs = x.shape();
  if (x.ndim() != 2) detail::arg_fail("batch_norm1d", "x must be [N, C], got " + core::shape_str(xs));
  const int64_t n = xs[0], c = xs[1];
  if (weight.defined()) check_vec(weight.value(), c, "weight", xs);
  if (bias.defined()) check_vec(bias.value(), c, "bias", xs);
  check_vec(buffers.running_mean, c, "running_mean", xs);
  check_vec(buffers.running_var, c, "running_var", xs);
  if (training && n < 2)
    detail::arg_fail("batch_norm1d", "train mode needs at least 2 rows (got x " + core::shape_str(xs) +
                                         "): the unbiased running variance divides by N - 1");

  std::vector<float> mean_f(static_cast<size_t>(c)), inv_std(static_cast<size_t>(c));
  const float* px = x.value().data();
  if (training) {
    float* rm = buffers.running_mean.data();
    float* rv = buffers.running_var.data();
    for_col_blocks(n, c, [&](int64_t c0, int64_t c1) {
      const int64_t w = c1 - c0;
      std::vector<double> s_buf(static_cast<size_t>(w), 0.0), ss_buf(static_cast<size_t>(w), 0.0);
      double* s = s_buf.data();
      double* ss = ss_buf.data();
      for (int64_t r = 0; r < n; ++r) {
        const float* row = px + r * c + c0;
        for (int64_t j = 0; j < w; ++j) s[j] += row[j];
      }
      for (int64_t j = 0; j < w; ++j) s[j] /= static_cast<double>(n);
      for (int64_t r = 0; r < n; ++r) {
        const float* row = px + r * c + c0;
        for (int64_t j = 0; j < w; ++j) {
          const double d = row[j] - s[j];
          ss[j] += d * d;
        }
      }
      for (int64_t j = 0; j < w; ++j) {
        const double mu = s[j], var_sum = ss[j];
        const int64_t col = c0 + j;
        mean_f[static_cast<size_t>(col)] = static_cast<float>(mu);
        inv_std[static_cast<size_t>(col)] = static_cast<float>(1.0 / std::sqrt(var_sum / static_cast<double>(n) + eps));
        // float32 arithmetic in torch's order, so the buffers match torch bit for bit.
        const float mu_f = static_cast<float>(mu);
        const float unbiased = static_cast<float>(var_sum / static_cast<double>(n - 1));
        rm[col] = momentum * mu_f + (1.0f - momentum) * rm[col];
        rv[col] = momentum * unbiased + (1.0f - momentum) * rv[col];
      }
    });
    buffers.num_batches_tracked += 1;
  } else {
    for (int64_t j = 0; j < c; ++j) {
      mean_f[static_cast<size_t>(j)] = buffers.running_mean[j];
      inv_std[static_cast<size_t>(j)] =
          static_cast<float>(1.0 / std::sqrt(static_cast<double>(buffers.running_var[j]) + eps));
    }
  }

  Tensor out(xs);
  const float* pw = weight.defined() ? weight.value().data() : nullptr;
  const float* pb = bias.defined() ? bias.value().data() : nullptr;
  float* po = out.data();
  const float* mf = mean_f.data();
  const float* is = inv_std.data();
  for_col_blocks(n, c, [&](int64_t c0, int64_t c1) {
    for (int64_t r = 0; r < n; ++r) {
      const float* xr = px + r * c;
      float* yr = po + r * c;
      if (pw && pb) {
        for (int64_t j = c0; j < c1; ++j) yr[j] = (xr[j] - mf[j]) * is[j] * pw[j] + pb[j];
      } else {
        for (int64_t j = c0; j < c1; ++j) yr[j] = (xr[j] - mf[j]) * is[j] * (pw ? pw[j] : 1.0f) + (pb ? pb[j] : 0.0f);
      }
    }
  });

  const bool rec = needs_grad({&x, &weight, &bias});
  Var res = make_result(std::move(out), rec, "batch_norm1d");
  if (!rec) return res;
  NodePtr xn = x.node(), wn = weight.node(), bn = bias.node();
  const bool gx = x.requires_grad(), gw = weight.requires_grad(), gb = bias.requires_grad();
  record(res, [xn, wn, bn, gx, gw, gb, n, c, training, mean_f = std::move(mean_f),
               inv_std = std::move(inv_std)](const Node& o) {
    const float* xv = xn->value.data();
    const float* g = o.grad.data();
    const float* w = wn ? wn->value.data() : nullptr;
    float* dx = gx ? xn->grad_buffer().data() : nullptr;
    float* dw = gw ? wn->grad_buffer().data() : nullptr;
    float* db = gb ? bn->grad_buffer().data() : nullptr;
    for_col_blocks(n, c, [&](int64_t c0, int64_t c1) {
      const size_t width = static_cast<size_t>(c1 - c0);
      std::vector<double> sum_g(width, 0.0), sum_gx(width, 0.0);  // sum_n g, sum_n g x_hat
      for (int64_t r = 0; r < n; ++r)
        for (int64_t j = c0; j < c1; ++j) {
          const size_t jj = static_cast<size_t>(j), k = static_cast<size_t>(j - c0);
          const float xhat = (xv[r * c + j] - mean_f[jj]) * inv_std[jj];
          sum_g[k] += g[r * c + j];
          sum_gx[k] += static_cast<double>(g[r * c + j]) * xhat;
        }
      for (int64_t j = c0; j < c1; ++j) {
        const size_t k = static_cast<size_t>(j - c0);
        if (dw) dw[j] += static_cast<float>(sum_gx[k]);
        if (db) db[j] += static_cast<float>(sum_g[k]);
      }
      if (!dx) return;
      for (int64_t r = 0; r < n; ++r)
        for (int64_t j = c0; j < c1; ++j) {
          const size_t jj = static_cast<size_t>(j), k = static_cast<size_t>(j - c0);
          const float wj = w ? w[j] : 1.0f;
          if (training) {
            // dx_hat = g w: sum_n dx_hat = w sum_g, sum_n dx_hat x_hat = w sum_gx.
            const float xhat = (xv[r * c + j] - mean_f[jj]) * inv_std[jj];
            const float mean_dxhat = static_cast<float>(sum_g[k] / static_cast<double>(n)) * wj;
            const float mean_dxhat_xhat = static_cast<float>(sum_gx[k] / static_cast<double>(n)) * wj;
            dx[r * c + j] += inv_std[jj] * (g[r * c + j] * wj - mean_dxhat - xhat * mean_dxhat_xhat);
          } else {
            dx[r * c + j] += g[r * c + j] * wj * inv_std[jj];
          }
        }
    });
  });
  return res;
}

// y = x * mask;  dx = g * mask   (mask holds 0 or 1/(1-p), or any injected scale)
Var dropout_with_mask(const Var& x, const Tensor& scale_mask) {
  if (scale_mask.shape() != x.shape())
    detail::shape_fail("dropout_with_mask", x.shape(), scale_mask.shape(), "the mask must have x's shape");
  Tensor out(x.shape());
  const float* px = x.value().data();
  const float* pm = scale_mask.data();
  float* po = out.data();
  detail::parallel_range(out.numel(), detail::kParallelGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) po[i] = px[i] * pm[i];
  });
  const bool rec = needs_grad({&x});
  Var res = make_result(std::move(out), rec, "dropout");
  if (rec) {
    NodePtr xn = x.node();
    record(res, [xn, mask = scale_mask](const Node& o) {
      Tensor g(o.grad.shape());
      for (int64_t i = 0; i < g.numel(); ++i) g[i] = o.grad[i] * mask[i];
      xn->accumulate_grad(std::move(g));
    });
  }
  return res;
}

// Inverted dropout: keep element i iff u_i >= p (u_i = rng.uniform(), row-major), scale 1/(1-p).
Var dropout(const Var& x, float p, bool training, core::Rng& rng) {
  if (!(p >= 0.0f && p <= 1.0f)) detail::arg_fail("dropout", "p must be in [0, 1], got " + std::to_string(p));
  if (!training || p == 0.0f) return x;
  Tensor mask(x.shape());
  const float scale = p < 1.0f ? static_cast<float>(1.0 / (1.0 - static_cast<double>(p))) : 0.0f;
  for (int64_t i = 0; i < mask.numel(); ++i) mask[i] = rng.uniform() >= p ? scale : 0.0f;
  return dropout_with_mask(x, mask);
}

}  // namespace rc::ad

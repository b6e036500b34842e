// BatchNorm1d forward/backward (see batch_norm.hpp). Statistics per channel in double; each task
// owns whole channel blocks, so results do not depend on the thread count.
#include "kernels/batch_norm.hpp"

#include <algorithm>
#include <cmath>

namespace rc::kernels {
namespace {
constexpr int64_t kBlock = 64;  // channels per task

// One row's values of up to kBlock channels: xhat = float((x - mean) * istd) in double, and
// y = xhat * weight + bias in float (either output may be null). The values go through a local
// array because x may be xhat (in place): with the stores in the loop that reads x, GCC's overlap
// test failed and the loop ran scalar (~5% of a training step, and it did not scale to 2 threads).
inline void normalize_span(const float* x, const double* mean, const double* istd, const float* weight,
                           const float* bias, int64_t w, float* xhat, float* y) {
  float xh[kBlock];
  for (int64_t c = 0; c < w; ++c) xh[c] = float((double(x[c]) - mean[c]) * istd[c]);
  if (xhat)
    for (int64_t c = 0; c < w; ++c) xhat[c] = xh[c];
  if (y)
    for (int64_t c = 0; c < w; ++c) y[c] = xh[c] * weight[c] + bias[c];
}

template <class F>
void for_channel_blocks(const Exec& ex, int64_t channels, F&& fn) {
  const int64_t blocks = (channels + kBlock - 1) / kBlock;
  for_range(ex, blocks, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t blk = b0; blk < b1; ++blk) fn(blk * kBlock, std::min(channels, (blk + 1) * kBlock));
  });
}
}  // namespace

void batch_norm_forward(const Exec& ex, const float* x, int64_t rows, int64_t channels, const float* weight,
                        const float* bias, const float* running_mean, const float* running_var,
                        const BnRunningUpdate* update, double eps, float* xhat, float* y, float* invstd,
                        double* stats) {
  for_channel_blocks(ex, channels, [&](int64_t c0, int64_t c1) {
    double mean[kBlock], var[kBlock], istd[kBlock];
    const int64_t w = c1 - c0;
    if (update) {
      float* rm = update->mean;
      float* rv = update->var;
      const double momentum = update->momentum;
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
        istd[c] = 1.0 / std::sqrt(biased + eps);
        // running stats: (1 - m) old + m new, the variance unbiased
        rm[c0 + c] = float((1.0 - momentum) * double(rm[c0 + c]) + momentum * mean[c]);
        rv[c0 + c] = float((1.0 - momentum) * double(rv[c0 + c]) + momentum * var[c] / double(rows - 1));
      }
    } else {
      for (int64_t c = 0; c < w; ++c) {
        mean[c] = double(running_mean[c0 + c]);
        istd[c] = 1.0 / std::sqrt(double(running_var[c0 + c]) + eps);
      }
    }
    if (invstd)
      for (int64_t c = 0; c < w; ++c) invstd[c0 + c] = float(istd[c]);
    if (stats)
      for (int64_t c = 0; c < w; ++c) stats[c0 + c] = mean[c], stats[channels + c0 + c] = istd[c];
    for (int64_t r = 0; r < rows; ++r) {
      const int64_t i = r * channels + c0;
      normalize_span(x + i, mean, istd, weight + c0, bias + c0, w, xhat ? xhat + i : nullptr, y ? y + i : nullptr);
    }
  });
}

void batch_norm_folded_forward(const Exec& ex, const float* x, int64_t rows, int64_t channels, const float* scale,
                               const float* shift, float* y) {
  for_channel_blocks(ex, channels, [&](int64_t c0, int64_t c1) {
    for (int64_t r = 0; r < rows; ++r) {
      const float* xr = x + r * channels;
      float* yr = y + r * channels;
      for (int64_t c = c0; c < c1; ++c) yr[c] = xr[c] * scale[c] + shift[c];
    }
  });
}

void batch_norm_normalize(const Exec& ex, const float* x, int64_t rows, int64_t channels, const double* stats,
                          const float* weight, const float* bias, float* xhat, float* y) {
  // Elementwise once the statistics are known: tasks own whole rows, so each streams contiguous
  // memory (channel blocks would read 64 values per row at a stride of `channels`).
  const double* mean = stats;
  const double* istd = stats + channels;
  for_range(ex, rows, 1, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t c0 = 0; c0 < channels; c0 += kBlock) {
        const int64_t i = r * channels + c0, w = std::min<int64_t>(kBlock, channels - c0);
        normalize_span(x + i, mean + c0, istd + c0, weight + c0, bias + c0, w, xhat ? xhat + i : nullptr,
                       y ? y + i : nullptr);
      }
  });
}

void batch_norm_backward(const Exec& ex, const float* dy, const float* xhat, const float* invstd,
                         const float* weight, int64_t rows, int64_t channels, bool training, float* dx,
                         bool accumulate, float* dweight, float* dbias) {
  for_channel_blocks(ex, channels, [&](int64_t c0, int64_t c1) {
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
        const float g = float(scale[c] * (double(dy[i]) - mdy[c] - double(xhat[i]) * mdyx[c]));
        dx[i] = accumulate ? dx[i] + g : g;
      }
  });
}

}  // namespace rc::kernels

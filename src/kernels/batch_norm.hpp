// torch.nn.BatchNorm1d over rows: x holds N rows of C channels (channel = flat index mod C).
// The encoder's MLPs use it over [B*nj, H] / [B*E, H]; flatBN (docs/model.md "Building blocks") over [B, K*F]:
// every (node, feature) pair has its own statistics over the batch.
//   train: mean and biased variance per channel (double sums over rows in order), then
//          running_mean = (1-m) running_mean + m mean, running_var = (1-m) running_var + m var_unbiased
//   eval:  the running statistics;   y = (x - mean) / sqrt(var + eps) * weight + bias
//   folded eval (inference core, version-2 blobs): y = x * scale + shift, with
//          scale = weight / sqrt(var + eps) and shift = bias - mean * scale precomputed once
// Callers pass eps and momentum as the decimals torch applies (nn::decimal_of), need N >= 2 in
// train mode, and count num_batches_tracked themselves.
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

// Train mode's running statistics, updated in place with momentum m (torch's decimal).
struct BnRunningUpdate {
  float* mean = nullptr;  // [channels]
  float* var = nullptr;   // [channels]
  double momentum = 0.1;
};

// Writes y, xhat = (x - mean) * invstd and invstd per channel (the last two needed by the
// backward), each when not null; `stats` (2*channels doubles, when not null): the mean and
// 1/sqrt(var + eps) it normalised with, in double.
//   update null (eval mode): normalises with running_mean / running_var, which it only reads
//     (they may be a blob's weights in flash);
//   update set (train mode): normalises with the batch's statistics, then updates update->mean
//     and update->var; running_mean / running_var are not read (may be null).
void batch_norm_forward(const Exec& ex, const float* x, int64_t rows, int64_t channels, const float* weight,
                        const float* bias, const float* running_mean, const float* running_var,
                        const BnRunningUpdate* update, double eps, float* xhat, float* y, float* invstd,
                        double* stats = nullptr);

// xhat and / or y (each when not null) of x with the statistics batch_norm_forward wrote to
// `stats`: the same values bit for bit, without the statistics passes (a backward that
// recomputes xhat from the layer's input).
void batch_norm_normalize(const Exec& ex, const float* x, int64_t rows, int64_t channels, const double* stats,
                          const float* weight, const float* bias, float* xhat, float* y);

// Eval-mode BatchNorm folded into one affine map per channel: y = x * scale + shift in float32
// (scale, shift [channels]); no statistics, no square root. y may equal x.
void batch_norm_folded_forward(const Exec& ex, const float* x, int64_t rows, int64_t channels, const float* scale,
                               const float* shift, float* y);

// dx = (or +=, if accumulate) d/dx; dweight += sum dy xhat; dbias += sum dy. Any output may be null.
//   train: dx = weight invstd (dy - mean(dy) - xhat mean(dy xhat));  eval: dx = weight invstd dy
void batch_norm_backward(const Exec& ex, const float* dy, const float* xhat, const float* invstd,
                         const float* weight, int64_t rows, int64_t channels, bool training, float* dx,
                         bool accumulate, float* dweight, float* dbias);

}  // namespace rc::kernels

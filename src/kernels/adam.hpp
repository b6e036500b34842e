// The optimiser's arithmetic (docs/model.md "Training step"; paper Sec. 4: Adam, lr 2e-4; the
// code's beta2 0.9999, coupled L2 weight decay 5e-4, gradients clipped by value).
//
// adam_step is torch 1.13's single-tensor Adam (no amsgrad, no maximize) over one parameter,
// element by element in float32, the scalar coefficients computed in double and rounded to
// float, with the fused multiply-adds of torch's vectorised CPU kernels (docs/numerics.md):
//   g = fma(p, wd, g);  m = fma(g, 1-b1, m*b1);  v = fma((1-b2)*g, g, v*b2)
//   p = p + (-lr/bc1 * m) / (sqrt(v) / sqrt(bc2) + eps),   bc_i = 1 - b_i^t
// The file is built with -ffp-contract=off, so no other operation is fused.
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

struct AdamHyper {
  double lr = 2e-4, beta1 = 0.9, beta2 = 0.9999, eps = 1e-8, weight_decay = 5e-4;
};

// One step of a parameter p [n] with gradient g, moments m, v; t = this parameter's step (>= 1).
// Every element is updated on its own, so ex may split [0, n) anyhow.
void adam_step(const Exec& ex, const AdamHyper& h, int64_t t, float* p, const float* g, float* m, float* v, int64_t n);

// torch.nn.utils.clip_grad_value_: every element clamped to [-clip, clip]; NaN stays NaN.
void clip_by_value(const Exec& ex, float* g, int64_t n, float clip);

}  // namespace rc::kernels

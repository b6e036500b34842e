// Elementwise layer math, forward and backward side by side:
//   add      y = a + b                      (GC_Block's identity skip; a residual sum)
//   tanh     y = tanh(x),  dx = dy (1 - y^2) (GraphConv layers, docs/model.md "Building blocks")
//   elu      y = x > 0 ? x : exp(x) - 1,  dx = dy (y > 0 ? 1 : y + 1)  (encoder MLPs; the
//            derivative from the output, as torch computes it for the reference's in-place ELU)
//   dropout  y = x * mask, mask = 0 or 1/(1-p) per element,  dx = dy * mask (inverted dropout)
// Dropout masks are drawn by dropout_draw_mask (dropout_mask.hpp). This file needs no runtime
// support (the embedded core links it).
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

void add_forward(const Exec& ex, const float* a, const float* b, float* y, int64_t n);

void tanh_forward(const Exec& ex, const float* x, float* y, int64_t n);
// dx = (or += if accumulate) dy (1 - y^2)
void tanh_backward(const Exec& ex, const float* dy, const float* y, float* dx, bool accumulate, int64_t n);

void elu_forward(const Exec& ex, const float* x, float* y, int64_t n);
void elu_backward(const Exec& ex, const float* dy, const float* y, float* dx, bool accumulate, int64_t n);

void dropout_forward(const Exec& ex, const float* x, const float* mask, float* y, int64_t n);
void dropout_backward(const Exec& ex, const float* dy, const float* mask, float* dx, bool accumulate, int64_t n);

}  // namespace rc::kernels

// Drawing an inverted-dropout mask (the training stack only; the embedded core never drops):
// mask[i] = 1/(1-p) if u_i >= p else 0, with u_i = rng.uniform() drawn serially in row-major
// order, one per element. dropout_forward / dropout_backward (activations.hpp) apply it.
#pragma once

#include <cstdint>

#include "core/rng.hpp"

namespace rc::kernels {

// p in (0, 1).
void dropout_draw_mask(float p, core::Rng& rng, float* mask, int64_t n);

}  // namespace rc::kernels

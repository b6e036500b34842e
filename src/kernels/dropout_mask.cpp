// Inverted-dropout mask draws (see dropout_mask.hpp).
#include "kernels/dropout_mask.hpp"

namespace rc::kernels {

void dropout_draw_mask(float p, core::Rng& rng, float* mask, int64_t n) {
  const float keep = 1.0f / (1.0f - p);
  for (int64_t i = 0; i < n; ++i) mask[i] = rng.uniform() >= p ? keep : 0.0f;
}

}  // namespace rc::kernels

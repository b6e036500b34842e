// Shared helpers of the model tests: a small configuration and smooth synthetic inputs.
#pragma once

#include <cmath>

#include "core/rng.hpp"
#include "core/tensor.hpp"
#include "model/config.hpp"

namespace rc::model::testutil {

inline Config small_config() {
  Config c;
  c.num_joints = 4, c.t_in = c.t_out = 8, c.hidden = 6, c.encoder_hidden = 5, c.encoder_mlp_hidden = 4;
  c.n_chunks = 3, c.encoder_dropout = 0.0f, c.gcn_dropout = 0.0f;
  return c;
}

// Smooth angle-like trajectories [B, K, T] (offset + one sinusoid per channel).
inline core::Tensor smooth_motion(int64_t B, int64_t K, int64_t T, uint64_t seed, int64_t t0 = 0) {
  core::Rng rng(seed);
  core::Tensor x({B, K, T});
  for (int64_t r = 0; r < B * K; ++r) {
    const float off = rng.uniform() - 0.5f, amp = 0.3f * rng.uniform(), f = 0.2f + rng.uniform(), ph = 6.28f * rng.uniform();
    for (int64_t t = 0; t < T; ++t) x[r * T + t] = off + amp * std::sin(f * float(t + t0) + ph);
  }
  return x;
}

}  // namespace rc::model::testutil

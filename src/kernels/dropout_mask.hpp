// Inverted-dropout masks from a counter-based stream (docs/rng.md "Counter streams"):
//   u_i    = (splitmix64_mix(key + (i + 1) * 0x9e3779b97f4a7c15) >> 40) * 2^-24   (float, exact)
//   mask_i = u_i >= p ? 1/(1-p) : 0
// (the same u_i give the Gumbel noise of Eq. 6, model/edge_sampling.cpp)
// Element i's draw depends only on (key, i), never on which thread computes it or in what
// order, so a mask is drawn on the thread pool and fused into the kernel that applies it, and a
// backward regenerates it from the 64-bit key instead of keeping it. The caller draws the key
// (one Rng::next_u64() per mask, nn/elementwise.cpp). Freestanding: no core header, no heap.
#pragma once

#include <cstdint>

#include "kernels/exec.hpp"

namespace rc::kernels {

struct DropoutKey {
  uint64_t key = 0;
  float p = 0.0f;     // in (0, 1)
  float keep = 1.0f;  // 1/(1-p) in float32, the kept elements' scale
};

inline DropoutKey make_dropout_key(uint64_t key, float p) { return DropoutKey{key, p, 1.0f / (1.0f - p)}; }

// The i-th output (i >= 0) of splitmix64 seeded with `key` (docs/rng.md gives the function).
inline uint64_t counter_bits(uint64_t key, int64_t i) {
  uint64_t z = key + (static_cast<uint64_t>(i) + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// u_i in [0, 1): the top 24 bits, exactly as Rng::uniform() makes a float of a draw.
inline float counter_uniform(uint64_t key, int64_t i) {
  return static_cast<float>(counter_bits(key, i) >> 40) * 0x1p-24f;
}

// mask_i: 0 or d.keep.
inline float dropout_factor(const DropoutKey& d, int64_t i) { return counter_uniform(d.key, i) >= d.p ? d.keep : 0.0f; }

namespace detail {
inline constexpr int64_t kDropoutGrain = int64_t(1) << 14;
}

// mask[i] = mask_i over [0, n) (the scale mask itself: tests and injected-mask callers).
inline void dropout_draw_mask(const Exec& ex, const DropoutKey& d, float* mask, int64_t n) {
  for_range(ex, n, detail::kDropoutGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) mask[i] = dropout_factor(d, i);
  });
}

// y[i] = x[i] * mask_i (y may equal x): the same product as dropout_forward with the drawn mask.
inline void dropout_apply(const Exec& ex, const DropoutKey& d, const float* x, float* y, int64_t n) {
  for_range(ex, n, detail::kDropoutGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) y[i] = x[i] * dropout_factor(d, i);
  });
}

// dx[i] = (or +=) dy[i] * mask_i: the same as dropout_backward with the drawn mask.
inline void dropout_apply_backward(const Exec& ex, const DropoutKey& d, const float* dy, float* dx, bool accumulate,
                                   int64_t n) {
  for_range(ex, n, detail::kDropoutGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const float g = dy[i] * dropout_factor(d, i);
      dx[i] = accumulate ? dx[i] + g : g;
    }
  });
}

}  // namespace rc::kernels

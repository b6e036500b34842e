// Residual chunk assembly, paper Eq. 3 (see residual_chunks.hpp).
#include "kernels/residual_chunks.hpp"

namespace rc::kernels {

void residual_chunks_forward(const float* x, int64_t rows, int64_t Tin, int64_t T, const float* const* outs,
                             const int* owner, const int* lengths, ResidualMode mode, float* pred) {
  for (int64_t r = 0; r < rows; ++r) {
    const float* xr = x + r * Tin;
    float* pr = pred + r * T;
    float prev = xr[Tin - 1];
    for (int64_t t = 0; t < T; ++t) {
      const int c = owner[t];
      const float o = outs[c][r * T + t];
      if (mode == ResidualMode::FrameCumulative) {
        prev = prev + o;
        pr[t] = prev;
      } else {
        const int64_t src = t - lengths[c];
        pr[t] = o + (src < 0 ? xr[Tin + src] : pr[src]);  // Eq. 3: ch_i = end_i + ch_{i-1}
      }
    }
  }
}

size_t residual_chunks_backward_scratch(int64_t T) { return size_t(T); }

void residual_chunks_backward(const float* dp, int64_t rows, int64_t T, const int* owner, const int* lengths,
                              ResidualMode mode, float* const* d, float* carried) {
  for (int64_t r = 0; r < rows; ++r) {
    float acc = 0.0f;
    for (int64_t t = 0; t < T; ++t) carried[t] = 0.0f;
    for (int64_t t = T - 1; t >= 0; --t) {
      const int c = owner[t];
      if (mode == ResidualMode::FrameCumulative) {
        acc += dp[r * T + t];  // frame t feeds every later frame
        d[c][r * T + t] = acc;
      } else {
        const float g = dp[r * T + t] + carried[t];
        d[c][r * T + t] = g;
        const int64_t src = t - lengths[c];
        if (src >= 0) carried[src] += g;
      }
    }
  }
}

}  // namespace rc::kernels

// INTERIM: eval-mode layer forwards used by the core until the kernel layer (src/kernels) offers
// them on pointers and sizes; then this file goes and forward.cpp calls the kernels directly.
// The arithmetic mirrors the model's eval path (nn/graph_conv.cpp, nn/batch_norm.cpp, nn/pono.cpp,
// model/residual_chunks.cpp).
#pragma once

#include <cmath>
#include <cstdint>

namespace rc::infer::interim {

// C[m,n] = A[m,k] B[k,n] (row-major, contiguous).
inline void matmul(const float* A, const float* B, float* C, int64_t m, int64_t n, int64_t k) {
  for (int64_t i = 0; i < m; ++i) {
    float* c = C + i * n;
    for (int64_t j = 0; j < n; ++j) c[j] = 0.0f;
    for (int64_t p = 0; p < k; ++p) {
      const float a = A[i * k + p];
      const float* b = B + p * n;
      for (int64_t j = 0; j < n; ++j) c[j] += a * b[j];
    }
  }
}

// Eq. 1: z = att (h W) + bias; h [B,K,in], W [in,out], att [K,K], S, z [B,K,out].
inline void graph_conv_forward(const float* h, int64_t B, int64_t K, int64_t in, int64_t out, const float* W,
                               const float* att, const float* bias, float* S, float* z) {
  matmul(h, W, S, B * K, out, in);
  for (int64_t b = 0; b < B; ++b) matmul(att, S + b * K * out, z + b * K * out, K, out, K);
  for (int64_t r = 0; r < B * K; ++r)
    for (int64_t o = 0; o < out; ++o) z[r * out + o] += bias[o];
}

// eval BatchNorm over `channels` columns, in place.
inline void batch_norm_eval_forward(float* x, int64_t rows, int64_t channels, const float* w, const float* bias,
                                    const float* rm, const float* rv, double eps) {
  for (int64_t c = 0; c < channels; ++c) {
    const double mean = double(rm[c]), istd = 1.0 / std::sqrt(double(rv[c]) + eps);
    for (int64_t r = 0; r < rows; ++r) {
      float& v = x[r * channels + c];
      const float xh = float((double(v) - mean) * istd);
      v = xh * w[c] + bias[c];
    }
  }
}

inline void tanh_forward(float* x, int64_t n) {
  for (int64_t i = 0; i < n; ++i) x[i] = std::tanh(x[i]);
}

inline void add_forward(const float* a, const float* b, float* out, int64_t n) {
  for (int64_t i = 0; i < n; ++i) out[i] = a[i] + b[i];
}

// Eq. 2: out = (a - mean_k a) / sqrt(var_k a + eps) * sigmoid(b); stats scratch [2F] doubles.
inline void pono_gate_forward(const float* a, const float* b, int64_t B, int64_t K, int64_t F, double eps,
                              float* out, double* stats) {
  double* mean = stats;
  double* var = stats + F;
  for (int64_t s = 0; s < B; ++s) {
    const float* as = a + s * K * F;
    for (int64_t f = 0; f < F; ++f) mean[f] = var[f] = 0.0;
    for (int64_t k = 0; k < K; ++k)
      for (int64_t f = 0; f < F; ++f) mean[f] += double(as[k * F + f]);
    for (int64_t f = 0; f < F; ++f) mean[f] /= double(K);
    for (int64_t k = 0; k < K; ++k)
      for (int64_t f = 0; f < F; ++f) {
        const double d = double(as[k * F + f]) - mean[f];
        var[f] += d * d;
      }
    for (int64_t k = 0; k < K; ++k)
      for (int64_t f = 0; f < F; ++f) {
        const int64_t i = s * K * F + k * F + f;
        const float mf = float(mean[f]);
        const float sf = float(std::sqrt(var[f] / double(K - 1) + eps));
        const float nv = (a[i] - mf) / sf;
        const float sg = 1.0f / (1.0f + std::exp(-b[i]));
        out[i] = nv * sg;
      }
  }
}

// Eq. 3 for one chunk c covering frames [t0, t0 + L): frame-cumulative (code) or chunk-level.
inline void assemble_chunk_forward(const float* x, int64_t rows, int64_t Tin, const float* o, int64_t T, int64_t t0,
                                   int64_t L, bool chunk_level, float* pred) {
  for (int64_t r = 0; r < rows; ++r) {
    const float* xr = x + r * Tin;
    float* pr = pred + r * T;
    for (int64_t t = t0; t < t0 + L; ++t) {
      const float v = o[r * T + t];
      if (!chunk_level) {
        const float prev = t == 0 ? xr[Tin - 1] : pr[t - 1];
        pr[t] = prev + v;
      } else {
        const int64_t src = t - L;
        pr[t] = v + (src < 0 ? xr[Tin + src] : pr[src]);
      }
    }
  }
}

}  // namespace rc::infer::interim

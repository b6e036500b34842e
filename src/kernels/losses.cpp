// KL (Eq. 7) and Gaussian NLL (Eq. 8), forward and backward (see losses.hpp).
#include "kernels/losses.hpp"

#include <cmath>

namespace rc::kernels {

void kl_log_prior(double p0, int64_t types, float* log_prior) {
  for (int64_t k = 0; k < types; ++k) log_prior[k] = float(std::log(k == 0 ? p0 : (1.0 - p0) / double(types - 1)));
}

double kl_categorical_forward(const float* l, int64_t B, int64_t E, int64_t types, const float* log_prior, float eps,
                              float* prob) {
  double total = 0.0;
  for (int64_t b = 0; b < B; ++b) {
    double per_sample = 0.0;
    for (int64_t e = 0; e < E; ++e) {
      const float* z = l + (b * E + e) * types;
      float* p = prob + (b * E + e) * types;
      float mx = z[0];
      for (int64_t k = 1; k < types; ++k) mx = z[k] > mx ? z[k] : mx;
      float s = 0.0f;
      for (int64_t k = 0; k < types; ++k) s += (p[k] = std::exp(z[k] - mx));
      float term = 0.0f;
      for (int64_t k = 0; k < types; ++k) {
        p[k] /= s;
        term += p[k] * (std::log(p[k] + eps) - log_prior[k]);
      }
      per_sample += double(term);
    }
    total += per_sample / double(E);
  }
  return total / double(B);
}

void kl_categorical_backward(float dkl, const float* prob, const float* log_prior, int64_t B, int64_t E,
                             int64_t types, float eps, float* dl) {
  const float g = dkl / float(E) / float(B);
  for (int64_t r = 0; r < B * E; ++r) {
    const float* p = prob + r * types;
    float* d = dl + r * types;
    float dot = 0.0f;
    for (int64_t k = 0; k < types; ++k) {
      // d/dp [p (log(p + eps) - lp)] = log(p + eps) - lp + p / (p + eps), kept in d for now
      d[k] = g * ((std::log(p[k] + eps) - log_prior[k]) + p[k] / (p[k] + eps));
      dot += p[k] * d[k];
    }
    for (int64_t k = 0; k < types; ++k) d[k] = p[k] * (d[k] - dot);  // through the softmax
  }
}

float gaussian_nll_forward(const float* a, const float* p, int64_t n, int64_t K, float two_var) {
  double sum = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const float d = a[i] - p[i];
    sum += double(d * d / two_var);
  }
  return float(sum) / float(K);
}

void gaussian_nll_backward(float dnll, const float* a, const float* p, int64_t n, int64_t K, float two_var,
                           float* dp) {
  const float g = dnll / float(K) / two_var;
  for (int64_t i = 0; i < n; ++i) dp[i] = -(g * (2.0f * (a[i] - p[i])));
}

}  // namespace rc::kernels

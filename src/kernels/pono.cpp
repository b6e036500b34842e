// PONO gate forward/backward, paper Eq. 2 (see pono.hpp). Work is split over samples; each
// sample's statistics are one sequential double sum over its nodes.
#include "kernels/pono.hpp"

#include <cmath>

#include "kernels/fast_math.hpp"

namespace rc::kernels {

size_t pono_forward_scratch(int64_t batch, int64_t features) { return size_t(2 * batch * features); }
size_t pono_backward_scratch(int64_t batch, int64_t features) { return size_t(2 * batch * features); }

void pono_forward(const Exec& ex, const float* pa, const float* pb, int64_t B, int64_t K, int64_t F, double eps,
                  float* out, float* norm, float* gate, float* inv_std, double* stats) {
  for_range(ex, B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t s = b0; s < b1; ++s) {
      const float* as = pa + s * K * F;
      double* mean = stats + s * 2 * F;
      double* var = mean + F;
      for (int64_t f = 0; f < F; ++f) mean[f] = var[f] = 0.0;
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) mean[f] += double(as[k * F + f]);
      for (int64_t f = 0; f < F; ++f) mean[f] /= double(K);
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) {
          const double d = double(as[k * F + f]) - mean[f];
          var[f] += d * d;
        }
      // float mean and std, reusing the double slots' storage order: mean -> mf, var -> sf
      for (int64_t f = 0; f < F; ++f) {
        const float mf = float(mean[f]);
        const float sf = float(std::sqrt(var[f] / double(K - 1) + eps));  // unbiased
        mean[f] = double(mf);
        var[f] = double(sf);
        if (inv_std) inv_std[s * F + f] = 1.0f / sf;
      }
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) {
          const int64_t i = s * K * F + k * F + f;
          const float nv = (pa[i] - float(mean[f])) / float(var[f]);
          const float sg = sigmoid_f32(pb[i]);
          if (norm) norm[i] = nv;
          if (gate) gate[i] = sg;
          out[i] = nv * sg;
        }
    }
  });
}

void pono_backward(const Exec& ex, const float* d, const float* nv, const float* sv, const float* inv_std,
                   int64_t B, int64_t K, int64_t F, float* da, float* db, double* stats) {
  for_range(ex, B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t s = b0; s < b1; ++s) {
      const int64_t base = s * K * F;
      if (db) {  // d sigmoid: dP n s (1 - s)
        for (int64_t i = base; i < base + K * F; ++i) db[i] = d[i] * nv[i] * (sv[i] * (1.0f - sv[i]));
      }
      if (!da) continue;
      double* sum_dn = stats + s * 2 * F;
      double* sum_dnn = sum_dn + F;
      for (int64_t f = 0; f < F; ++f) sum_dn[f] = sum_dnn[f] = 0.0;
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) {
          const int64_t i = base + k * F + f;
          const double dn = double(d[i]) * double(sv[i]);
          sum_dn[f] += dn;
          sum_dnn[f] += dn * double(nv[i]);
        }
      const float* inv = inv_std + s * F;
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) {
          const int64_t i = base + k * F + f;
          const double dn = double(d[i]) * double(sv[i]);
          da[i] = float((dn - sum_dn[f] / double(K) - double(nv[i]) * sum_dnn[f] / double(K - 1)) * double(inv[f]));
        }
    }
  });
}

}  // namespace rc::kernels

// Adam step and gradient clipping by value (contract and formulas: adam.hpp). Each update line
// is one torch op of _single_tensor_adam (torch 1.13), in its order; std::fma marks the ops whose
// vectorised CPU kernels fuse a multiply-add (add with alpha, addcmul), so results match torch
// bit for bit on FMA hardware.
#include "kernels/adam.hpp"

#include <cmath>

namespace rc::kernels {
namespace {
constexpr int64_t kGrain = int64_t(1) << 14;  // elements per range
}  // namespace

void adam_step(const Exec& ex, const AdamHyper& h, int64_t t, float* pv, const float* gv, float* m, float* v, int64_t n) {
  // Scalars as torch forms them: Python doubles, rounded to float32 where they meet a tensor.
  const float wd = static_cast<float>(h.weight_decay);
  const float beta1 = static_cast<float>(h.beta1);
  const float one_minus_beta1 = static_cast<float>(1.0 - h.beta1);
  const float beta2 = static_cast<float>(h.beta2);
  const float one_minus_beta2 = static_cast<float>(1.0 - h.beta2);
  const float eps = static_cast<float>(h.eps);
  const double bias_correction1 = 1.0 - std::pow(h.beta1, static_cast<double>(t));
  const double bias_correction2 = 1.0 - std::pow(h.beta2, static_cast<double>(t));
  const float neg_step_size = static_cast<float>(-(h.lr / bias_correction1));
  const float bias_correction2_sqrt = static_cast<float>(std::sqrt(bias_correction2));
  const bool decay = h.weight_decay != 0.0;
  for_range(ex, n, kGrain, [&](int64_t k0, int64_t k1) {
  for (int64_t k = k0; k < k1; ++k) {
    const float g = decay != 0.0 ? std::fma(pv[k], wd, gv[k]) : gv[k];  // grad.add(p, alpha=wd)
    m[k] = std::fma(g, one_minus_beta1, m[k] * beta1);          // exp_avg.mul_(b1).add_(g, alpha=1-b1)
    v[k] = std::fma(one_minus_beta2 * g, g, v[k] * beta2);      // exp_avg_sq.mul_(b2).addcmul_(g, g, value=1-b2)
    const float denom = std::sqrt(v[k]) / bias_correction2_sqrt + eps;  // (v.sqrt() / sqrt(bc2)).add_(eps)
    pv[k] = pv[k] + (neg_step_size * m[k]) / denom;             // p.addcdiv_(m, denom, value=-lr/bc1)
  }
  });
}

void clip_by_value(const Exec& ex, float* d, int64_t n, float clip) {
  for_range(ex, n, kGrain, [&](int64_t k0, int64_t k1) {
    for (int64_t k = k0; k < k1; ++k) {
      // clamp_(-clip, clip); comparisons are false for NaN, which therefore passes through
      if (d[k] < -clip) d[k] = -clip;
      else if (d[k] > clip) d[k] = clip;
    }
  });
}

}  // namespace rc::kernels

// KL and Gaussian NLL (see losses.hpp), forward and backward side by side.
#include "model/losses.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "nn/batch_norm.hpp"

namespace rc::model {

ad::Var kl_categorical(const ad::Var& logits, float no_edge_prior, float eps) {
  const core::Tensor& l = logits.value();
  if (l.ndim() != 3) rc::fail("kl_categorical: logits must be [B, E, types], got " + core::shape_str(l.shape()));
  const int64_t B = l.dim(0), E = l.dim(1), types = l.dim(2);
  if (types < 2) rc::fail("kl_categorical: need at least 2 edge types");
  std::vector<float> log_prior(static_cast<size_t>(types));
  const double p0 = nn::decimal_of(no_edge_prior);
  for (int64_t k = 0; k < types; ++k)
    log_prior[size_t(k)] = float(std::log(k == 0 ? p0 : (1.0 - p0) / double(types - 1)));
  auto prob = std::make_shared<core::Tensor>(l.shape());
  double total = 0.0;
  for (int64_t b = 0; b < B; ++b) {
    double per_sample = 0.0;
    for (int64_t e = 0; e < E; ++e) {
      const float* z = l.data() + (b * E + e) * types;
      float* p = prob->data() + (b * E + e) * types;
      float mx = z[0];
      for (int64_t k = 1; k < types; ++k) mx = std::max(mx, z[k]);
      float s = 0.0f;
      for (int64_t k = 0; k < types; ++k) s += (p[k] = std::exp(z[k] - mx));
      float term = 0.0f;
      for (int64_t k = 0; k < types; ++k) {
        p[k] /= s;
        term += p[k] * (std::log(p[k] + eps) - log_prior[size_t(k)]);
      }
      per_sample += double(term);
    }
    total += per_sample / double(E);
  }
  const bool rec = ad::needs_grad({&logits});
  ad::Var out = ad::make_result(core::Tensor::scalar(float(total / double(B))), rec, "model::kl_categorical");
  if (!rec) return out;
  auto ln = logits.node(), on = out.node();
  ad::tape().record([ln, on, prob, log_prior, B, E, types, eps]() {
    if (!on->has_grad()) return;
    const float g = on->grad[0] / float(E) / float(B);
    core::Tensor dl(ln->value.shape());
    std::vector<float> dp(static_cast<size_t>(types));
    for (int64_t r = 0; r < B * E; ++r) {
      const float* p = prob->data() + r * types;
      float dot = 0.0f;
      for (int64_t k = 0; k < types; ++k) {
        // d/dp [p (log(p + eps) - lp)] = log(p + eps) - lp + p / (p + eps)
        dp[size_t(k)] = g * ((std::log(p[k] + eps) - log_prior[size_t(k)]) + p[k] / (p[k] + eps));
        dot += p[k] * dp[size_t(k)];
      }
      for (int64_t k = 0; k < types; ++k) dl[r * types + k] = p[k] * (dp[size_t(k)] - dot);  // softmax
    }
    ln->accumulate_grad(std::move(dl));
  });
  return out;
}

ad::Var gaussian_nll(const core::Tensor& target, const ad::Var& pred, float variance) {
  core::check_same_shape(target.shape(), pred.shape(), "gaussian_nll (target vs pred)");
  if (pred.value().ndim() != 3) rc::fail("gaussian_nll: pred must be [B, K, T]");
  if (!(variance > 0.0f)) rc::fail("gaussian_nll: variance must be > 0");
  const int64_t K = pred.dim(1), n = pred.numel();
  const float two_var = float(2.0 * nn::decimal_of(variance));  // torch: 2 * 5e-5 as a Python float
  const float* a = target.data();
  const float* p = pred.value().data();
  double sum = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const float d = a[i] - p[i];
    sum += double(d * d / two_var);
  }
  const bool rec = ad::needs_grad({&pred});
  ad::Var out = ad::make_result(core::Tensor::scalar(float(sum) / float(K)), rec, "model::gaussian_nll");
  if (!rec) return out;
  auto pn = pred.node(), on = out.node();
  auto tgt = std::make_shared<core::Tensor>(target);
  ad::tape().record([pn, on, tgt, K, n, two_var]() {
    if (!on->has_grad()) return;
    const float g = on->grad[0] / float(K) / two_var;
    core::Tensor dp(pn->value.shape());
    const float* a = tgt->data();
    const float* p = pn->value.data();
    for (int64_t i = 0; i < n; ++i) dp[i] = -(g * (2.0f * (a[i] - p[i])));
    pn->accumulate_grad(std::move(dp));
  });
  return out;
}

}  // namespace rc::model

// PONO gate forward/backward (see pono.hpp).
#include "nn/pono.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include "core/thread_pool.hpp"
#include "nn/batch_norm.hpp"
#include "nn/op_util.hpp"

namespace rc::nn {
namespace {
struct PonoSaved {
  core::Tensor n;        // (a - mean) / std   [B, K, F]
  core::Tensor s;        // sigmoid(b)         [B, K, F]
  core::Tensor inv_std;  // 1 / std            [B, F]
};
}  // namespace

ad::Var pono_gate(const ad::Var& a, const ad::Var& b, float eps) {
  const char* op = "nn::pono_gate";
  core::check_same_shape(a.shape(), b.shape(), op);
  detail::check_ndim(a.value(), 3, op, "a");
  const int64_t B = a.dim(0), K = a.dim(1), F = a.dim(2);
  if (K < 2) rc::fail("nn::pono_gate: needs at least 2 nodes for the unbiased variance, got " + std::to_string(K));
  auto saved = std::make_shared<PonoSaved>();
  saved->n = core::Tensor(a.shape());
  saved->s = core::Tensor(a.shape());
  saved->inv_std = core::Tensor({B, F});
  core::Tensor out(a.shape());
  const float* pa = a.value().data();
  const float* pb = b.value().data();
  const double deps = decimal_of(eps);
  core::parallel_for(B, 1, [&](int64_t b0, int64_t b1) {
    std::vector<double> mean(static_cast<size_t>(F)), var(static_cast<size_t>(F));
    for (int64_t s = b0; s < b1; ++s) {
      const float* as = pa + s * K * F;
      std::fill(mean.begin(), mean.end(), 0.0);
      std::fill(var.begin(), var.end(), 0.0);
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) mean[size_t(f)] += double(as[k * F + f]);
      for (int64_t f = 0; f < F; ++f) mean[size_t(f)] /= double(K);
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) {
          const double d = double(as[k * F + f]) - mean[size_t(f)];
          var[size_t(f)] += d * d;
        }
      float* inv = saved->inv_std.data() + s * F;
      std::vector<float> mf(static_cast<size_t>(F)), sf(static_cast<size_t>(F));
      for (int64_t f = 0; f < F; ++f) {
        mf[size_t(f)] = float(mean[size_t(f)]);
        sf[size_t(f)] = float(std::sqrt(var[size_t(f)] / double(K - 1) + deps));  // unbiased
        inv[f] = 1.0f / sf[size_t(f)];
      }
      for (int64_t k = 0; k < K; ++k)
        for (int64_t f = 0; f < F; ++f) {
          const int64_t i = s * K * F + k * F + f;
          const float nv = (pa[i] - mf[size_t(f)]) / sf[size_t(f)];
          const float sg = 1.0f / (1.0f + std::exp(-pb[i]));
          saved->n[i] = nv;
          saved->s[i] = sg;
          out[i] = nv * sg;
        }
    }
  });
  const bool rec = ad::needs_grad({&a, &b});
  ad::Var result = ad::make_result(std::move(out), rec, op);
  if (!rec) return result;
  detail::NodePtr an = a.node(), bn = b.node(), on = result.node();
  ad::tape().record([an, bn, on, saved, B, K, F]() {
    const core::Tensor* dp = detail::out_grad(on);
    if (!dp) return;
    core::Tensor da = an->requires_grad ? core::Tensor(an->value.shape()) : core::Tensor();
    core::Tensor db = bn->requires_grad ? core::Tensor(bn->value.shape()) : core::Tensor();
    const float* d = dp->data();
    const float* nv = saved->n.data();
    const float* sv = saved->s.data();
    core::parallel_for(B, 1, [&](int64_t b0, int64_t b1) {
      std::vector<double> sum_dn(static_cast<size_t>(F)), sum_dnn(static_cast<size_t>(F));
      for (int64_t s = b0; s < b1; ++s) {
        const int64_t base = s * K * F;
        if (db.numel()) {  // d sigmoid: dP n s (1 - s)
          for (int64_t i = base; i < base + K * F; ++i) db[i] = d[i] * nv[i] * (sv[i] * (1.0f - sv[i]));
        }
        if (!da.numel()) continue;
        std::fill(sum_dn.begin(), sum_dn.end(), 0.0);
        std::fill(sum_dnn.begin(), sum_dnn.end(), 0.0);
        for (int64_t k = 0; k < K; ++k)
          for (int64_t f = 0; f < F; ++f) {
            const int64_t i = base + k * F + f;
            const double dn = double(d[i]) * double(sv[i]);
            sum_dn[size_t(f)] += dn;
            sum_dnn[size_t(f)] += dn * double(nv[i]);
          }
        const float* inv = saved->inv_std.data() + s * F;
        // da_k = (dn_k - mean(dn) - n_k sum(dn n) / (K - 1)) / std
        for (int64_t k = 0; k < K; ++k)
          for (int64_t f = 0; f < F; ++f) {
            const int64_t i = base + k * F + f;
            const double dn = double(d[i]) * double(sv[i]);
            da[i] = float((dn - sum_dn[size_t(f)] / double(K) -
                           double(nv[i]) * sum_dnn[size_t(f)] / double(K - 1)) *
                          double(inv[f]));
          }
      }
    });
    if (da.numel()) detail::give_grad(an, std::move(da));
    if (db.numel()) detail::give_grad(bn, std::move(db));
  });
  return result;
}

}  // namespace rc::nn

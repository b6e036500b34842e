// KL and Gaussian NLL on the tape (see losses.hpp); the math is kernels/losses.cpp.
#include "model/losses.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "kernels/losses.hpp"
#include "nn/batch_norm.hpp"

namespace rc::model {

ad::Var kl_categorical(const ad::Var& logits, float no_edge_prior, float eps) {
  const core::Tensor& l = logits.value();
  if (l.ndim() != 3) rc::fail("kl_categorical: logits must be [B, E, types], got " + core::shape_str(l.shape()));
  const int64_t B = l.dim(0), E = l.dim(1), types = l.dim(2);
  if (types < 2) rc::fail("kl_categorical: need at least 2 edge types");
  auto log_prior = core::make_recycled_shared<core::RecycledVector<float>>(static_cast<size_t>(types));
  kernels::kl_log_prior(nn::decimal_of(no_edge_prior), types, log_prior->data());
  auto prob = core::make_recycled_shared<core::Tensor>(l.shape());
  const double kl = kernels::kl_categorical_forward(l.data(), B, E, types, log_prior->data(), eps, prob->data());
  const bool rec = ad::needs_grad({&logits});
  ad::Var out = ad::make_result(core::Tensor::scalar(float(kl)), rec, "model::kl_categorical");
  if (!rec) return out;
  ad::record(out, [ln = logits.node(), prob, log_prior, B, E, types, eps](const ad::Node& o) {
    core::Tensor dl(ln->value.shape());
    kernels::kl_categorical_backward(o.grad[0], prob->data(), log_prior->data(), B, E, types, eps, dl.data());
    ad::give_grad(ln, std::move(dl));
  });
  return out;
}

ad::Var gaussian_nll(const core::Tensor& target, const ad::Var& pred, float variance) {
  core::check_same_shape(target.shape(), pred.shape(), "gaussian_nll (target vs pred)");
  if (pred.value().ndim() != 3) rc::fail("gaussian_nll: pred must be [B, K, T]");
  if (!(variance > 0.0f)) rc::fail("gaussian_nll: variance must be > 0");
  const int64_t K = pred.dim(1), n = pred.numel();
  const float two_var = float(2.0 * nn::decimal_of(variance));  // torch: 2 * 5e-5 as a Python float
  const float nll = kernels::gaussian_nll_forward(target.data(), pred.value().data(), n, K, two_var);
  const bool rec = ad::needs_grad({&pred});
  ad::Var out = ad::make_result(core::Tensor::scalar(nll), rec, "model::gaussian_nll");
  if (!rec) return out;
  ad::record(out, [pn = pred.node(), tgt = core::make_recycled_shared<core::Tensor>(target), K, n, two_var](const ad::Node& o) {
    core::Tensor dp(pn->value.shape());
    kernels::gaussian_nll_backward(o.grad[0], tgt->data(), pn->value.data(), n, K, two_var, dp.data());
    ad::give_grad(pn, std::move(dp));
  });
  return out;
}

}  // namespace rc::model

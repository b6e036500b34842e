// Adam and clip_grad_value (contract and formulas: optim.hpp).
//
// Each update line below is one torch op of _single_tensor_adam (torch 1.13), in its order;
// std::fma marks the ops whose vectorised CPU kernels fuse a multiply-add (add with alpha,
// addcmul), so results match torch bit for bit on FMA hardware (checked on 10^5 elements over
// three steps). The file is built with -ffp-contract=off, so no other operation is fused.
#include "nn/optim.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace rc::nn {

Adam::Adam(std::vector<ad::Var> params, AdamConfig config) : params_(std::move(params)), config_(config) {
  const auto bad = [](const char* what, double v) {
    fail(std::string("Adam: ") + what + ", got " + std::to_string(v));
  };
  if (!(config_.lr >= 0.0) || !std::isfinite(config_.lr)) bad("lr must be a finite number >= 0", config_.lr);
  if (!(config_.beta1 >= 0.0 && config_.beta1 < 1.0)) bad("beta1 must be in [0, 1)", config_.beta1);
  if (!(config_.beta2 >= 0.0 && config_.beta2 < 1.0)) bad("beta2 must be in [0, 1)", config_.beta2);
  if (!(config_.eps >= 0.0) || !std::isfinite(config_.eps)) bad("eps must be a finite number >= 0", config_.eps);
  if (!(config_.weight_decay >= 0.0) || !std::isfinite(config_.weight_decay)) {
    bad("weight_decay must be a finite number >= 0", config_.weight_decay);
  }
  for (size_t i = 0; i < params_.size(); ++i) {
    if (!params_[i].defined()) fail("Adam: parameter " + std::to_string(i) + " is an undefined Var");
    exp_avg_.push_back(core::Tensor::zeros_like(params_[i].value()));
    exp_avg_sq_.push_back(core::Tensor::zeros_like(params_[i].value()));
  }
  param_steps_.assign(params_.size(), 0);
}

void Adam::step() {
  // Scalars as torch forms them: Python doubles, rounded to float32 where they meet a tensor.
  const float wd = static_cast<float>(config_.weight_decay);
  const float beta1 = static_cast<float>(config_.beta1);
  const float one_minus_beta1 = static_cast<float>(1.0 - config_.beta1);
  const float beta2 = static_cast<float>(config_.beta2);
  const float one_minus_beta2 = static_cast<float>(1.0 - config_.beta2);
  const float eps = static_cast<float>(config_.eps);
  for (size_t i = 0; i < params_.size(); ++i) {
    ad::Var& param = params_[i];
    if (!param.has_grad()) continue;   // torch: p.grad is None -> skipped
    const core::Tensor& grad = param.grad();
    core::Tensor& p = param.mutable_value();
    core::check_same_shape(grad.shape(), p.shape(), "Adam::step (gradient vs parameter)");
    core::check_same_shape(exp_avg_[i].shape(), p.shape(), "Adam::step (state vs parameter)");
    const int64_t t = ++param_steps_[i];
    const double bias_correction1 = 1.0 - std::pow(config_.beta1, static_cast<double>(t));
    const double bias_correction2 = 1.0 - std::pow(config_.beta2, static_cast<double>(t));
    const float neg_step_size = static_cast<float>(-(config_.lr / bias_correction1));
    const float bias_correction2_sqrt = static_cast<float>(std::sqrt(bias_correction2));
    float* pv = p.data();
    const float* gv = grad.data();
    float* m = exp_avg_[i].data();
    float* v = exp_avg_sq_[i].data();
    const int64_t n = p.numel();
    for (int64_t k = 0; k < n; ++k) {
      const float g = config_.weight_decay != 0.0 ? std::fma(pv[k], wd, gv[k]) : gv[k];  // grad.add(p, alpha=wd)
      m[k] = std::fma(g, one_minus_beta1, m[k] * beta1);          // exp_avg.mul_(b1).add_(g, alpha=1-b1)
      v[k] = std::fma(one_minus_beta2 * g, g, v[k] * beta2);      // exp_avg_sq.mul_(b2).addcmul_(g, g, value=1-b2)
      const float denom = std::sqrt(v[k]) / bias_correction2_sqrt + eps;  // (v.sqrt() / sqrt(bc2)).add_(eps)
      pv[k] = pv[k] + (neg_step_size * m[k]) / denom;             // p.addcdiv_(m, denom, value=-lr/bc1)
    }
  }
  ++step_count;
}

void Adam::zero_grad() {
  for (ad::Var& param : params_) {
    if (param.has_grad()) param.grad_buffer().fill(0.0f);
  }
}

void Adam::set_state(std::vector<core::Tensor> exp_avg, std::vector<core::Tensor> exp_avg_sq,
                     std::vector<int64_t> param_steps, int64_t steps) {
  const size_t n = params_.size();
  if (exp_avg.size() != n || exp_avg_sq.size() != n || param_steps.size() != n) {
    fail("Adam::set_state: state holds " + std::to_string(exp_avg.size()) + "/" + std::to_string(exp_avg_sq.size()) +
         "/" + std::to_string(param_steps.size()) + " entries, the optimiser has " + std::to_string(n) + " parameters");
  }
  for (size_t i = 0; i < n; ++i) {
    const std::string which = "Adam::set_state: parameter " + std::to_string(i);
    core::check_same_shape(exp_avg[i].shape(), params_[i].shape(), (which + " exp_avg").c_str());
    core::check_same_shape(exp_avg_sq[i].shape(), params_[i].shape(), (which + " exp_avg_sq").c_str());
    if (param_steps[i] < 0) fail(which + ": negative step count");
  }
  if (steps < 0) fail("Adam::set_state: negative step_count");
  exp_avg_ = std::move(exp_avg);
  exp_avg_sq_ = std::move(exp_avg_sq);
  param_steps_ = std::move(param_steps);
  step_count = steps;
}

void clip_grad_value(std::vector<ad::Var>& params, float clip) {
  if (!(clip > 0.0f) || !std::isfinite(clip)) fail("clip_grad_value: clip must be a finite number > 0, got " + std::to_string(clip));
  for (ad::Var& param : params) {
    if (!param.has_grad()) continue;
    core::Tensor& g = param.grad_buffer();
    float* d = g.data();
    for (int64_t k = 0; k < g.numel(); ++k) {
      // clamp_(-clip, clip); comparisons are false for NaN, which therefore passes through
      if (d[k] < -clip) d[k] = -clip;
      else if (d[k] > clip) d[k] = clip;
    }
  }
}

}  // namespace rc::nn

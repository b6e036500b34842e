// Adam and clip_grad_value over the model's parameters (contract: optim.hpp); the arithmetic
// is kernels/adam.cpp (checked bit for bit against torch on 10^5 elements over three steps).
#include "nn/optim.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "kernels/adam.hpp"
#include "nn/pool_exec.hpp"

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
  kernels::AdamHyper h;
  h.lr = config_.lr, h.beta1 = config_.beta1, h.beta2 = config_.beta2, h.eps = config_.eps;
  h.weight_decay = config_.weight_decay;
  for (size_t i = 0; i < params_.size(); ++i) {
    ad::Var& param = params_[i];
    if (!param.has_grad()) continue;   // torch: p.grad is None -> skipped
    const core::Tensor& grad = param.grad();
    core::Tensor& p = param.mutable_value();
    core::check_same_shape(grad.shape(), p.shape(), "Adam::step (gradient vs parameter)");
    core::check_same_shape(exp_avg_[i].shape(), p.shape(), "Adam::step (state vs parameter)");
    const int64_t t = ++param_steps_[i];
    kernels::adam_step(pool_exec(), h, t, p.data(), grad.data(), exp_avg_[i].data(), exp_avg_sq_[i].data(), p.numel());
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
    kernels::clip_by_value(pool_exec(), g.data(), g.numel(), clip);
  }
}

}  // namespace rc::nn

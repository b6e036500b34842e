// Adam with coupled L2 weight decay, and gradient clipping by value: the reference's training
// step (docs/model.md "Training step"; paper Section 4: Adam, lr 2e-4; the code's beta2 0.9999).
//
// Adam::step() is torch 1.13's single-tensor Adam (no amsgrad, no maximize), element by
// element in float32 with the scalar coefficients computed in double and rounded to float,
// reproducing the fused multiply-adds of torch's vectorised CPU kernels (docs/numerics.md):
//   g = fma(p, wd, g);  m = fma(g, 1-b1, m*b1);  v = fma((1-b2)*g, g, v*b2)
//   p = p + (-lr/bc1 * m) / (sqrt(v) / sqrt(bc2) + eps),   bc_i = 1 - b_i^t (t per parameter)
// Parameters without a gradient are skipped (their step count does not advance), as torch does.
// Not here: AdamW, amsgrad, learning-rate schedules, gradient-norm clipping.
#pragma once

#include <cstdint>
#include <vector>

#include "autodiff/var.hpp"
#include "core/tensor.hpp"

namespace rc::nn {

struct AdamConfig {
  double lr = 2e-4;
  double beta1 = 0.9;
  double beta2 = 0.9999;
  double eps = 1e-8;
  double weight_decay = 5e-4;   // L2 added to the gradient (torch Adam's weight_decay)
};

class Adam {
 public:
  // Throws rc::Error on an invalid configuration (negative lr/eps/decay, betas outside [0, 1)).
  explicit Adam(std::vector<ad::Var> params, AdamConfig config = {});

  void step();
  // Gradients that exist are set to zero in place (torch's zero_grad(set_to_none=False));
  // parameters that never received a gradient stay without one and keep being skipped.
  void zero_grad();

  const AdamConfig& config() const { return config_; }
  const std::vector<ad::Var>& params() const { return params_; }

  // Optimiser state for checkpoints, one entry per parameter in construction order.
  const std::vector<core::Tensor>& exp_avg() const { return exp_avg_; }      // m
  const std::vector<core::Tensor>& exp_avg_sq() const { return exp_avg_sq_; }  // v
  const std::vector<int64_t>& param_steps() const { return param_steps_; }     // t per parameter
  // Restores a saved state; throws rc::Error naming the parameter if a count or shape differs.
  void set_state(std::vector<core::Tensor> exp_avg, std::vector<core::Tensor> exp_avg_sq,
                 std::vector<int64_t> param_steps, int64_t step_count);

  int64_t step_count = 0;   // step() calls so far

 private:
  std::vector<ad::Var> params_;
  AdamConfig config_;
  std::vector<core::Tensor> exp_avg_, exp_avg_sq_;
  std::vector<int64_t> param_steps_;
};

// torch.nn.utils.clip_grad_value_: every gradient element clamped to [-clip, clip] (NaN stays
// NaN). Parameters without a gradient are skipped. Throws rc::Error unless clip > 0 is finite.
void clip_grad_value(std::vector<ad::Var>& params, float clip);

}  // namespace rc::nn

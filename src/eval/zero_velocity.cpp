// Zero-velocity prediction (see zero_velocity.hpp): out[b, c, t] = observed[b, c, n_obs - 1].
#include "eval/zero_velocity.hpp"

#include "core/error.hpp"

namespace rc::eval {

core::Tensor ZeroVelocity::predict(const core::Tensor& observed, int64_t n_future) {
  if (observed.ndim() != 3 || observed.dim(2) < 1)
    fail("zero-velocity: observed must be [B, C, n_obs] with n_obs >= 1, got " + core::shape_str(observed.shape()));
  if (n_future < 1) fail("zero-velocity: n_future must be >= 1, got " + std::to_string(n_future));
  const int64_t B = observed.dim(0), C = observed.dim(1), T = observed.dim(2);
  core::Tensor out({B, C, n_future});
  for (int64_t bc = 0; bc < B * C; ++bc) {
    const float last = observed[bc * T + (T - 1)];
    for (int64_t t = 0; t < n_future; ++t) out[bc * n_future + t] = last;
  }
  return out;
}

}  // namespace rc::eval

// Helpers shared by the layer ops in src/nn (not a public API): raw pointers, shape checks,
// recording a backward closure, and accumulating into an input's gradient without a copy.
// The ops themselves (forward and backward side by side) live in the other nn/*.cpp files.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "autodiff/var.hpp"
#include "core/error.hpp"
#include "core/tensor.hpp"

namespace rc::nn::detail {

using NodePtr = std::shared_ptr<ad::Node>;

// Gradient buffer of a node that needs one, or nullptr if it does not require a gradient.
inline ad::Tensor* grad_target(const NodePtr& n) {
  if (!n || !n->requires_grad) return nullptr;
  return &n->grad_buffer();
}

// Adds `g` into node n's gradient (moving it in when n has none yet). No-op if n needs none.
inline void give_grad(const NodePtr& n, core::Tensor&& g) {
  if (!n || !n->requires_grad) return;
  n->accumulate_grad(std::move(g));
}

// The output gradient of a recorded op, or nullptr when nothing downstream produced one.
inline const core::Tensor* out_grad(const NodePtr& out) {
  return out->has_grad() ? &out->grad : nullptr;
}

inline void check_ndim(const core::Tensor& t, int ndim, const char* op, const char* what) {
  if (t.ndim() != ndim)
    rc::fail(std::string(op) + ": " + what + " must have " + std::to_string(ndim) +
             " dims, got shape " + core::shape_str(t.shape()));
}

inline void check_dim(int64_t got, int64_t want, const char* op, const char* what) {
  if (got != want)
    rc::fail(std::string(op) + ": " + what + " is " + std::to_string(got) + ", expected " +
             std::to_string(want));
}

}  // namespace rc::nn::detail

namespace rc::nn::detail {
// Reusable per-thread scratch buffers (grown, never shrunk) so the hot layers do not allocate
// temporaries on every call. Each caller uses its own slot; contents are garbage on entry.
float* scratch(int slot, size_t count);
}  // namespace rc::nn::detail

// Shape checks shared by the layer ops in src/nn and src/model (not a public API). The ops
// check their arguments here, then call a kernel (src/kernels) that assumes valid input.
#pragma once

#include <string>

#include "core/error.hpp"
#include "core/tensor.hpp"

namespace rc::nn::detail {

inline void check_ndim(const core::Tensor& t, int ndim, const char* op, const char* what) {
  if (t.ndim() != ndim)
    rc::fail(std::string(op) + ": " + what + " must have " + std::to_string(ndim) + " dims, got shape " +
             core::shape_str(t.shape()));
}

inline void check_dim(int64_t got, int64_t want, const char* op, const char* what) {
  if (got != want)
    rc::fail(std::string(op) + ": " + what + " is " + std::to_string(got) + ", expected " + std::to_string(want));
}

}  // namespace rc::nn::detail

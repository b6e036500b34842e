// Walking a module's state (parameters, BatchNorm buffers) in PyTorch state-dict order under
// the reference names: save, load, list and count all go through one visitor, so the order
// is written down once per module (docs/parameters.md).
#pragma once

#include <cstdint>
#include <string>

#include "autodiff/var.hpp"
#include "core/tensor.hpp"

namespace rc::nn {

class StateVisitor {
 public:
  virtual ~StateVisitor() = default;
  virtual void param(const std::string& name, ad::Var& p) = 0;          // trainable tensor
  virtual void buffer(const std::string& name, core::Tensor& t) = 0;    // f32 buffer / constant
  virtual void count(const std::string& name, int64_t& n) = 0;          // i64 scalar buffer
};

}  // namespace rc::nn

// Finite-difference gradient checker for any function of several Vars.
//
// gradcheck(f, inputs) compares the tape's gradients of L = sum_j w_j f(inputs)_j (fixed random
// weights w, so every output element matters with a different sign and size) with central
// differences of L, evaluated in double from float32 forwards. It reports the worst element by
// normalised error and fails if any input's analytic gradient is all zeros (a vacuous check).
// It does not know about kinks: callers keep inputs away from them (ELU at 0, clamp bounds).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "autodiff/var.hpp"
#include "core/rng.hpp"

namespace rc::ad {

struct GradcheckOptions {
  // Step h_i = step * max(1, |x_i|) (then rounded to a representable float pair x_i +- h_i).
  double step = 1e-2;
  // Largest accepted normalised error |a - n| / max(|a|, |n|, scale), scale = the input's largest
  // |analytic| entry (floor 1e-3). Reasoning in gradcheck.cpp.
  double tolerance = 2e-3;
  uint64_t seed = 1234;          // for the weights w
  bool require_nonzero = true;   // every input's analytic gradient must have a nonzero entry
};

struct GradcheckResult {
  bool ok = false;
  double worst_error = 0.0;      // largest normalised error over all inputs and elements
  size_t input = 0;              // where it occurred
  int64_t index = -1;            // flat index into that input
  double analytic = 0.0, numeric = 0.0;
  std::string message;           // one line: verdict, worst element, both values
};

using GradcheckFn = std::function<Var(const std::vector<Var>&)>;

// f must be deterministic (no fresh randomness per call). Inputs are copied; f receives leaves
// that require gradients.
GradcheckResult gradcheck(const GradcheckFn& f, const std::vector<Tensor>& inputs,
                          const GradcheckOptions& options = {});

// A tensor of uniform values in [lo, hi) (test inputs).
Tensor uniform_tensor(const Shape& shape, core::Rng& rng, float lo = -1.0f, float hi = 1.0f);

}  // namespace rc::ad

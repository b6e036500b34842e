// torch.nn.BatchNorm1d over rows: x holds N rows of C channels (channel = flat index mod C).
// The encoder's EluMLP uses it over [B*nj, H] / [B*E, H]; flatBN uses it on [B, K*F] (every
// (node, feature) pair its own statistics over the batch; docs/model.md "Building blocks").
// Train: batch mean and biased variance (double sums), then the running statistics update
// (unbiased variance, momentum as the decimal 0.1); eval: running statistics. Needs N >= 2 in
// train mode. The math is kernels/batch_norm.hpp (also used by the fused GC layer).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "autodiff/var.hpp"
#include "nn/state.hpp"

namespace rc::nn {

// torch's BatchNorm1d buffers.
struct BatchNormBuffers {
  core::Tensor running_mean;    // [C]
  core::Tensor running_var;     // [C]
  int64_t num_batches_tracked = 0;
};

// rc::Error unless the buffers have `channels` entries and train mode has >= 2 rows.
void check_batch_norm_state(const BatchNormBuffers& buf, int64_t rows, int64_t channels, bool training);

// The differentiable op; `channels` = C (x.numel() must be a multiple of it).
ad::Var batch_norm(const ad::Var& x, const ad::Var& weight, const ad::Var& bias,
                   BatchNormBuffers& buf, int64_t channels, bool training, float eps,
                   double momentum);

struct BatchNorm1d {
  ad::Var weight, bias;  // [C], init 1 / 0
  BatchNormBuffers buffers;
  float eps = 1e-5f;
  double momentum = 0.1;
  BatchNorm1d() = default;
  BatchNorm1d(int64_t channels, float eps, double momentum);
  int64_t channels() const { return weight.value().numel(); }
  ad::Var forward(const ad::Var& x, bool training) {
    return batch_norm(x, weight, bias, buffers, channels(), training, eps, momentum);
  }
  void visit(StateVisitor& v, const std::string& prefix);  // weight, bias, running_*, count
};

// The shortest decimal that rounds to f, as a double (0.1f -> 0.1): torch applies such
// constants as Python floats.
double decimal_of(float f);

}  // namespace rc::nn

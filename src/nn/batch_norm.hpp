// torch.nn.BatchNorm1d over rows: x holds N rows of C channels (channel = flat index mod C).
// The encoder's EluMLP uses it over [B*nj, H] / [B*E, H]; flatBN uses it on [B, K*F] (every
// (node, feature) pair its own statistics over the batch; SPEC "flatBN").
// Train: batch mean and biased variance (double sums), then the running statistics update
// (unbiased variance, momentum as the decimal 0.1); eval: running statistics. Needs N >= 2 in
// train mode. The raw kernels are exposed for the fused GraphConv+flatBN+tanh layer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "autodiff/ops.hpp"
#include "autodiff/var.hpp"
#include "nn/state.hpp"

namespace rc::nn {

using ad::BatchNormBuffers;

// Forward on raw rows. Writes xhat (normalised input) and y = xhat * weight + bias, and the
// per-channel 1/sqrt(var + eps) into invstd; in train mode updates `buf`.
void batch_norm_forward(const float* x, int64_t rows, int64_t channels, const float* weight,
                        const float* bias, BatchNormBuffers& buf, bool training, float eps,
                        double momentum, float* xhat, float* y, float* invstd);
// Backward: dx = (or +=, if accumulate) d/dx; dweight += sum dy xhat; dbias += sum dy.
// Any of dx / dweight / dbias may be null.
void batch_norm_backward(const float* dy, const float* xhat, const float* invstd,
                         const float* weight, int64_t rows, int64_t channels, bool training,
                         float* dx, bool accumulate, float* dweight, float* dbias);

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

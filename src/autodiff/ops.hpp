// Every differentiable operation of the project, declared in one place (the implementations are
// grouped by family: ops_linalg.cpp, ops_elementwise.cpp, ops_reduce.cpp, ops_shape.cpp,
// ops_index.cpp, ops_norm.cpp). Shapes in PyTorch order. Shape errors are rc::Error naming the
// op and the shapes. Each op's backward sits next to its forward in the .cpp file.
#pragma once

#include <cstdint>
#include <vector>

#include "autodiff/var.hpp"
#include "core/rng.hpp"

namespace rc::ad {

// ---- linear algebra (ops_linalg.cpp) -----------------------------------------------------
// matmul: [M,K]x[K,N] -> [M,N]; [M,K]x[B,K,N] -> [B,M,N] (left operand shared by the batch,
// e.g. GraphConv's att [K,K] x h [B,K,F]); [B,M,K]x[K,N] -> [B,M,N] (right operand shared: one
// big GEMM); [B,M,K]x[B,K,N] -> [B,M,N].
Var matmul(const Var& a, const Var& b);
// torch.nn.Linear: y = x W^T + b; x [..., in], weight [out, in], bias [out] or undefined Var.
Var linear(const Var& x, const Var& weight, const Var& bias);

// ---- elementwise (ops_elementwise.cpp) ----------------------------------------------------
// Binary ops broadcast as numpy/torch do (align trailing dims; a dim of 1 or a missing dim
// stretches). Gradients are summed back over the broadcast dims.
Var add(const Var& a, const Var& b);
Var sub(const Var& a, const Var& b);
Var mul(const Var& a, const Var& b);
Var div(const Var& a, const Var& b);
Var add_scalar(const Var& a, float s);
Var mul_scalar(const Var& a, float s);
Var neg(const Var& a);
Var exp(const Var& a);
Var log(const Var& a);
Var tanh(const Var& a);
Var sigmoid(const Var& a);
Var elu(const Var& a, float alpha = 1.0f);    // x > 0 ? x : alpha (exp(x) - 1)
Var square(const Var& a);
Var sqrt(const Var& a);
Var clamp(const Var& a, float lo, float hi);  // gradient 1 strictly inside (lo, hi), else 0
Var detach(const Var& a);                      // same value, no gradient flows back
Var softmax(const Var& a);                     // over the last axis
Var log_softmax(const Var& a);                 // over the last axis

inline Var operator+(const Var& a, const Var& b) { return add(a, b); }
inline Var operator-(const Var& a, const Var& b) { return sub(a, b); }
inline Var operator*(const Var& a, const Var& b) { return mul(a, b); }
inline Var operator/(const Var& a, const Var& b) { return div(a, b); }

// ---- reductions (ops_reduce.cpp) ----------------------------------------------------------
// Sums accumulate in double and round once, so they are independent of blocking and threads.
Var sum(const Var& a, int axis, bool keepdim = false);
Var mean(const Var& a, int axis, bool keepdim = false);
// Variance over one axis; unbiased divides by (n - 1), biased by n.
Var var(const Var& a, int axis, bool unbiased, bool keepdim = false);
Var sum_all(const Var& a);    // -> scalar (shape {})
Var mean_all(const Var& a);   // -> scalar

// ---- shape (ops_shape.cpp) ----------------------------------------------------------------
Var reshape(const Var& a, const Shape& shape);        // one dim may be -1
Var transpose(const Var& a, int dim0, int dim1);
Var permute(const Var& a, const std::vector<int>& dims);
Var concat(const std::vector<Var>& parts, int axis);
Var slice(const Var& a, int axis, int64_t start, int64_t end);   // [start, end)
std::vector<Var> split(const Var& a, int axis, const std::vector<int64_t>& sizes);

// ---- gather / scatter (ops_index.cpp) -----------------------------------------------------
// out.select(axis, i) = a.select(axis, index[i]) (torch.index_select).
Var index_select(const Var& a, int axis, const std::vector<int64_t>& index);
// out has size `out_size` along axis; out.select(axis, index[i]) += src.select(axis, i).
Var scatter_add(const Var& src, int axis, const std::vector<int64_t>& index, int64_t out_size);
// scatter_add divided by the number of contributions to each output slot (0 where none).
Var scatter_mean(const Var& src, int axis, const std::vector<int64_t>& index, int64_t out_size);

// ---- normalisation and dropout (ops_norm.cpp) ---------------------------------------------
struct BatchNormBuffers {
  Tensor running_mean;          // [C]
  Tensor running_var;           // [C]
  int64_t num_batches_tracked = 0;
};
// torch.nn.BatchNorm1d on x [N, C]. Train: batch mean and biased variance normalise; then
// running_mean = (1-m) running_mean + m mean, running_var = (1-m) running_var + m unbiased var,
// num_batches_tracked += 1 (needs N >= 2). Eval: running statistics, no update.
Var batch_norm1d(const Var& x, const Var& weight, const Var& bias, BatchNormBuffers& buffers,
                 bool training, float momentum = 0.1f, float eps = 1e-5f);
// Inverted dropout: train multiplies by mask/(1-p) with mask ~ Bernoulli(1-p) drawn from rng in
// row-major order (one rng.uniform() per element: keep if u >= p); eval or p == 0: identity.
Var dropout(const Var& x, float p, bool training, core::Rng& rng);
// Multiplies by a given scale mask (same shape as x), for injected masks in golden tests.
Var dropout_with_mask(const Var& x, const Tensor& scale_mask);

}  // namespace rc::ad

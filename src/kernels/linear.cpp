// Linear forward/backward (see linear.hpp): one GEMM over all rows each way.
#include "kernels/linear.hpp"

#include "kernels/gemm.hpp"
#include "kernels/reduce.hpp"

namespace rc::kernels {

void linear_forward(const Exec& ex, const float* x, int64_t rows, int64_t in, int64_t out, const float* weight,
                    const float* bias, float* y) {
  GemmArgs g;  // y = x W^T
  g.trans_b = true;
  g.m = rows, g.n = out, g.k = in;
  g.a = x, g.lda = in;
  g.b = weight, g.ldb = in;
  g.c = y, g.ldc = out;
  g.bias = bias;  // + b (or nothing), added by the GEMM to each finished tile
  gemm(ex, g);
}

void linear_backward(const Exec& ex, const float* dy, const float* x, int64_t rows, int64_t in, int64_t out,
                     const float* weight, float* dx, float* dweight, float* dbias) {
  if (dx) {  // dx += dy W
    GemmArgs g;
    g.m = rows, g.n = in, g.k = out;
    g.a = dy, g.lda = out;
    g.b = weight, g.ldb = in;
    g.beta = 1.0f, g.c = dx, g.ldc = in;
    gemm(ex, g);
  }
  if (dweight) {  // dW += dy^T x
    GemmArgs g;
    g.trans_a = true;
    g.m = out, g.n = in, g.k = rows;
    g.a = dy, g.lda = out;
    g.b = x, g.ldb = in;
    g.beta = 1.0f, g.c = dweight, g.ldc = in;
    gemm(ex, g);
  }
  if (dbias) add_column_sums(ex, dy, rows, out, dbias);
}

}  // namespace rc::kernels

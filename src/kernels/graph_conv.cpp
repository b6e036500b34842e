// GraphConv forward/backward, paper Eq. 1 (see graph_conv.hpp).
#include "kernels/graph_conv.hpp"

#include "kernels/gemm.hpp"
#include "kernels/reduce.hpp"

namespace rc::kernels {

void graph_conv_forward(const Exec& ex, const float* h, int64_t batch, int64_t nodes, int64_t in, int64_t out,
                        const float* weight, const float* att, const float* bias, float* S, float* z) {
  // S = h W: [B*K, in] x [in, out]
  GemmArgs g;
  g.m = batch * nodes, g.n = out, g.k = in;
  g.a = h, g.lda = in;
  g.b = weight, g.ldb = out;
  g.c = S, g.ldc = out;
  gemm(ex, g);
  graph_conv_propagate(ex, S, batch, nodes, out, att, bias, z);
}

void graph_conv_propagate(const Exec& ex, const float* S, int64_t batch, int64_t nodes, int64_t out,
                          const float* att, const float* bias, float* z) {
  // z[b] = att S[b]: [K, K] x [K, out] per sample, att shared (stride 0)
  GemmArgs a;
  a.m = nodes, a.n = out, a.k = nodes;
  a.a = att, a.lda = nodes;
  a.b = S, a.ldb = out;
  a.c = z, a.ldc = out;
  a.bias = bias;  // + b, added by the GEMM to each finished tile
  gemm_batched(ex, a, batch, 0, nodes * out, nodes * out);
}

size_t graph_conv_forward_gemm_floats(int64_t batch, int64_t nodes, int64_t in, int64_t out, bool any_target) {
  auto floats = any_target ? gemm_scratch_floats_any_target : gemm_scratch_floats;
  const size_t hw = floats(batch * nodes, out, in), as = floats(nodes, out, nodes);
  return hw > as ? hw : as;
}

size_t graph_conv_backward_scratch(int64_t batch, int64_t nodes, int64_t out) {
  return size_t(batch * nodes * nodes + batch * nodes * out);
}

void graph_conv_backward(const Exec& ex, const float* dz, const float* h, const float* S, int64_t batch,
                         int64_t nodes, int64_t in, int64_t out, const float* weight, const float* att,
                         float* dh, bool accumulate, float* dweight, float* datt, float* dbias,
                         float* scratch) {
  const int64_t rows = batch * nodes;
  float* per = scratch;                          // [B, K, K]
  float* dS = scratch + batch * nodes * nodes;   // [B*K, out]
  if (dbias) add_column_sums(ex, dz, rows, out, dbias);
  if (datt) {
    // per-sample dz[b] S[b]^T [K, K], then summed over b in double (fixed order)
    GemmArgs g;
    g.trans_b = true;
    g.m = nodes, g.n = nodes, g.k = out;
    g.a = dz, g.lda = out;
    g.b = S, g.ldb = out;
    g.c = per, g.ldc = nodes;
    gemm_batched(ex, g, batch, nodes * out, nodes * out, nodes * nodes);
    add_column_sums(ex, per, batch, nodes * nodes, datt);
  }
  if (!dweight && !dh) return;
  // dS[b] = att^T dz[b]
  GemmArgs a;
  a.trans_a = true;
  a.m = nodes, a.n = out, a.k = nodes;
  a.a = att, a.lda = nodes;
  a.b = dz, a.ldb = out;
  a.c = dS, a.ldc = out;
  gemm_batched(ex, a, batch, 0, nodes * out, nodes * out);
  if (dweight) {  // dW += h^T dS: [in, B*K] x [B*K, out]
    GemmArgs g;
    g.trans_a = true;
    g.m = in, g.n = out, g.k = rows;
    g.a = h, g.lda = in;
    g.b = dS, g.ldb = out;
    g.beta = 1.0f, g.c = dweight, g.ldc = out;
    gemm(ex, g);
  }
  if (dh) {  // dh = dS W^T: [B*K, out] x [out, in]
    GemmArgs g;
    g.trans_b = true;
    g.m = rows, g.n = in, g.k = out;
    g.a = dS, g.lda = out;
    g.b = weight, g.ldb = out;
    g.beta = accumulate ? 1.0f : 0.0f, g.c = dh, g.ldc = in;
    gemm(ex, g);
  }
}

}  // namespace rc::kernels

// GraphConv forward/backward (see graph_conv.hpp).
#include "nn/graph_conv.hpp"

#include <cmath>
#include <vector>

#include "core/gemm.hpp"
#include "core/thread_pool.hpp"
#include "nn/op_util.hpp"
#include "nn/reduce.hpp"

namespace rc::nn {

void graph_conv_forward(const float* h, int64_t batch, int64_t nodes, int64_t in, int64_t out,
                        const float* weight, const float* att, const float* bias, float* S,
                        float* z) {
  // S = h W: [B*K, in] x [in, out]
  core::GemmArgs g;
  g.m = batch * nodes, g.n = out, g.k = in;
  g.a = h, g.lda = in;
  g.b = weight, g.ldb = out;
  g.c = S, g.ldc = out;
  core::gemm(g);
  // z[b] = att S[b]: [K, K] x [K, out] per sample, att shared (stride 0)
  core::GemmArgs a;
  a.m = nodes, a.n = out, a.k = nodes;
  a.a = att, a.lda = nodes;
  a.b = S, a.ldb = out;
  a.c = z, a.ldc = out;
  core::gemm_batched(a, batch, 0, nodes * out, nodes * out);
  const int64_t rows = batch * nodes;
  core::parallel_for(rows, 256, [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t o = 0; o < out; ++o) z[r * out + o] += bias[o];
  });
}

void graph_conv_backward(const float* dz, const float* h, const float* S, int64_t batch,
                         int64_t nodes, int64_t in, int64_t out, const float* weight,
                         const float* att, float* dh, bool accumulate, float* dweight,
                         float* datt, float* dbias) {
  const int64_t rows = batch * nodes;
  if (dbias) add_column_sums(dz, rows, out, dbias);
  if (datt) {
    // per-sample dz[b] S[b]^T [K, K], then summed over b in double (fixed order)
    float* per = detail::scratch(0, size_t(batch * nodes * nodes));
    core::GemmArgs g;
    g.trans_b = true;
    g.m = nodes, g.n = nodes, g.k = out;
    g.a = dz, g.lda = out;
    g.b = S, g.ldb = out;
    g.c = per, g.ldc = nodes;
    core::gemm_batched(g, batch, nodes * out, nodes * out, nodes * nodes);
    add_column_sums(per, batch, nodes * nodes, datt);
  }
  if (!dweight && !dh) return;
  // dS[b] = att^T dz[b]
  float* dS = detail::scratch(1, size_t(rows * out));
  core::GemmArgs a;
  a.trans_a = true;
  a.m = nodes, a.n = out, a.k = nodes;
  a.a = att, a.lda = nodes;
  a.b = dz, a.ldb = out;
  a.c = dS, a.ldc = out;
  core::gemm_batched(a, batch, 0, nodes * out, nodes * out);
  if (dweight) {  // dW += h^T dS: [in, B*K] x [B*K, out]
    core::GemmArgs g;
    g.trans_a = true;
    g.m = in, g.n = out, g.k = rows;
    g.a = h, g.lda = in;
    g.b = dS, g.ldb = out;
    g.beta = 1.0f, g.c = dweight, g.ldc = out;
    core::gemm(g);
  }
  if (dh) {  // dh = dS W^T: [B*K, out] x [out, in]
    core::GemmArgs g;
    g.trans_b = true;
    g.m = rows, g.n = in, g.k = out;
    g.a = dS, g.lda = out;
    g.b = weight, g.ldb = out;
    g.beta = accumulate ? 1.0f : 0.0f, g.c = dh, g.ldc = in;
    core::gemm(g);
  }
}

ad::Var graph_conv(const ad::Var& h, const ad::Var& weight, const ad::Var& att, const ad::Var& bias) {
  const char* op = "nn::graph_conv";
  const core::Tensor& hv = h.value();
  detail::check_ndim(hv, 3, op, "h");
  detail::check_ndim(weight.value(), 2, op, "weight");
  const int64_t B = hv.dim(0), K = hv.dim(1), in = hv.dim(2), out = weight.value().dim(1);
  detail::check_dim(weight.value().dim(0), in, op, "weight rows (in features)");
  detail::check_dim(att.value().numel(), K * K, op, "att size (K*K)");
  detail::check_dim(bias.value().numel(), out, op, "bias length");
  const bool rec = ad::needs_grad({&h, &weight, &att, &bias});
  core::Tensor z({B, K, out});
  core::Tensor S = rec ? core::Tensor({B, K, out}) : core::Tensor();
  float* sp = rec ? S.data() : detail::scratch(2, size_t(B * K * out));
  graph_conv_forward(hv.data(), B, K, in, out, weight.value().data(), att.value().data(),
                     bias.value().data(), sp, z.data());
  ad::Var result = ad::make_result(std::move(z), rec, op);
  if (!rec) return result;
  detail::NodePtr hn = h.node(), wn = weight.node(), an = att.node(), bn = bias.node(),
                  on = result.node();
  auto saved = std::make_shared<core::Tensor>(std::move(S));
  ad::tape().record([hn, wn, an, bn, on, saved, B, K, in, out]() {
    const core::Tensor* dz = detail::out_grad(on);
    if (!dz) return;
    core::Tensor* dh = detail::grad_target(hn);
    core::Tensor* dw = detail::grad_target(wn);
    core::Tensor* da = detail::grad_target(an);
    core::Tensor* db = detail::grad_target(bn);
    graph_conv_backward(dz->data(), hn->value.data(), saved->data(), B, K, in, out,
                        wn->value.data(), an->value.data(), dh ? dh->data() : nullptr, true,
                        dw ? dw->data() : nullptr, da ? da->data() : nullptr,
                        db ? db->data() : nullptr);
  });
  return result;
}

GraphConv::GraphConv(int in, int out, int nodes)
    : weight(core::Tensor({in, out}), true),
      att(core::Tensor({nodes, nodes}), true),
      bias(core::Tensor({out}), true) {}

void GraphConv::init_uniform(core::Rng& rng) {
  const double bound = 1.0 / std::sqrt(double(out()));
  for (ad::Var* p : {&weight, &att, &bias}) {
    core::Tensor& t = p->mutable_value();
    for (int64_t i = 0; i < t.numel(); ++i) t[i] = float((2.0 * rng.uniform_double() - 1.0) * bound);
  }
}

void GraphConv::visit(StateVisitor& v, const std::string& prefix) {
  v.param(prefix + "weight", weight);
  v.param(prefix + "att", att);
  v.param(prefix + "bias", bias);
}

}  // namespace rc::nn

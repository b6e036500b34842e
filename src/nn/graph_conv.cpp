// GraphConv on the tape (see graph_conv.hpp); the math is kernels/graph_conv.cpp.
#include "nn/graph_conv.hpp"

#include <cmath>
#include <vector>

#include "kernels/graph_conv.hpp"
#include "nn/op_util.hpp"
#include "nn/pool_exec.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {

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
  core::Tensor z = core::Tensor::uninit({B, K, out});  // z and S: written whole by the GEMMs (beta 0)
  // S = h W is kept for the backward (d att); without a tape it is a temporary.
  core::Tensor S = rec ? core::Tensor::uninit({B, K, out}) : core::Tensor();
  ScratchLease tmp(rec ? 0 : size_t(B * K * out));
  kernels::graph_conv_forward(pool_exec(), hv.data(), B, K, in, out, weight.value().data(), att.value().data(),
                              bias.value().data(), rec ? S.data() : tmp.data(), z.data());
  ad::Var result = ad::make_result(std::move(z), rec, op);
  if (!rec) return result;
  auto saved = core::make_recycled_shared<core::Tensor>(std::move(S));
  ad::record(result, [hn = h.node(), wn = weight.node(), an = att.node(), bn = bias.node(), saved, B, K, in,
                      out](const ad::Node& o) {
    core::Tensor* dh = ad::grad_target(hn);
    core::Tensor* dw = ad::grad_target(wn);
    core::Tensor* da = ad::grad_target(an);
    core::Tensor* db = ad::grad_target(bn);
    ScratchLease scratch(kernels::graph_conv_backward_scratch(B, K, out));
    kernels::graph_conv_backward(pool_exec(), o.grad.data(), hn->value.data(), saved->data(), B, K, in, out,
                                 wn->value.data(), an->value.data(), dh ? dh->data() : nullptr, true,
                                 dw ? dw->data() : nullptr, da ? da->data() : nullptr, db ? db->data() : nullptr,
                                 scratch.data());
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

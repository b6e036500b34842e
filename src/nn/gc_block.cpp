// The GC layer on the tape (fused kernel or composite chain) and the GC blocks (see gc_block.hpp).
#include "nn/gc_block.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "kernels/activations.hpp"
#include "kernels/batch_norm.hpp"
#include "kernels/gc_layer.hpp"
#include "kernels/graph_conv.hpp"
#include "nn/elementwise.hpp"
#include "nn/exec.hpp"
#include "nn/op_util.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {
namespace {

// What the fused layer keeps for its backward: S and invstd. Not the BN-normalised
// pre-activation xhat nor (with dropout) the tanh output y, one [B, K, b] tensor each per layer:
// the backward recomputes both from S (recompute_xhat_y), and the dropout mask from its key.
struct GcSaved {
  core::Tensor S;       // h W          [B, K, b]
  core::Tensor invstd;  // [K*b]
  bool dropped = false;
  kernels::DropoutKey drop;  // the mask's key (dropout_mask.hpp), when dropped
};

// xhat and the BN output u of the forward, again: z = att S + bias by the GraphConv kernel, then
// the BatchNorm forward kernel (batch statistics in train mode, the running ones in eval mode),
// so every value is the forward's bit for bit; with `tanh_u`, u is replaced by y = tanh(u) with
// the forward's kernel. xhat, u: [B*K*b] each; the running-statistic update goes to `scratch`
// (2 K*b floats): the layer's own statistics were updated once, in the forward.
void recompute_xhat_y(const kernels::GcLayerWeights& w, const float* S, int64_t B, int64_t K, int64_t out,
                      bool training, bool tanh_u, float* xhat, float* u, float* scratch) {
  const int64_t channels = K * out;
  float* rm = scratch;
  float* rv = scratch + channels;
  std::copy(w.running_mean, w.running_mean + channels, rm);
  std::copy(w.running_var, w.running_var + channels, rv);
  const kernels::Exec ex = pool_exec();
  kernels::graph_conv_propagate(ex, S, B, K, out, w.att, w.bias, xhat);
  kernels::batch_norm_forward(ex, xhat, B, channels, w.bn_weight, w.bn_bias, rm, rv, training, w.bn_eps,
                              w.bn_momentum, xhat, u, nullptr);
  if (tanh_u) kernels::tanh_forward(ex, u, u, B * channels);
}

}  // namespace

ad::Var gc_layer_composite(const ad::Var& h, GraphConv& gc, BatchNorm1d& bn, bool training, float p_drop,
                           core::Rng& rng) {
  ad::Var z = gc.forward(h);
  ad::Var u = batch_norm(z, bn.weight, bn.bias, bn.buffers, bn.channels(), training, bn.eps, bn.momentum);
  return nn::dropout(nn::tanh(u), p_drop, training, rng);
}

ad::Var gc_layer(const ad::Var& h, GraphConv& gc, BatchNorm1d& bn, bool training, float p_drop, core::Rng& rng,
                 LayerPath path) {
  if (path == LayerPath::Composite) return gc_layer_composite(h, gc, bn, training, p_drop, rng);
  const char* op = "nn::gc_layer";
  const core::Tensor& hv = h.value();
  detail::check_ndim(hv, 3, op, "h");
  const int64_t B = hv.dim(0), K = hv.dim(1), in = hv.dim(2), out = gc.out();
  detail::check_dim(gc.in(), in, op, "GraphConv in features");
  detail::check_dim(gc.att.value().numel(), K * K, op, "att size (K*K)");
  detail::check_dim(bn.channels(), K * out, op, "BatchNorm channels (K * out)");
  check_batch_norm_state(bn.buffers, B, K * out, training);
  const bool rec = ad::needs_grad({&h, &gc.weight, &gc.att, &gc.bias, &bn.weight, &bn.bias});
  const int64_t n = B * K * out;
  kernels::GcLayerWeights w;
  w.weight = gc.weight.value().data(), w.att = gc.att.value().data(), w.bias = gc.bias.value().data();
  w.bn_weight = bn.weight.value().data(), w.bn_bias = bn.bias.value().data();
  w.running_mean = bn.buffers.running_mean.data(), w.running_var = bn.buffers.running_var.data();
  w.bn_eps = decimal_of(bn.eps), w.bn_momentum = bn.momentum;
  const bool dropped = dropout_active(p_drop, training);
  auto saved = rec ? core::make_recycled_shared<GcSaved>() : nullptr;
  kernels::DropoutKey drop;
  if (dropped) drop = draw_dropout_key(p_drop, rng);
  // xhat is a temporary (the backward recomputes it); so is S without a tape (docs/memory.md).
  ScratchLease tmp(rec ? size_t(n) : size_t(2 * n));
  float* xhat = tmp.data();
  float* S = tmp.data() + n;
  float* invstd = nullptr;
  if (rec) {
    saved->S = core::Tensor({B, K, out});
    saved->invstd = core::Tensor({K * out});
    S = saved->S.data(), invstd = saved->invstd.data();
    saved->dropped = dropped;
    saved->drop = drop;
  }
  core::Tensor result_value({B, K, out});
  kernels::gc_layer_forward(pool_exec(), hv.data(), B, K, in, out, w, training, dropped ? &drop : nullptr, S, xhat,
                            invstd, result_value.data(), result_value.data());
  if (training) ++bn.buffers.num_batches_tracked;
  ad::Var result = ad::make_result(std::move(result_value), rec, op);
  if (!rec) return result;
  ad::record(result, [=, hn = h.node(), wn = gc.weight.node(), an = gc.att.node(), bn_ = gc.bias.node(),
                      gn = bn.weight.node(), betan = bn.bias.node()](const ad::Node& o) {
    const bool masked = saved->dropped;
    kernels::GcLayerWeights wb = w;
    wb.weight = wn->value.data(), wb.att = an->value.data(), wb.bn_weight = gn->value.data();
    kernels::GcLayerGrads g;
    auto ptr = [](core::Tensor* t) { return t ? t->data() : nullptr; };
    g.dh = ptr(ad::grad_target(hn));
    g.dweight = ptr(ad::grad_target(wn));
    g.datt = ptr(ad::grad_target(an));
    g.dbias = ptr(ad::grad_target(bn_));
    g.dbn_weight = ptr(ad::grad_target(gn));
    g.dbn_bias = ptr(ad::grad_target(betan));
    const size_t bwd_floats = kernels::gc_layer_backward_scratch(B, K, out);
    // xhat, u (the tanh output y when masked; without dropout y is the output itself) and the
    // running-statistic scratch after the kernel's own scratch
    ScratchLease scratch(bwd_floats + size_t(2 * n + 2 * K * out));
    float* xhat_back = scratch.data() + bwd_floats;
    float* y_back = xhat_back + n;
    recompute_xhat_y(wb, saved->S.data(), B, K, out, training, masked, xhat_back, y_back, y_back + n);
    kernels::gc_layer_backward(pool_exec(), o.grad.data(), masked ? &saved->drop : nullptr,
                               masked ? y_back : o.value.data(), xhat_back, saved->invstd.data(),
                               saved->S.data(), hn->value.data(), B, K, in, out, wb, training, g, scratch.data());
  });
  return result;
}

GCBlock::GCBlock(int width, int nodes, float bn_eps, double bn_momentum)
    : gc1(width, width, nodes),
      gc2(width, width, nodes),
      bn1(int64_t(nodes) * width, bn_eps, bn_momentum),
      bn2(int64_t(nodes) * width, bn_eps, bn_momentum) {}

void GCBlock::init(core::Rng& rng) {
  gc1.init_uniform(rng);
  gc2.init_uniform(rng);
}

ad::Var GCBlock::forward(const ad::Var& h, bool training, float p_drop, core::Rng& rng, LayerPath path) {
  ad::Var z = gc_layer(h, gc1, bn1, training, p_drop, rng, path);
  z = gc_layer(z, gc2, bn2, training, p_drop, rng, path);
  return nn::add(z, h);  // identity skip every two layers
}

void GCBlock::visit(StateVisitor& v, const std::string& prefix) {
  gc1.visit(v, prefix + "gc1.");
  bn1.visit(v, prefix + "bn1.");
  gc2.visit(v, prefix + "gc2.");
  bn2.visit(v, prefix + "bn2.");
}

GCStack::GCStack(int width, int nodes, float bn_eps, double bn_momentum, int count) {
  for (int i = 0; i < count; ++i) blocks.emplace_back(width, nodes, bn_eps, bn_momentum);
}

void GCStack::init(core::Rng& rng) {
  for (GCBlock& b : blocks) b.init(rng);
}

ad::Var GCStack::forward(const ad::Var& h, bool training, float p_drop, core::Rng& rng, LayerPath path) {
  ad::Var z = h;
  for (GCBlock& b : blocks) z = b.forward(z, training, p_drop, rng, path);
  return z;
}

void GCStack::visit(StateVisitor& v, const std::string& prefix) {
  for (size_t i = 0; i < blocks.size(); ++i) blocks[i].visit(v, prefix + std::to_string(i) + ".");
}

GCIn::GCIn(int in, int out, int nodes, float bn_eps, double bn_momentum)
    : gcn(in, out, nodes), bn1d(int64_t(nodes) * out, bn_eps, bn_momentum) {}

void GCIn::visit(StateVisitor& v, const std::string& prefix) {
  gcn.visit(v, prefix + "gcn.");
  bn1d.visit(v, prefix + "bn1d.");
}

}  // namespace rc::nn

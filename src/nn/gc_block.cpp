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
#include "nn/op_util.hpp"
#include "nn/pool_exec.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {
namespace {

// What the fused layer keeps for its backward: S and invstd. Not the BN-normalised
// pre-activation xhat nor (with dropout) the tanh output y, one [B, K, b] tensor each per layer:
// the backward recomputes both from S (recompute_xhat_y), and the dropout mask from its key.
struct GcSaved {
  core::Tensor S;       // h W          [B, K, b]
  core::Tensor invstd;  // [K*b]
  core::RecycledVector<double> bn_stats;  // the BatchNorm's mean and 1/std in double [2*K*b]
  bool dropped = false;
  kernels::DropoutKey drop;  // the mask's key (dropout_mask.hpp), when dropped
};

// xhat and the BN output u of the forward, again: z = att S + bias by the GraphConv kernel, then
// the normalisation with the statistics the forward's BatchNorm kernel used (`stats`, kept:
// 2 K*b doubles), so every value is the forward's bit for bit; with `tanh_u`, u is replaced by
// y = tanh(u) with the forward's kernel. xhat, u: [B*K*b] each.
void recompute_xhat_y(const kernels::GcLayerWeights& w, const float* S, const double* stats, int64_t B, int64_t K,
                      int64_t out, bool tanh_u, float* xhat, float* u) {
  const int64_t channels = K * out;
  const kernels::Exec ex = pool_exec();
  kernels::graph_conv_propagate(ex, S, B, K, out, w.att, w.bias, xhat);
  kernels::batch_norm_normalize(ex, xhat, B, channels, stats, w.bn_weight, w.bn_bias, xhat, u);
  if (tanh_u) kernels::tanh_forward(ex, u, u, B * channels);
}

// The layer's tensors for the kernels (read only) and, for train mode, the running statistics
// the kernel updates (the same buffers).
kernels::GcLayerWeights layer_weights(const GraphConv& gc, const BatchNorm1d& bn) {
  kernels::GcLayerWeights w;
  w.weight = gc.weight.value().data(), w.att = gc.att.value().data(), w.bias = gc.bias.value().data();
  w.bn_weight = bn.weight.value().data(), w.bn_bias = bn.bias.value().data();
  w.running_mean = bn.buffers.running_mean.data(), w.running_var = bn.buffers.running_var.data();
  w.bn_eps = decimal_of(bn.eps);
  return w;
}
kernels::BnRunningUpdate running_update(BatchNorm1d& bn) {
  return {bn.buffers.running_mean.data(), bn.buffers.running_var.data(), bn.momentum};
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
  const kernels::GcLayerWeights w = layer_weights(gc, bn);
  const kernels::BnRunningUpdate update = running_update(bn);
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
    saved->S = core::Tensor::uninit({B, K, out});  // these and the output: written whole by the kernels
    saved->invstd = core::Tensor::uninit({K * out});
    S = saved->S.data(), invstd = saved->invstd.data();
    saved->dropped = dropped;
    saved->drop = drop;
    saved->bn_stats.resize(size_t(2 * K * out));
  }
  core::Tensor result_value = core::Tensor::uninit({B, K, out});
  kernels::GcLayerForward f;
  f.h = hv.data(), f.batch = B, f.nodes = K, f.features_in = in, f.features_out = out, f.w = w;
  f.train = training ? &update : nullptr, f.drop = dropped ? &drop : nullptr;
  f.product = S, f.pre_activation = xhat, f.out = result_value.data();
  f.invstd = invstd, f.bn_stats = rec ? saved->bn_stats.data() : nullptr;
  kernels::gc_layer_forward(pool_exec(), f);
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
    // xhat and u (the tanh output y when masked; without dropout y is the output itself) after
    // the kernel's own scratch
    ScratchLease scratch(bwd_floats + size_t(2 * n));
    float* xhat_back = scratch.data() + bwd_floats;
    float* y_back = xhat_back + n;
    recompute_xhat_y(wb, saved->S.data(), saved->bn_stats.data(), B, K, out, masked, xhat_back, y_back);
    kernels::GcLayerBackward b;
    b.dresult = o.grad.data(), b.drop = masked ? &saved->drop : nullptr;
    b.y = masked ? y_back : o.value.data(), b.xhat = xhat_back, b.invstd = saved->invstd.data();
    b.product = saved->S.data(), b.h = hn->value.data();
    b.batch = B, b.nodes = K, b.features_in = in, b.features_out = out;
    b.w = wb, b.training = training, b.grads = g, b.scratch = scratch.data();
    kernels::gc_layer_backward(pool_exec(), b);
  });
  return result;
}

namespace {

// What the fused block keeps for its backward (docs/memory.md): per layer S and invstd and the
// mask's key. Not z1 = L1(h), the input of L2 (L2's backward needs it for dW2 = z1^T dS2): the
// backward rebuilds it from S1 while recomputing L1's xhat and y, which L1's backward needs anyway;
// nor L2's output before the skip.
struct GcBlockSaved {
  core::Tensor S1, invstd1, S2, invstd2;
  core::RecycledVector<double> bn_stats1, bn_stats2;  // each BatchNorm's mean and 1/std [2*K*F]
  bool dropped = false;
  kernels::DropoutKey drop1, drop2;
};

kernels::GcLayerGrads layer_grads(const ad::NodePtr& wn, const ad::NodePtr& an, const ad::NodePtr& bn_,
                                  const ad::NodePtr& gn, const ad::NodePtr& betan) {
  auto ptr = [](core::Tensor* t) { return t ? t->data() : nullptr; };
  kernels::GcLayerGrads g;
  g.dweight = ptr(ad::grad_target(wn));
  g.datt = ptr(ad::grad_target(an));
  g.dbias = ptr(ad::grad_target(bn_));
  g.dbn_weight = ptr(ad::grad_target(gn));
  g.dbn_bias = ptr(ad::grad_target(betan));
  return g;
}

}  // namespace

ad::Var gc_block_fused(const ad::Var& h, GCBlock& blk, bool training, float p_drop, core::Rng& rng) {
  const char* op = "nn::gc_block";
  const core::Tensor& hv = h.value();
  detail::check_ndim(hv, 3, op, "h");
  const int64_t B = hv.dim(0), K = hv.dim(1), F = hv.dim(2);
  detail::check_dim(blk.gc1.in(), F, op, "gc1 in features");
  detail::check_dim(blk.gc1.out(), F, op, "gc1 out features (the skip needs in == out)");
  detail::check_dim(blk.gc2.in(), F, op, "gc2 in features");
  detail::check_dim(blk.gc2.out(), F, op, "gc2 out features (the skip needs in == out)");
  detail::check_dim(blk.gc1.att.value().numel(), K * K, op, "gc1 att size (K*K)");
  detail::check_dim(blk.gc2.att.value().numel(), K * K, op, "gc2 att size (K*K)");
  detail::check_dim(blk.bn1.channels(), K * F, op, "bn1 channels (K * out)");
  detail::check_dim(blk.bn2.channels(), K * F, op, "bn2 channels (K * out)");
  check_batch_norm_state(blk.bn1.buffers, B, K * F, training);
  check_batch_norm_state(blk.bn2.buffers, B, K * F, training);
  const bool rec = ad::needs_grad({&h, &blk.gc1.weight, &blk.gc1.att, &blk.gc1.bias, &blk.bn1.weight,
                                   &blk.bn1.bias, &blk.gc2.weight, &blk.gc2.att, &blk.gc2.bias, &blk.bn2.weight,
                                   &blk.bn2.bias});
  const int64_t n = B * K * F;
  const kernels::GcLayerWeights w1 = layer_weights(blk.gc1, blk.bn1), w2 = layer_weights(blk.gc2, blk.bn2);
  const kernels::BnRunningUpdate update1 = running_update(blk.bn1), update2 = running_update(blk.bn2);
  const bool dropped = dropout_active(p_drop, training);
  kernels::DropoutKey drop1, drop2;  // drawn in the layers' order, as two gc_layer calls draw them
  if (dropped) drop1 = draw_dropout_key(p_drop, rng), drop2 = draw_dropout_key(p_drop, rng);
  auto saved = rec ? core::make_recycled_shared<GcBlockSaved>() : nullptr;
  // z1, xhat (either layer's) and, without a tape, S are temporaries
  ScratchLease tmp(rec ? size_t(2 * n) : size_t(3 * n));
  float* z1 = tmp.data();
  float* xhat = tmp.data() + n;
  float* S1 = rec ? nullptr : tmp.data() + 2 * n;
  float* S2 = S1;
  float* invstd1 = nullptr, * invstd2 = nullptr;
  if (rec) {
    saved->S1 = core::Tensor::uninit({B, K, F}), saved->S2 = core::Tensor::uninit({B, K, F});  // written whole by the kernels
    saved->invstd1 = core::Tensor::uninit({K * F}), saved->invstd2 = core::Tensor::uninit({K * F});
    S1 = saved->S1.data(), S2 = saved->S2.data();
    invstd1 = saved->invstd1.data(), invstd2 = saved->invstd2.data();
    saved->dropped = dropped, saved->drop1 = drop1, saved->drop2 = drop2;
    saved->bn_stats1.resize(size_t(2 * K * F)), saved->bn_stats2.resize(size_t(2 * K * F));
  }
  core::Tensor out = core::Tensor::uninit({B, K, F});
  const kernels::Exec ex = pool_exec();
  kernels::GcLayerForward f1;  // L1: h -> z1
  f1.h = hv.data(), f1.batch = B, f1.nodes = K, f1.features_in = F, f1.features_out = F, f1.w = w1;
  f1.train = training ? &update1 : nullptr, f1.drop = dropped ? &drop1 : nullptr;
  f1.product = S1, f1.pre_activation = xhat, f1.out = z1;
  f1.invstd = invstd1, f1.bn_stats = rec ? saved->bn_stats1.data() : nullptr;
  kernels::gc_layer_forward(ex, f1);
  if (training) ++blk.bn1.buffers.num_batches_tracked;
  kernels::GcLayerForward f2 = f1;  // L2: z1 -> out
  f2.h = z1, f2.w = w2, f2.train = training ? &update2 : nullptr, f2.drop = dropped ? &drop2 : nullptr;
  f2.product = S2, f2.out = out.data();
  f2.invstd = invstd2, f2.bn_stats = rec ? saved->bn_stats2.data() : nullptr;
  kernels::gc_layer_forward(ex, f2);
  if (training) ++blk.bn2.buffers.num_batches_tracked;
  kernels::add_forward(ex, out.data(), hv.data(), out.data(), n);  // z2 + h, as nn::add(z2, h)
  ad::Var result = ad::make_result(std::move(out), rec, op);
  if (!rec) return result;
  ad::record(result, [=, hn = h.node(), w1n = blk.gc1.weight.node(), a1n = blk.gc1.att.node(),
                      b1n = blk.gc1.bias.node(), g1n = blk.bn1.weight.node(), beta1n = blk.bn1.bias.node(),
                      w2n = blk.gc2.weight.node(), a2n = blk.gc2.att.node(), b2n = blk.gc2.bias.node(),
                      g2n = blk.bn2.weight.node(), beta2n = blk.bn2.bias.node()](const ad::Node& o) {
    // The skip's gradient first, as nn::add's backward runs before the layers' on the composite path
    if (ad::wants_grad(hn)) hn->accumulate_grad(o.grad);
    const kernels::Exec bex = pool_exec();
    kernels::GcLayerWeights v1 = w1, v2 = w2;
    v1.weight = w1n->value.data(), v1.att = a1n->value.data(), v1.bn_weight = g1n->value.data();
    v2.weight = w2n->value.data(), v2.att = a2n->value.data(), v2.bn_weight = g2n->value.data();
    const bool masked = saved->dropped;
    const size_t bwd_floats = kernels::gc_layer_backward_scratch(B, K, F);
    ScratchLease scratch(bwd_floats + size_t(6 * n));
    float* xhat1 = scratch.data() + bwd_floats;
    float* y1 = xhat1 + n;
    float* zin = y1 + n;  // z1, the input of L2
    float* xhat2 = zin + n;
    float* y2 = xhat2 + n;
    float* dz1 = y2 + n;
    recompute_xhat_y(v1, saved->S1.data(), saved->bn_stats1.data(), B, K, F, true, xhat1, y1);
    if (masked)
      kernels::dropout_apply(bex, saved->drop1, y1, zin, n);
    else
      std::copy(y1, y1 + n, zin);
    recompute_xhat_y(v2, saved->S2.data(), saved->bn_stats2.data(), B, K, F, true, xhat2, y2);
    kernels::for_range(bex, n, int64_t(1) << 14, [&](int64_t b, int64_t e) { std::fill(dz1 + b, dz1 + e, 0.0f); });
    kernels::GcLayerGrads g2 = layer_grads(w2n, a2n, b2n, g2n, beta2n);
    g2.dh = dz1;
    kernels::GcLayerBackward b2;  // L2: its input is z1
    b2.dresult = o.grad.data(), b2.drop = masked ? &saved->drop2 : nullptr;
    b2.y = y2, b2.xhat = xhat2, b2.invstd = saved->invstd2.data(), b2.product = saved->S2.data(), b2.h = zin;
    b2.batch = B, b2.nodes = K, b2.features_in = F, b2.features_out = F;
    b2.w = v2, b2.training = training, b2.grads = g2, b2.scratch = scratch.data();
    kernels::gc_layer_backward(bex, b2);
    kernels::GcLayerGrads g1 = layer_grads(w1n, a1n, b1n, g1n, beta1n);
    core::Tensor* dh = ad::grad_target(hn);
    g1.dh = dh ? dh->data() : nullptr;
    kernels::GcLayerBackward b1 = b2;  // L1: from dz1 to the block's input h
    b1.dresult = dz1, b1.drop = masked ? &saved->drop1 : nullptr;
    b1.y = y1, b1.xhat = xhat1, b1.invstd = saved->invstd1.data(), b1.product = saved->S1.data();
    b1.h = hn->value.data(), b1.w = v1, b1.grads = g1;
    kernels::gc_layer_backward(bex, b1);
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
  if (path == LayerPath::Fused) return gc_block_fused(h, *this, training, p_drop, rng);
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

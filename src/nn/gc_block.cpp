// Fused GraphConv + flatBN + tanh + dropout layer and the GC blocks (see gc_block.hpp).
#include "nn/gc_block.hpp"

#include <atomic>
#include <cmath>
#include <memory>

#include "core/thread_pool.hpp"
#include "nn/elementwise.hpp"
#include "nn/op_util.hpp"

namespace rc::nn {
namespace {
std::atomic<bool> g_fused{true};
constexpr int64_t kGrain = 1 << 14;

// What the fused layer keeps for its backward.
struct GcSaved {
  core::Tensor S;       // h W          [B, K, b]
  core::Tensor xhat;    // BN-normalised pre-activation
  core::Tensor invstd;  // [K*b]
  core::Tensor y;       // tanh output (only when dropout is active; else the output itself)
  core::Tensor mask;    // dropout scale mask (empty = identity)
};
}  // namespace

void set_fused_gc_layer(bool on) { g_fused = on; }
bool fused_gc_layer() { return g_fused; }

ad::Var gc_layer_composite(const ad::Var& h, GraphConv& gc, BatchNorm1d& bn, bool training,
                           float p_drop, core::Rng& rng) {
  ad::Var z = gc.forward(h);
  ad::Var u = batch_norm(z, bn.weight, bn.bias, bn.buffers, bn.channels(), training, bn.eps, bn.momentum);
  return nn::dropout(nn::tanh(u), p_drop, training, rng);
}

ad::Var gc_layer(const ad::Var& h, GraphConv& gc, BatchNorm1d& bn, bool training, float p_drop,
                 core::Rng& rng) {
  if (!g_fused) return gc_layer_composite(h, gc, bn, training, p_drop, rng);
  const char* op = "nn::gc_layer";
  const core::Tensor& hv = h.value();
  detail::check_ndim(hv, 3, op, "h");
  const int64_t B = hv.dim(0), K = hv.dim(1), in = hv.dim(2), out = gc.out();
  detail::check_dim(gc.in(), in, op, "GraphConv in features");
  detail::check_dim(gc.att.value().numel(), K * K, op, "att size (K*K)");
  detail::check_dim(bn.channels(), K * out, op, "BatchNorm channels (K * out)");
  const bool rec = ad::needs_grad({&h, &gc.weight, &gc.att, &gc.bias, &bn.weight, &bn.bias});
  const int64_t n = B * K * out;
  auto saved = rec ? std::make_shared<GcSaved>() : nullptr;
  float* S;
  float* xhat;
  float* invstd;
  if (rec) {
    saved->S = core::Tensor({B, K, out});
    saved->xhat = core::Tensor({B, K, out});
    saved->invstd = core::Tensor({K * out});
    S = saved->S.data(), xhat = saved->xhat.data(), invstd = saved->invstd.data();
  } else {
    S = detail::scratch(3, size_t(n));
    xhat = detail::scratch(4, size_t(n));
    invstd = detail::scratch(5, size_t(K * out));
  }
  core::Tensor y({B, K, out});
  // Eq. 1: z = att (h W) + bias, written into xhat's buffer and normalised there in place
  graph_conv_forward(hv.data(), B, K, in, out, gc.weight.value().data(), gc.att.value().data(),
                     gc.bias.value().data(), S, xhat);
  // flatBN over the B rows of K*out columns, then tanh
  batch_norm_forward(xhat, B, K * out, bn.weight.value().data(), bn.bias.value().data(),
                     bn.buffers, training, bn.eps, bn.momentum, xhat, y.data(), invstd);
  float* py = y.data();
  core::parallel_for(n, kGrain, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) py[i] = std::tanh(py[i]);
  });
  core::Tensor mask = dropout_mask(y.shape(), p_drop, training, rng);
  core::Tensor result_value;
  if (mask.numel() != 0) {
    result_value = core::Tensor(y.shape());
    const float* pm = mask.data();
    float* pr = result_value.data();
    core::parallel_for(n, kGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) pr[i] = py[i] * pm[i];
    });
    if (rec) saved->y = std::move(y), saved->mask = std::move(mask);
  } else {
    result_value = std::move(y);
  }
  ad::Var result = ad::make_result(std::move(result_value), rec, op);
  if (!rec) return result;
  detail::NodePtr hn = h.node(), wn = gc.weight.node(), an = gc.att.node(), bn_ = gc.bias.node(),
                  gn = bn.weight.node(), betan = bn.bias.node(), on = result.node();
  ad::tape().record([=]() {
    const core::Tensor* dout = detail::out_grad(on);
    if (!dout) return;
    const bool dropped = saved->mask.numel() != 0;
    const float* yv = dropped ? saved->y.data() : on->value.data();
    const float* d = dout->data();
    const float* pm = dropped ? saved->mask.data() : nullptr;
    // d tanh: du = dy (1 - y^2), dy = dout * mask
    float* du = detail::scratch(6, size_t(n));
    core::parallel_for(n, kGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        const float dy = dropped ? d[i] * pm[i] : d[i];
        du[i] = dy * (1.0f - yv[i] * yv[i]);
      }
    });
    core::Tensor* dgamma = detail::grad_target(gn);
    core::Tensor* dbeta = detail::grad_target(betan);
    float* dz = detail::scratch(7, size_t(n));
    batch_norm_backward(du, saved->xhat.data(), saved->invstd.data(), gn->value.data(), B, K * out,
                        training, dz, false, dgamma ? dgamma->data() : nullptr,
                        dbeta ? dbeta->data() : nullptr);
    core::Tensor* dh = detail::grad_target(hn);
    core::Tensor* dw = detail::grad_target(wn);
    core::Tensor* da = detail::grad_target(an);
    core::Tensor* db = detail::grad_target(bn_);
    graph_conv_backward(dz, hn->value.data(), saved->S.data(), B, K, in, out, wn->value.data(),
                        an->value.data(), dh ? dh->data() : nullptr, true, dw ? dw->data() : nullptr,
                        da ? da->data() : nullptr, db ? db->data() : nullptr);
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

ad::Var GCBlock::forward(const ad::Var& h, bool training, float p_drop, core::Rng& rng) {
  ad::Var z = gc_layer(h, gc1, bn1, training, p_drop, rng);
  z = gc_layer(z, gc2, bn2, training, p_drop, rng);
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

ad::Var GCStack::forward(const ad::Var& h, bool training, float p_drop, core::Rng& rng) {
  ad::Var z = h;
  for (GCBlock& b : blocks) z = b.forward(z, training, p_drop, rng);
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

// Joint graph indexing and the encoder's message-passing ops on the tape (see joint_graph.hpp);
// the math is kernels/message_passing.cpp.
#include "model/joint_graph.hpp"

#include <cstring>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "nn/pool_exec.hpp"

namespace rc::model {

JointGraph::JointGraph(int num_joints) : nj(num_joints) {
  if (nj < 2) rc::fail("JointGraph: need at least 2 joints, got " + std::to_string(nj));
  for (int i = 0; i < nj; ++i)
    for (int j = 0; j < nj; ++j)
      if (i != j) {
        send.push_back(i);
        recv.push_back(j);
      }
}

int64_t JointGraph::edge(int i, int j) const {
  RC_ASSERT(i != j && i >= 0 && j >= 0 && i < nj && j < nj, "JointGraph::edge: bad joint pair");
  return int64_t(i) * (nj - 1) + (j < i ? j : j - 1);
}

core::Tensor JointGraph::edge2node_mat() const {
  core::Tensor m({nj, edges()}, 0.0f);
  for (int e = 0; e < edges(); ++e) m[recv[size_t(e)] * edges() + e] = 1.0f;
  return m;
}

kernels::EdgeList JointGraph::edge_list() const {
  kernels::EdgeList e;
  e.send = send.data(), e.recv = recv.data(), e.edges = edges(), e.nodes = nj;
  return e;
}

int64_t node2edge_extra_width(const JointGraph& g, const ad::Var& h, const ad::Var& extra, const char* op) {
  const core::Tensor& hv = h.value();
  if (hv.ndim() != 3 || hv.dim(1) != g.nj)
    rc::fail(std::string(op) + ": h must be [B, " + std::to_string(g.nj) + ", H], got " + core::shape_str(hv.shape()));
  if (!extra.defined()) return 0;
  const core::Shape want{hv.dim(0), g.edges(), extra.dim(-1)};
  if (extra.shape() != want)  // the message is built only on failure: a step makes no heap call
    rc::fail(std::string(op) + " (extra edge feature): shape mismatch: " + core::shape_str(extra.shape()) + " vs " +
             core::shape_str(want));
  return extra.dim(2);
}

ad::Var node2edge(const JointGraph& g, const ad::Var& h, const ad::Var& extra) {
  const int64_t X = node2edge_extra_width(g, h, extra, "node2edge");
  const core::Tensor& hv = h.value();
  const int64_t B = hv.dim(0), H = hv.dim(2), E = g.edges();
  core::Tensor out = core::Tensor::uninit({B, E, 2 * H + X});  // every row copied whole
  kernels::node2edge_forward(nn::pool_exec(), g.edge_list(), hv.data(), B, H, X ? extra.value().data() : nullptr, X,
                             out.data());
  const bool rec = ad::needs_grad({&h, &extra});
  ad::Var result = ad::make_result(std::move(out), rec, "model::node2edge");
  if (!rec) return result;
  auto gp = core::make_recycled_shared<JointGraph>(g);
  ad::record(result, [hn = h.node(), xn = extra.defined() ? extra.node() : nullptr, gp, B, H, X,
                      E](const ad::Node& o) {
    // Each node gathers 2 (nj - 1) edge rows: summed from zero, then added to its gradient.
    core::Tensor dh = ad::wants_grad(hn) ? core::Tensor({B, gp->nj, H}) : core::Tensor();
    core::Tensor dx = ad::wants_grad(xn) ? core::Tensor({B, E, X}) : core::Tensor();
    kernels::node2edge_backward(nn::pool_exec(), gp->edge_list(), o.grad.data(), B, H, X,
                                dh.numel() ? dh.data() : nullptr, dx.numel() ? dx.data() : nullptr);
    if (dh.numel()) ad::give_grad(hn, std::move(dh));
    if (dx.numel()) ad::give_grad(xn, std::move(dx));
  });
  return result;
}

ad::Var edge2node(const JointGraph& g, const ad::Var& e) {
  const core::Tensor& ev = e.value();
  if (ev.ndim() != 3 || ev.dim(1) != g.edges())
    rc::fail("edge2node: e must be [B, " + std::to_string(g.edges()) + ", H], got " + core::shape_str(ev.shape()));
  const int64_t B = ev.dim(0), H = ev.dim(2);
  core::Tensor out = core::Tensor::uninit({B, g.nj, H});  // zeroed and summed by the kernel
  kernels::edge2node_forward(nn::pool_exec(), g.edge_list(), ev.data(), B, H, out.data());
  const bool rec = ad::needs_grad({&e});
  ad::Var result = ad::make_result(std::move(out), rec, "model::edge2node");
  if (!rec) return result;
  auto gp = core::make_recycled_shared<JointGraph>(g);
  ad::record(result, [en = e.node(), gp, B, H](const ad::Node& o) {
    core::Tensor de(en->value.shape());
    kernels::edge2node_backward(nn::pool_exec(), gp->edge_list(), o.grad.data(), B, H, de.data());
    ad::give_grad(en, std::move(de));
  });
  return result;
}

}  // namespace rc::model

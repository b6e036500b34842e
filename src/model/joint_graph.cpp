// Joint graph indexing and the encoder's message-passing ops (see joint_graph.hpp).
#include "model/joint_graph.hpp"

#include <cstring>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/thread_pool.hpp"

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

ad::Var node2edge(const JointGraph& g, const ad::Var& h, const ad::Var& extra) {
  const core::Tensor& hv = h.value();
  if (hv.ndim() != 3 || hv.dim(1) != g.nj)
    rc::fail("node2edge: h must be [B, " + std::to_string(g.nj) + ", H], got " + core::shape_str(hv.shape()));
  const int64_t B = hv.dim(0), H = hv.dim(2), E = g.edges();
  int64_t X = 0;
  if (extra.defined()) {
    const core::Shape want{B, E, extra.dim(-1)};
    core::check_same_shape(extra.shape(), want, "node2edge (extra edge feature)");
    X = extra.dim(2);
  }
  const int64_t W = 2 * H + X;
  core::Tensor out({B, E, W});
  core::parallel_for(B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b)
      for (int64_t e = 0; e < E; ++e) {
        float* row = out.data() + (b * E + e) * W;
        std::memcpy(row, hv.data() + (b * g.nj + g.send[size_t(e)]) * H, sizeof(float) * size_t(H));
        std::memcpy(row + H, hv.data() + (b * g.nj + g.recv[size_t(e)]) * H, sizeof(float) * size_t(H));
        if (X) std::memcpy(row + 2 * H, extra.value().data() + (b * E + e) * X, sizeof(float) * size_t(X));
      }
  });
  const bool rec = ad::needs_grad({&h, &extra});
  ad::Var result = ad::make_result(std::move(out), rec, "model::node2edge");
  if (!rec) return result;
  auto hn = h.node(), xn = extra.defined() ? extra.node() : nullptr, on = result.node();
  auto gp = std::make_shared<JointGraph>(g);
  ad::tape().record([hn, xn, on, gp, B, H, X, E, W]() {
    if (!on->has_grad()) return;
    const float* d = on->grad.data();
    const int nj = gp->nj;
    if (hn->requires_grad) {
      core::Tensor dh({B, nj, H});
      core::parallel_for(B, 1, [&](int64_t b0, int64_t b1) {
        for (int64_t b = b0; b < b1; ++b)
          for (int64_t e = 0; e < E; ++e) {
            const float* row = d + (b * E + e) * W;
            float* ds = dh.data() + (b * nj + gp->send[size_t(e)]) * H;
            float* dr = dh.data() + (b * nj + gp->recv[size_t(e)]) * H;
            for (int64_t k = 0; k < H; ++k) ds[k] += row[k];
            for (int64_t k = 0; k < H; ++k) dr[k] += row[H + k];
          }
      });
      hn->accumulate_grad(std::move(dh));
    }
    if (xn && xn->requires_grad) {
      core::Tensor dx({B, E, X});
      for (int64_t r = 0; r < B * E; ++r)
        std::memcpy(dx.data() + r * X, d + r * W + 2 * H, sizeof(float) * size_t(X));
      xn->accumulate_grad(std::move(dx));
    }
  });
  return result;
}

ad::Var edge2node(const JointGraph& g, const ad::Var& e) {
  const core::Tensor& ev = e.value();
  if (ev.ndim() != 3 || ev.dim(1) != g.edges())
    rc::fail("edge2node: e must be [B, " + std::to_string(g.edges()) + ", H], got " + core::shape_str(ev.shape()));
  const int64_t B = ev.dim(0), H = ev.dim(2), E = g.edges();
  const int nj = g.nj;
  const float denom = float(nj - 1);
  core::Tensor out({B, nj, H});
  core::parallel_for(B, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      float* ob = out.data() + b * nj * H;
      for (int64_t k = 0; k < E; ++k) {  // increasing e: the row order of edge2node_mat @ e
        const float* row = ev.data() + (b * E + k) * H;
        float* dst = ob + g.recv[size_t(k)] * H;
        for (int64_t c = 0; c < H; ++c) dst[c] += row[c];
      }
      for (int64_t i = 0; i < nj * H; ++i) ob[i] /= denom;
    }
  });
  const bool rec = ad::needs_grad({&e});
  ad::Var result = ad::make_result(std::move(out), rec, "model::edge2node");
  if (!rec) return result;
  auto en = e.node(), on = result.node();
  auto recv = std::make_shared<std::vector<int64_t>>(g.recv);
  ad::tape().record([en, on, recv, B, H, E, nj, denom]() {
    if (!on->has_grad()) return;
    core::Tensor de({B, E, H});
    const float* d = on->grad.data();
    for (int64_t b = 0; b < B; ++b)
      for (int64_t k = 0; k < E; ++k) {
        const float* src = d + (b * nj + (*recv)[size_t(k)]) * H;
        float* dst = de.data() + (b * E + k) * H;
        for (int64_t c = 0; c < H; ++c) dst[c] = src[c] / denom;
      }
    en->accumulate_grad(std::move(de));
  });
  return result;
}

}  // namespace rc::model

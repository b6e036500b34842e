// node2edge + Linear + ELU as one op (see edge_linear.hpp); the math is kernels::node2edge_rows,
// kernels::linear_forward / linear_backward and the ELU kernels.
#include "model/edge_linear.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "kernels/activations.hpp"
#include "kernels/linear.hpp"
#include "kernels/message_passing.hpp"
#include "nn/pool_exec.hpp"
#include "nn/scratch.hpp"

namespace rc::model {

ad::Var node2edge_linear_elu(const JointGraph& g, const ad::Var& h, const ad::Var& extra, const nn::Linear& l,
                             int64_t chunk_rows) {
  const char* op = "model::node2edge_linear_elu";
  if (chunk_rows <= 0 || chunk_rows % 256 != 0)
    rc::fail(std::string(op) + ": chunk_rows must be a positive multiple of 256, got " + std::to_string(chunk_rows));
  const int64_t X = node2edge_extra_width(g, h, extra, op);
  const core::Tensor& hv = h.value();
  const int64_t B = hv.dim(0), H = hv.dim(2), E = g.edges(), in = 2 * H + X, rows = B * E;
  const core::Tensor& w = l.weight.value();
  if (w.ndim() != 2 || w.dim(1) != in)
    rc::fail(std::string(op) + ": weight must be [out, " + std::to_string(in) + "], got " + core::shape_str(w.shape()));
  const int64_t out = w.dim(0);
  if (l.bias.value().numel() != out)
    rc::fail(std::string(op) + ": bias length is " + std::to_string(l.bias.value().numel()) + ", expected " +
             std::to_string(out));
  const kernels::Exec ex = nn::pool_exec();
  const kernels::EdgeList edges = g.edge_list();
  const float* xp = X ? extra.value().data() : nullptr;

  core::Tensor y = core::Tensor::uninit({B, E, out});  // written whole, chunk by chunk
  {
    nn::ScratchLease x(size_t(std::min(chunk_rows, rows) * in));
    for (int64_t r0 = 0; r0 < rows; r0 += chunk_rows) {
      const int64_t r1 = std::min(rows, r0 + chunk_rows);
      kernels::node2edge_rows(ex, edges, hv.data(), H, xp, X, r0, r1, x.data());
      kernels::linear_forward(ex, x.data(), r1 - r0, in, out, w.data(), l.bias.value().data(), y.data() + r0 * out);
    }
  }
  kernels::elu_forward(ex, y.data(), y.data(), y.numel());  // in place, as nn::linear_elu

  const bool rec = ad::needs_grad({&h, &extra, &l.weight, &l.bias});
  ad::Var result = ad::make_result(std::move(y), rec, op);
  if (!rec) return result;
  auto gp = core::make_recycled_shared<JointGraph>(g);
  ad::record(result, [hn = h.node(), xn = extra.defined() ? extra.node() : nullptr, wn = l.weight.node(),
                      bn = l.bias.node(), gp, B, H, X, E, in, out, rows, chunk_rows](const ad::Node& o) {
    const kernels::Exec ex = nn::pool_exec();
    const kernels::EdgeList edges = gp->edge_list();
    const float* xp = xn ? xn->value.data() : nullptr;
    core::Tensor* dw = ad::grad_target(wn);
    core::Tensor* db = ad::grad_target(bn);
    // as model::node2edge's backward: each node's sum starts from zero, then goes to its gradient
    core::Tensor dh = ad::wants_grad(hn) ? core::Tensor({B, gp->nj, H}) : core::Tensor();
    core::Tensor dextra = ad::wants_grad(xn) ? core::Tensor({B, E, X}) : core::Tensor();
    const bool want_dx = dh.numel() || dextra.numel();
    const int64_t chunk = std::min(chunk_rows, rows);
    // The chunk buffers first, then d pre-activation: a lease that fits the stack's current block
    // does not make it grow another.
    nn::ScratchLease x(dw ? size_t(chunk * in) : 0), dx(want_dx ? size_t(chunk * in) : 0);
    nn::ScratchLease dz(size_t(o.grad.numel()));
    kernels::elu_backward(ex, o.grad.data(), o.value.data(), dz.data(), false, o.grad.numel());
    if (db) kernels::linear_backward(ex, dz.data(), nullptr, rows, in, out, nullptr, nullptr, nullptr, db->data());
    for (int64_t r0 = 0; r0 < rows; r0 += chunk_rows) {
      const int64_t r1 = std::min(rows, r0 + chunk_rows), n = r1 - r0;
      const float* dzc = dz.data() + r0 * out;
      if (dw) {  // dW += dz^T x over this chunk's rows: the next K blocks of the whole product
        kernels::node2edge_rows(ex, edges, hn->value.data(), H, xp, X, r0, r1, x.data());
        kernels::linear_backward(ex, dzc, x.data(), n, in, out, nullptr, nullptr, dw->data(), nullptr);
      }
      if (want_dx) {  // dx = 0 + dz W (the composite's zeroed gradient), scattered to nodes and extra
        core::fill_values(dx.data(), n * in, 0.0f);
        kernels::linear_backward(ex, dzc, nullptr, n, in, out, wn->value.data(), dx.data(), nullptr, nullptr);
        kernels::node2edge_rows_backward(ex, edges, dx.data(), H, X, r0, r1, dh.numel() ? dh.data() : nullptr,
                                         dextra.numel() ? dextra.data() : nullptr);
      }
    }
    if (dh.numel()) ad::give_grad(hn, std::move(dh));
    if (dextra.numel()) ad::give_grad(xn, std::move(dextra));
  });
  return result;
}

}  // namespace rc::model

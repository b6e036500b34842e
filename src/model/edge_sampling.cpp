// Gumbel-softmax and the relation matrix (see edge_sampling.hpp).
#include "model/edge_sampling.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "kernels/dropout_mask.hpp"
#include "kernels/edge_sampling.hpp"
#include "nn/pool_exec.hpp"

namespace rc::model {

core::Tensor draw_gumbel(const core::Shape& shape, core::Rng& rng, double eps) {
  core::Tensor g(shape);
  const uint64_t key = rng.next_u64();
  float* v = g.data();
  kernels::for_range(nn::pool_exec(), g.numel(), int64_t(1) << 12, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) v[i] = core::Rng::gumbel_of_uniform(kernels::counter_uniform(key, i), eps);
  });
  return g;
}

core::Tensor gumbel_softmax(const core::Tensor& logits, const core::Tensor& noise, float tau, bool hard) {
  core::check_same_shape(logits.shape(), noise.shape(), "gumbel_softmax (logits vs noise)");
  if (!(tau > 0.0f)) rc::fail("gumbel_softmax: tau must be > 0, got " + std::to_string(tau));
  const int64_t types = logits.dim(-1), rows = logits.numel() / types;
  core::Tensor out(logits.shape());
  kernels::gumbel_softmax_forward(logits.data(), noise.data(), rows, types, tau, hard, out.data());
  return out;
}

core::Tensor relation_matrix(const JointGraph& g, const core::Tensor& edges) {
  if (edges.ndim() != 3 || edges.dim(1) != g.edges())
    rc::fail("relation_matrix: edges must be [B, " + std::to_string(g.edges()) + ", types], got " +
             core::shape_str(edges.shape()));
  const int64_t B = edges.dim(0), types = edges.dim(2);
  core::Tensor rel({B, g.nj, g.nj});
  kernels::relation_matrix_forward(g.edge_list(), edges.data(), B, types, rel.data());
  return rel;
}

}  // namespace rc::model

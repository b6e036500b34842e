// Gumbel-softmax and the relation matrix (see edge_sampling.hpp).
#include "model/edge_sampling.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace rc::model {

core::Tensor draw_gumbel(const core::Shape& shape, core::Rng& rng, double eps) {
  core::Tensor g(shape);
  for (int64_t i = 0; i < g.numel(); ++i) g[i] = rng.gumbel(eps);
  return g;
}

core::Tensor gumbel_softmax(const core::Tensor& logits, const core::Tensor& noise, float tau, bool hard) {
  core::check_same_shape(logits.shape(), noise.shape(), "gumbel_softmax (logits vs noise)");
  if (!(tau > 0.0f)) rc::fail("gumbel_softmax: tau must be > 0, got " + std::to_string(tau));
  const int64_t types = logits.dim(-1), rows = logits.numel() / types;
  core::Tensor out(logits.shape());
  std::vector<float> z(static_cast<size_t>(types));
  for (int64_t r = 0; r < rows; ++r) {
    const float* l = logits.data() + r * types;
    const float* g = noise.data() + r * types;
    float* o = out.data() + r * types;
    float mx = -INFINITY;
    for (int64_t k = 0; k < types; ++k) {
      z[size_t(k)] = (l[k] + g[k]) / tau;  // Eq. 6
      mx = std::max(mx, z[size_t(k)]);
    }
    float sum = 0.0f;
    for (int64_t k = 0; k < types; ++k) sum += (o[k] = std::exp(z[size_t(k)] - mx));
    int64_t arg = 0;
    for (int64_t k = 0; k < types; ++k) {
      o[k] /= sum;
      if (o[k] > o[arg]) arg = k;
    }
    if (hard)  // straight-through: onehot - soft + soft (value exactly one-hot)
      for (int64_t k = 0; k < types; ++k) o[k] = ((k == arg ? 1.0f : 0.0f) - o[k]) + o[k];
  }
  return out;
}

core::Tensor relation_matrix(const JointGraph& g, const core::Tensor& edges) {
  if (edges.ndim() != 3 || edges.dim(1) != g.edges())
    rc::fail("relation_matrix: edges must be [B, " + std::to_string(g.edges()) + ", types], got " +
             core::shape_str(edges.shape()));
  const int64_t B = edges.dim(0), types = edges.dim(2), E = g.edges();
  const int nj = g.nj;
  core::Tensor rel({B, nj, nj}, 0.0f);
  for (int64_t b = 0; b < B; ++b)
    for (int64_t e = 0; e < E; ++e) {
      const float p0 = edges[(b * E + e) * types];  // probability of type 0 ("no edge", prior 0.9)
      rel[(b * nj + g.send[size_t(e)]) * nj + g.recv[size_t(e)]] = 1.0f / (1.0f + std::exp(-p0));
    }
  return rel;
}

}  // namespace rc::model

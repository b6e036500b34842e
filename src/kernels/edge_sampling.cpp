// Gumbel-softmax (Eq. 6) and the relation matrix (see edge_sampling.hpp).
#include "kernels/edge_sampling.hpp"

#include <cmath>

namespace rc::kernels {

void gumbel_softmax_forward(const float* logits, const float* noise, int64_t rows, int64_t types, float tau,
                            bool hard, float* out) {
  for (int64_t r = 0; r < rows; ++r) {
    const float* l = logits + r * types;
    const float* g = noise + r * types;
    float* o = out + r * types;
    float mx = -INFINITY;
    for (int64_t k = 0; k < types; ++k) {
      o[k] = (l[k] + g[k]) / tau;  // Eq. 6
      mx = o[k] > mx ? o[k] : mx;
    }
    float sum = 0.0f;
    for (int64_t k = 0; k < types; ++k) sum += (o[k] = std::exp(o[k] - mx));
    int64_t arg = 0;
    for (int64_t k = 0; k < types; ++k) {
      o[k] /= sum;
      if (o[k] > o[arg]) arg = k;
    }
    if (hard)  // straight-through: onehot - soft + soft (value exactly one-hot)
      for (int64_t k = 0; k < types; ++k) o[k] = ((k == arg ? 1.0f : 0.0f) - o[k]) + o[k];
  }
}

void relation_matrix_forward(const EdgeList& g, const float* edges, int64_t B, int64_t types, float* rel) {
  const int64_t E = g.edges, nj = g.nodes;
  for (int64_t i = 0; i < B * nj * nj; ++i) rel[i] = 0.0f;
  for (int64_t b = 0; b < B; ++b)
    for (int64_t e = 0; e < E; ++e) {
      const float p0 = edges[(b * E + e) * types];  // probability of type 0 ("no edge")
      rel[(b * nj + g.send[e]) * nj + g.recv[e]] = 1.0f / (1.0f + std::exp(-p0));
    }
}

}  // namespace rc::kernels

// From edge-type logits to the relation matrix (paper Eq. 6 and Sec. 3.3; docs/model.md steps 3-4).
//   Eq. 6: edges = softmax((logits + g) / tau) over the types, g ~ Gumbel(0, 1);
//          eval: hard straight-through sample onehot(argmax) - soft + soft (exactly one-hot).
//   rel[b, i, j] = sigmoid(edges[b, e(i, j), 0]) for i != j, 0 on the diagonal.
// Values only: the code detaches the relation matrix before clustering, so no gradient ever
// flows through the sample (docs/paper_vs_code.md #10); the encoder learns from the KL term alone.
#pragma once

#include "core/rng.hpp"
#include "core/tensor.hpp"
#include "model/joint_graph.hpp"

namespace rc::model {

// Gumbel(0,1) noise of `shape`: one key = rng.next_u64(), then element i is
// Rng::gumbel_of_uniform(u_i, eps) with u_i from the counter stream of that key
// (kernels/dropout_mask.hpp, docs/rng.md), drawn on the thread pool.
core::Tensor draw_gumbel(const core::Shape& shape, core::Rng& rng, double eps);
// logits, noise [B, E, types] -> sample [B, E, types].
core::Tensor gumbel_softmax(const core::Tensor& logits, const core::Tensor& noise, float tau, bool hard);
// edges [B, E, types] -> rel [B, nj, nj].
core::Tensor relation_matrix(const JointGraph& g, const core::Tensor& edges);

}  // namespace rc::model

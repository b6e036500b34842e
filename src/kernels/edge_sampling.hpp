// Edge-type sampling and the relation matrix (paper Eq. 6 and Sec. 3.1; docs/model.md step 3).
//   Eq. 6:  y = softmax((logits + g) / tau) over the edge types, g ~ Gumbel(0, 1) given by the
//           caller; hard (eval) mode returns the straight-through value onehot - y + y, which is
//           exactly one-hot.
//   rel[b, send[e], recv[e]] = sigmoid(y[b, e, 0])   (type 0 = "no edge", prior 0.9); 0 elsewhere.
// Not differentiated: the reference detaches the sample before the clustering.
#pragma once

#include <cstdint>

#include "kernels/message_passing.hpp"

namespace rc::kernels {

// logits, noise, out: [rows, types].
void gumbel_softmax_forward(const float* logits, const float* noise, int64_t rows, int64_t types, float tau,
                            bool hard, float* out);

// edges [B, E, types] -> rel [B, nj, nj] (overwritten).
void relation_matrix_forward(const EdgeList& g, const float* edges, int64_t batch, int64_t types, float* rel);

}  // namespace rc::kernels

// Eval-mode pred_1 of a live model on the host: the core's trunk (infer/forward.hpp), the one
// eval-mode implementation, over a weight view of the model's own tensors, with the thread pool.
//
// pred_1 needs only the trunk (paper Sec. 3.2): in eval mode the relation encoder, Gumbel sample,
// clustering and coarse branch cannot change it (BatchNorm uses running statistics, dropout is
// off, and the coarse branch only feeds pred_2). ResChunk::forward(training = false) is the full
// reference path; tests require both to give the same pred_1, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor.hpp"
#include "infer/blob_format.hpp"

namespace rc::model {

// The model's trunk as the layer table (infer/blob_format.hpp) lists it: tensor_index(layer,
// role) -> the model's tensor (unfolded roles). Pointers into the model: valid until its
// tensors are replaced (ResChunk builds a view for each prediction).
struct TrunkWeights {
  infer::TrunkDims dims;
  bool pono = true, chunk_level = false;
  double bn_eps = 0.0, pono_eps = 0.0;  // as torch's decimals
  std::vector<const float*> tensors;
  std::vector<uint32_t> chunk_lengths;
};

// x [B, K, t_in] -> pred_1 [B, K, t_out] in passes of infer::kSubBatch samples: with at least as
// many passes as threads each thread runs whole passes in its own region of `workspace` (no
// synchronisation inside one), fewer passes run one after another with every kernel on the pool.
// `workspace` grows only when the batch needs more.
core::Tensor predict_on_pool(const TrunkWeights& weights, const core::Tensor& x, std::vector<float>& workspace);

}  // namespace rc::model

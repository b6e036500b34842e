// Residual chunks (paper Eq. 3, Sec. 3.2; docs/model.md step 8): turning the shared decoder's outputs
// o_c [B, K, T] (one per chunk c, all T frames) into the fine-scale prediction pred_1 [B, K, T].
// Chunk c owns frames [s_c, s_c + L_c).
//   FrameCumulative (authors' code): pred[t] = pred[t-1] + o_{chunk(t)}[t], pred[-1] = x[T-1]
//     (sequential float32 additions in frame order): pred = x_last + cumsum of own-chunk outputs.
//   ChunkLevel (Eq. 3 as written, ch_i = end_i + ch_{i-1}, ch_0 = the last L_1 input frames):
//     pred[t] = o_{chunk(t)}[t] + prev[t - L_{chunk(t)}], where prev is x for negative offsets
//     (x[T + t - L]) and pred otherwise: each chunk adds its residual to the frames of the chunk
//     before it, aligned at the chunk ends when the lengths differ (L_1 > L_c).
//   With one chunk of length T, ChunkLevel is the "1ch" global residual pred = x + o_1.
#pragma once

#include <vector>

#include "autodiff/var.hpp"
#include "core/tensor.hpp"
#include "model/config.hpp"

namespace rc::model {

ad::Var assemble_chunks(const core::Tensor& x, const ad::VarList& outs,
                        const std::vector<int>& lengths, ResidualMode mode);

}  // namespace rc::model

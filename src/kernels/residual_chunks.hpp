// Residual chunks, paper Eq. 3 (Sec. 3.2): the prediction is assembled from the shared
// decoder's output for each chunk.  Frame t belongs to chunk c = owner[t] of length L_c.
//   ChunkLevel (Eq. 3):      pred[t] = out_c[t] + (t - L_c < 0 ? x[T_in + t - L_c] : pred[t - L_c])
//                            i.e. ch_i = end_i + ch_{i-1}, the first chunk on the input's last frames
//   FrameCumulative (code):  pred[t] = pred[t-1] + out_c[t],  pred[-1] = x[T_in - 1]
// Rows are the B*K (sample, node) pairs; outs[c] points to chunk c's decoder output [rows, T].
#pragma once

#include <cstddef>
#include <cstdint>

namespace rc::kernels {

enum class ResidualMode { ChunkLevel, FrameCumulative };

// owner [T] (chunk of each frame), lengths [chunks]. pred [rows, T] is overwritten.
void residual_chunks_forward(const float* x, int64_t rows, int64_t t_in, int64_t T, const float* const* outs,
                             const int* owner, const int* lengths, ResidualMode mode, float* pred);

// Floats of `scratch` the backward needs: T.
size_t residual_chunks_backward_scratch(int64_t T);
// douts[c] [rows, T] written for frames of chunk c (every frame is written by its owner).
void residual_chunks_backward(const float* dpred, int64_t rows, int64_t T, const int* owner, const int* lengths,
                              ResidualMode mode, float* const* douts, float* scratch);

}  // namespace rc::kernels

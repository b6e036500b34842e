// The fused GCN layer, the trunk's hot path (docs/model.md "Building blocks"; paper Eq. 1, Sec. 3.2):
//   z = att (h W) + bias            GraphConv, Eq. 1        (graph_conv.hpp)
//   u = flatBN(z)                   BatchNorm over the K*b (node, feature) columns (batch_norm.hpp);
//                                   folded (eval only): u = z * scale + shift
//   y = tanh(u)                     (activations.hpp)
//   out = y * mask                  dropout; drop null = identity (eval, p = 0); the mask is
//                                   generated from its key in the sweep that applies it
//                                   (dropout_mask.hpp), forward and backward, never stored
// One forward and one backward that call those kernels in order over caller-owned buffers, so a
// layer keeps only S and invstd for its backward (nn/gc_block.cpp recomputes xhat and y) and
// allocates nothing. With dropout, tanh and the mask are one sweep forward and one backward.
// nn::gc_layer_composite chains the separate ops; the tests require both to agree.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/dropout_mask.hpp"
#include "kernels/exec.hpp"

namespace rc::kernels {

struct GcLayerWeights {
  const float* weight = nullptr;  // [in, out]
  const float* att = nullptr;     // [K, K]
  const float* bias = nullptr;    // [out]
  const float* bn_weight = nullptr, * bn_bias = nullptr;  // [K*out]
  float* running_mean = nullptr, * running_var = nullptr; // [K*out], updated in train mode
  double bn_eps = 1e-5, bn_momentum = 0.1;                // torch's decimals (nn::decimal_of)
  // Eval only: BatchNorm folded into u = z * scale + shift ([K*out] each). When set, the four
  // BatchNorm tensors above are not read (the inference core's version-2 blobs).
  const float* bn_scale = nullptr, * bn_shift = nullptr;
};

// h [B,K,in] -> out [B,K,out]. S: [B*K*out]; xhat: [B*K*out] scratch for z (the normalised
// values are not written: the backward's callers recompute them from S);
// invstd [K*out] or null; y [B*K*out]: the BN output, then (drop null) the tanh output in place;
// result may equal y (it always may: the dropout sweep is elementwise in place); bn_stats: as
// batch_norm_forward's `stats` (2*K*out doubles, for a backward's batch_norm_normalize).
// With w.bn_scale set (eval only; invstd and bn_stats not written): y = tanh(z * scale + shift).
void gc_layer_forward(const Exec& ex, const float* h, int64_t batch, int64_t nodes, int64_t in, int64_t out,
                      const GcLayerWeights& w, bool training, const DropoutKey* drop, float* S, float* xhat,
                      float* invstd, float* y, float* result, double* bn_stats = nullptr);

// Floats of `scratch` gc_layer_backward needs.
size_t gc_layer_backward_scratch(int64_t batch, int64_t nodes, int64_t out);

struct GcLayerGrads {
  float* dh = nullptr;        // [B,K,in], accumulated into
  float* dweight = nullptr, * datt = nullptr, * dbias = nullptr, * dbn_weight = nullptr, * dbn_bias = nullptr;
};

// From dresult [B,K,out], the tanh output y, xhat, invstd, S, h; every non-null gradient is
// accumulated. drop: the forward's dropout key (null = none).
void gc_layer_backward(const Exec& ex, const float* dresult, const DropoutKey* drop, const float* y, const float* xhat,
                       const float* invstd, const float* S, const float* h, int64_t batch, int64_t nodes,
                       int64_t in, int64_t out, const GcLayerWeights& w, bool training, const GcLayerGrads& g,
                       float* scratch);

}  // namespace rc::kernels

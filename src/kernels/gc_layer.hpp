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

#include "kernels/batch_norm.hpp"
#include "kernels/dropout_mask.hpp"
#include "kernels/exec.hpp"

namespace rc::kernels {

// A GC layer's tensors, read only: a live model's or a blob's (which may sit in flash).
struct GcLayerWeights {
  const float* weight = nullptr;  // [in, out]
  const float* att = nullptr;     // [K, K]
  const float* bias = nullptr;    // [out]
  const float* bn_weight = nullptr, * bn_bias = nullptr;         // [K*out]
  const float* running_mean = nullptr, * running_var = nullptr;  // [K*out]: what eval mode normalises with
  double bn_eps = 1e-5;                                          // torch's decimal (nn::decimal_of)
  // Eval only: BatchNorm folded into u = z * scale + shift ([K*out] each). When set, the four
  // BatchNorm tensors above are not read (the inference core's version-2 blobs).
  const float* bn_scale = nullptr, * bn_shift = nullptr;
};

// One forward of the layer: what it reads, how it runs and where each result goes.
struct GcLayerForward {
  const float* h = nullptr;  // [B, K, in] the layer's input
  int64_t batch = 0, nodes = 0, features_in = 0, features_out = 0;
  GcLayerWeights w;
  // null: eval mode (BatchNorm from w's running statistics, read only); set: train mode (batch
  // statistics; the model's running statistics, the same buffers, updated here).
  const BnRunningUpdate* train = nullptr;
  const DropoutKey* drop = nullptr;  // null: no dropout (always in eval mode)
  float* product = nullptr;          // [B*K*out] written: S = h W (a backward's input)
  float* pre_activation = nullptr;   // [B*K*out] scratch: z = att S + bias
  float* out = nullptr;              // [B*K*out] written: the layer's output (the BatchNorm output
                                     // u first, then tanh(u) [* mask] in place)
  float* invstd = nullptr;           // [K*out] or null, written: BatchNorm's 1/sqrt(var + eps)
  double* bn_stats = nullptr;        // [2*K*out] or null, written: as batch_norm_forward's `stats`,
                                     // for a backward's batch_norm_normalize
};

// out = tanh(BN(att (h W) + bias)) [* mask]. With w.bn_scale set (eval only; invstd and bn_stats
// not written): out = tanh(z * scale + shift).
void gc_layer_forward(const Exec& ex, const GcLayerForward& f);

// Floats of `scratch` gc_layer_backward needs.
size_t gc_layer_backward_scratch(int64_t batch, int64_t nodes, int64_t out);

struct GcLayerGrads {
  float* dh = nullptr;        // [B,K,in], accumulated into
  float* dweight = nullptr, * datt = nullptr, * dbias = nullptr, * dbn_weight = nullptr, * dbn_bias = nullptr;
};

// One backward of the layer: the forward's saved and recomputed values, and where the
// gradients go (every non-null one is accumulated into).
struct GcLayerBackward {
  const float* dresult = nullptr;  // [B*K*out] gradient of the layer's output
  const DropoutKey* drop = nullptr;  // the forward's dropout key (null = none)
  const float* y = nullptr;        // [B*K*out] the tanh output, before the mask
  const float* xhat = nullptr;     // [B*K*out] BatchNorm's normalised input
  const float* invstd = nullptr;   // [K*out] BatchNorm's 1/sqrt(var + eps)
  const float* product = nullptr;  // [B*K*out] the forward's S = h W
  const float* h = nullptr;        // [B, K, in] the forward's input
  int64_t batch = 0, nodes = 0, features_in = 0, features_out = 0;
  GcLayerWeights w;
  bool training = false;           // BatchNorm's train-mode gradient (batch statistics)
  GcLayerGrads grads;
  float* scratch = nullptr;        // gc_layer_backward_scratch(batch, nodes, features_out) floats
};

void gc_layer_backward(const Exec& ex, const GcLayerBackward& b);

}  // namespace rc::kernels

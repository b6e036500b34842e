// The core's forward pass (see forward.hpp): the workspace plan's buffers threaded through the
// kernel layer's forwards (src/kernels), in the model's order (model/reschunk.cpp), serially.
// The model's math lives only there; this file adds where each intermediate sits.
#include "infer/forward.hpp"

#include <cstdint>

#include "infer/blob_format.hpp"
#include "kernels/activations.hpp"
#include "kernels/exec.hpp"
#include "kernels/gc_layer.hpp"
#include "kernels/graph_conv.hpp"
#include "kernels/pono.hpp"
#include "kernels/residual_chunks.hpp"

namespace rc::infer {
namespace {

// GEMM packing scratch from the arena (one thread: the same region on every call).
struct ArenaScratch {
  float* p;
  size_t floats;
};
float* arena_scratch(void* self, size_t floats) {
  ArenaScratch* s = static_cast<ArenaScratch*>(self);
  return floats <= s->floats ? s->p : nullptr;  // the plan reserves the largest product's
}

struct Net {
  const kernels::Exec& ex;
  const BlobView& v;
  const unsigned char* weights;
  int64_t B, K, F;
  float* prod;  // S = h W of a GraphConv
  float* xhat;  // the fused layer's pre-activation

  const float* t(uint32_t layer, uint32_t role) const {
    return reinterpret_cast<const float*>(weights + (v.tensor_offset(layer, role) - v.data_offset));
  }
  // One GC layer, eval mode: out = tanh(BN(att (in W) + bias)); in [B,K,a] -> out [B,K,F].
  // BN is the eval-mode flatBN: from the running statistics (version 1, the model's own
  // arithmetic), or folded (kFlagBnFolded): BN(z) = z * scale + shift.
  void layer(uint32_t l, const float* in, int64_t a, float* out) const {
    kernels::GcLayerWeights w;
    w.weight = t(l, kWeight), w.att = t(l, kAtt), w.bias = t(l, kBias);
    if (v.folded()) {
      w.bn_scale = t(l, kBnScale), w.bn_shift = t(l, kBnShift);
    } else {
      w.bn_weight = t(l, kBnWeight), w.bn_bias = t(l, kBnBias);
      // Eval mode reads the running statistics and never writes them (the blob may be in flash).
      w.running_mean = const_cast<float*>(t(l, kBnMean));
      w.running_var = const_cast<float*>(t(l, kBnVar));
    }
    w.bn_eps = v.bn_eps;
    kernels::gc_layer_forward(ex, in, B, K, a, F, w, /*training=*/false, /*mask=*/nullptr, prod, xhat,
                              /*invstd=*/nullptr, out, out);
  }
  // The GC blocks of stack `c` (chunk c's gc_block, or the decoder's for c = n):
  // out = stack(in), each block z = z + L_last(...L_1(z)); `in` is kept.
  void stack(uint32_t c, const float* in, float* out, float* t1, float* t2) const {
    const uint32_t n = v.n_chunks;
    const float* z = in;
    for (uint32_t b = 0; b < kStackBlocks; ++b) {
      const float* h = z;
      for (uint32_t l = 0; l < kBlockLayers; ++l) {
        float* o = l % 2 == 0 ? t1 : t2;
        layer(c < n ? chunk_layer(c, b, l) : decoder_layer(n, b, l), h, F, o);
        h = o;
      }
      kernels::add_forward(ex, h, z, out, B * K * F);  // the block's identity skip
      z = out;
    }
  }
};

// One pass of the network over `batch` <= plan.sub_batch samples.
void predict_pass(const kernels::Exec& ex, const BlobView& v, const unsigned char* weights, const Plan& plan,
                  float* arena, const float* x, int64_t batch, float* y) {
  const int64_t B = batch, K = v.nodes, F = v.hidden, T = v.t_out, Tin = v.t_in, n = v.n_chunks;
  const Net net{ex, v, weights, B, K, F, arena + plan.prod, arena + plan.xhat};
  float* h = arena + plan.h;
  float* z = arena + plan.z;
  float* t1 = arena + plan.t1;
  float* t2 = arena + plan.t2;
  double* stats = reinterpret_cast<double*>(arena + plan.stats);
  const float** outs = reinterpret_cast<const float**>(arena + plan.outs);
  int* lengths = reinterpret_cast<int*>(arena + plan.lengths);
  int* owner = reinterpret_cast<int*>(arena + plan.owner);

  net.layer(stem_layer(), x, Tin, h);  // start_gcn
  const uint32_t lo = out_layer(uint32_t(n));
  for (int64_t c = 0; c < n; ++c) {
    net.stack(uint32_t(c), h, z, t1, t2);  // gc_block_{c+1}
    if (v.flags & kFlagPono) {                    // Eq. 2: P(block(h), h)
      kernels::pono_forward(ex, z, h, B, K, F, v.pono_eps, t1, nullptr, nullptr, nullptr, stats);
    } else {
      kernels::add_forward(ex, z, h, t1, B * K * F);  // NoPONO ablation
    }
    float* tmp = h;  // h <- gate output
    h = t1;
    t1 = tmp;
    // shared decoder end_gcn_1: its GC blocks + GraphConv F -> T (no BatchNorm)
    net.stack(uint32_t(n), h, z, t1, t2);
    float* o = arena + plan.chunks + size_t(c) * plan.chunk_floats;
    kernels::graph_conv_forward(ex, z, B, K, F, T, net.t(lo, kWeight), net.t(lo, kAtt), net.t(lo, kBias),
                                net.prod, o);
    outs[c] = o;
  }
  // Eq. 3: frames from the chunks' decoder outputs
  int64_t t = 0;
  for (int64_t c = 0; c < n; ++c) {
    lengths[c] = int(v.chunk_length(uint32_t(c)));
    for (int i = 0; i < lengths[c]; ++i) owner[t++] = int(c);
  }
  const kernels::ResidualMode mode =
      (v.flags & kFlagChunkLevel) ? kernels::ResidualMode::ChunkLevel : kernels::ResidualMode::FrameCumulative;
  kernels::residual_chunks_forward(x, B * K, Tin, T, outs, owner, lengths, mode, y);
}

}  // namespace

void predict_pred1(const BlobView& v, const unsigned char* weights, const Plan& plan, float* arena, const float* x,
                   int batch, float* y) {
  ArenaScratch scratch{arena + plan.gemm, plan.gemm_floats};
  kernels::Exec ex;  // serial: run = nullptr
  ex.thread_scratch = arena_scratch;
  ex.self = &scratch;
  const int64_t in_floats = int64_t(v.nodes) * v.t_in, out_floats = int64_t(v.nodes) * v.t_out;
  // Passes of plan.sub_batch samples (plan.hpp: the same numbers as one pass, in cache)
  for (int64_t s = 0; s < batch; s += plan.sub_batch) {
    const int64_t b = batch - s < plan.sub_batch ? batch - s : plan.sub_batch;
    predict_pass(ex, v, weights, plan, arena, x + s * in_floats, b, y + s * out_floats);
  }
}

}  // namespace rc::infer

// The trunk's forward pass (see forward.hpp): the workspace plan's buffers threaded through the
// kernel layer's forwards (src/kernels), in the model's order (model/reschunk.cpp). The model's
// math lives only in the kernels; this file adds where each intermediate sits.
#include "infer/forward.hpp"

#include <cstdint>

#include "kernels/activations.hpp"
#include "kernels/gc_layer.hpp"
#include "kernels/graph_conv.hpp"
#include "kernels/pono.hpp"
#include "kernels/residual_chunks.hpp"

namespace rc::infer {
namespace {

float* scratch_from_arena(void* self, size_t floats) {
  ArenaScratch* s = static_cast<ArenaScratch*>(self);
  return floats <= s->floats ? s->p : nullptr;  // the plan reserves the largest product's
}

const float* blob_tensor(const void* source, uint32_t layer, uint32_t role) {
  const BlobWeights* s = static_cast<const BlobWeights*>(source);
  return reinterpret_cast<const float*>(s->weights + (s->view->tensor_offset(layer, role) - s->view->data_offset));
}
uint32_t blob_chunk_length(const void* source, uint32_t c) {
  return static_cast<const BlobWeights*>(source)->view->chunk_length(c);
}

struct Net {
  const kernels::Exec& ex;
  const Trunk& t;
  int64_t B, K, F;
  float* prod;  // S = h W of a GraphConv
  float* z;     // a GC layer's pre-activation att S + bias

  const float* tensor(uint32_t layer, uint32_t role) const { return t.tensor(t.source, layer, role); }
  // One GC layer, eval mode: out = tanh(BN(att (in W) + bias)); in [B,K,a] -> out [B,K,F].
  // BN is the eval-mode flatBN from the running statistics (the model's own arithmetic) or
  // folded: BN(z) = z * scale + shift.
  void layer(uint32_t l, const float* in, int64_t a, float* out) const {
    kernels::GcLayerForward f;
    f.h = in, f.batch = B, f.nodes = K, f.features_in = a, f.features_out = F;
    f.w.weight = tensor(l, kWeight), f.w.att = tensor(l, kAtt), f.w.bias = tensor(l, kBias);
    if (t.folded) {
      f.w.bn_scale = tensor(l, kBnScale), f.w.bn_shift = tensor(l, kBnShift);
    } else {
      f.w.bn_weight = tensor(l, kBnWeight), f.w.bn_bias = tensor(l, kBnBias);
      f.w.running_mean = tensor(l, kBnMean), f.w.running_var = tensor(l, kBnVar);
    }
    f.w.bn_eps = t.bn_eps;
    f.product = prod, f.pre_activation = z, f.out = out;  // eval mode: no train state, no dropout
    kernels::gc_layer_forward(ex, f);
  }
  // The GC blocks of stack `c` (chunk c's gc_block, or the decoder's for c = n):
  // out = stack(in), each block z = z + L_last(...L_1(z)); `in` is kept.
  void stack(uint32_t c, const float* in, float* out, float* t1, float* t2) const {
    const TrunkLayout& lay = t.dims.layout;
    const float* zb = in;
    for (uint32_t b = 0; b < lay.stack_blocks; ++b) {
      const float* h = zb;
      for (uint32_t l = 0; l < kBlockLayers; ++l) {
        float* o = l % 2 == 0 ? t1 : t2;
        layer(c < lay.n_chunks ? chunk_layer(lay, c, b, l) : decoder_layer(lay, b, l), h, F, o);
        h = o;
      }
      kernels::add_forward(ex, h, zb, out, B * K * F);  // the block's identity skip
      zb = out;
    }
  }
};

// One pass of the network over `batch` <= plan.sub_batch samples.
void predict_pass(const kernels::Exec& ex, const Trunk& t, const Plan& plan, float* arena, const float* x,
                  int64_t batch, float* y) {
  const int64_t B = batch, K = t.dims.nodes, F = t.dims.hidden, T = t.dims.t_out, Tin = t.dims.t_in;
  const uint32_t n = t.dims.layout.n_chunks;
  const Net net{ex, t, B, K, F, arena + plan.prod, arena + plan.xhat};
  float* h = arena + plan.h;
  float* z = arena + plan.z;
  float* t1 = arena + plan.t1;
  float* t2 = arena + plan.t2;
  double* stats = reinterpret_cast<double*>(arena + plan.stats);
  const float** outs = reinterpret_cast<const float**>(arena + plan.outs);
  const int* lengths = reinterpret_cast<const int*>(arena + plan.lengths);
  const int* owner = reinterpret_cast<const int*>(arena + plan.owner);

  net.layer(stem_layer(), x, Tin, h);  // start_gcn
  const uint32_t lo = out_layer(t.dims.layout);
  for (uint32_t c = 0; c < n; ++c) {
    net.stack(c, h, z, t1, t2);  // gc_block_{c+1}
    if (t.pono) {                // Eq. 2: P(block(h), h)
      kernels::pono_forward(ex, z, h, B, K, F, t.pono_eps, t1, nullptr, nullptr, nullptr, stats);
    } else {
      kernels::add_forward(ex, z, h, t1, B * K * F);  // NoPONO ablation
    }
    float* tmp = h;  // h <- gate output
    h = t1;
    t1 = tmp;
    // shared decoder end_gcn_1: its GC blocks + GraphConv F -> T (no BatchNorm)
    net.stack(n, h, z, t1, t2);
    float* o = arena + plan.chunks + size_t(c) * plan.chunk_floats;
    kernels::graph_conv_forward(ex, z, B, K, F, T, net.tensor(lo, kWeight), net.tensor(lo, kAtt),
                                net.tensor(lo, kBias), net.prod, o);
    outs[c] = o;
  }
  // Eq. 3: frames from the chunks' decoder outputs
  const kernels::ResidualMode mode =
      t.chunk_level ? kernels::ResidualMode::ChunkLevel : kernels::ResidualMode::FrameCumulative;
  kernels::residual_chunks_forward(x, B * K, Tin, T, outs, owner, lengths, mode, y);
}

}  // namespace

Trunk blob_trunk(const BlobWeights* source) {
  const BlobView& v = *source->view;
  Trunk t;
  t.dims = v.dims();
  t.pono = (v.flags & kFlagPono) != 0;
  t.chunk_level = (v.flags & kFlagChunkLevel) != 0;
  t.folded = v.folded();
  t.bn_eps = v.bn_eps, t.pono_eps = v.pono_eps;
  t.source = source;
  t.tensor = blob_tensor;
  t.chunk_length = blob_chunk_length;
  return t;
}

kernels::Exec arena_exec(ArenaScratch* scratch) {
  kernels::Exec ex;  // serial: run = nullptr
  ex.thread_scratch = scratch_from_arena;
  ex.self = scratch;
  return ex;
}

void predict_pred1(const kernels::Exec& ex, const Trunk& t, const Plan& plan, float* arena, const float* x,
                   int64_t batch, float* y) {
  // Eq. 3's chunk of each predicted frame, the same for every pass
  int* lengths = reinterpret_cast<int*>(arena + plan.lengths);
  int* owner = reinterpret_cast<int*>(arena + plan.owner);
  int64_t f = 0;
  for (uint32_t c = 0; c < t.dims.layout.n_chunks; ++c) {
    lengths[c] = int(t.chunk_length(t.source, c));
    for (int i = 0; i < lengths[c]; ++i) owner[f++] = int(c);
  }
  const int64_t in_floats = int64_t(t.dims.nodes) * t.dims.t_in, out_floats = int64_t(t.dims.nodes) * t.dims.t_out;
  // Passes of plan.sub_batch samples (plan.hpp: the same numbers as one pass, in cache)
  for (int64_t s = 0; s < batch; s += plan.sub_batch) {
    const int64_t b = batch - s < plan.sub_batch ? batch - s : plan.sub_batch;
    predict_pass(ex, t, plan, arena, x + s * in_floats, b, y + s * out_floats);
  }
}

}  // namespace rc::infer

// The core's forward pass (see forward.hpp): the workspace plan's buffers threaded through the
// kernel layer's eval forwards, in the model's order (model/reschunk.cpp, ResChunk::forward).
#include "infer/forward.hpp"

#include <cstdint>

#include "infer/blob_format.hpp"
#include "infer/interim_kernels.hpp"

namespace rc::infer {
namespace {

struct Net {
  const BlobView& v;
  const unsigned char* weights;
  int64_t B, K, F;
  const float* t(uint32_t layer, uint32_t role) const {
    return reinterpret_cast<const float*>(weights + (v.tensor_offset(layer, role) - v.data_offset));
  }
  // One GC layer: out = tanh(BN(att (in W) + bias)); in [B,K,a] -> out [B,K,F].
  void layer(uint32_t l, const float* in, int64_t a, float* prod, float* out) const {
    interim::graph_conv_forward(in, B, K, a, F, t(l, kWeight), t(l, kAtt), t(l, kBias), prod, out);
    interim::batch_norm_eval_forward(out, B, K * F, t(l, kBnWeight), t(l, kBnBias), t(l, kBnMean), t(l, kBnVar),
                                     v.bn_eps);
    interim::tanh_forward(out, B * K * F);
  }
  // Three GC blocks starting at layer l0: out = stack(in); in is kept.
  void stack(uint32_t l0, const float* in, float* out, float* t1, float* t2, float* prod) const {
    const float* z = in;
    for (uint32_t b = 0; b < 3; ++b) {
      layer(l0 + 2 * b, z, F, prod, t1);
      layer(l0 + 2 * b + 1, t1, F, prod, t2);
      interim::add_forward(t2, z, out, B * K * F);  // identity skip every two layers
      z = out;
    }
  }
};

}  // namespace

void predict_pred1(const BlobView& v, const unsigned char* weights, const Plan& plan, float* arena, const float* x,
                   int batch, float* y) {
  const Net net{v, weights, batch, int64_t(v.nodes), int64_t(v.hidden)};
  const int64_t B = batch, K = v.nodes, F = v.hidden, T = v.t_out, Tin = v.t_in, n = v.n_chunks;
  float* h = arena + plan.h;
  float* z = arena + plan.z;
  float* t1 = arena + plan.t1;
  float* t2 = arena + plan.t2;
  float* prod = arena + plan.prod;
  float* o = arena + plan.chunk;
  double* stats = reinterpret_cast<double*>(arena + plan.stats);
  const bool chunk_level = (v.flags & kFlagChunkLevel) != 0;

  net.layer(0, x, Tin, prod, h);  // start_gcn
  int64_t t0 = 0;
  for (int64_t c = 0; c < n; ++c) {
    net.stack(uint32_t(1 + 6 * c), h, z, t1, t2, prod);  // gc_block_{c+1}
    if (v.flags & kFlagPono) {
      interim::pono_gate_forward(z, h, B, K, F, v.pono_eps, t1, stats);  // Eq. 2: P(block(h), h)
    } else {
      interim::add_forward(z, h, t1, B * K * F);  // NoPONO ablation
    }
    float* tmp = h;  // h <- gate output
    h = t1;
    t1 = tmp;
    // shared decoder end_gcn_1: 3 GC blocks + GraphConv F -> T (no BatchNorm)
    net.stack(decoder_layer(uint32_t(n), 0), h, z, t1, t2, prod);
    const uint32_t lo = out_layer(uint32_t(n));
    interim::graph_conv_forward(z, B, K, F, T, net.t(lo, kWeight), net.t(lo, kAtt), net.t(lo, kBias), prod, o);
    const int64_t L = v.chunk_length(uint32_t(c));
    interim::assemble_chunk_forward(x, B * K, Tin, o, T, t0, L, chunk_level, y);
    t0 += L;
  }
}

}  // namespace rc::infer

// The planned inference path (see planned_predict.hpp): the trunk's eval forward as a sequence
// of kernel calls over named regions of one workspace.
#include "model/planned_predict.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "kernels/activations.hpp"
#include "kernels/gc_layer.hpp"
#include "kernels/graph_conv.hpp"
#include "kernels/pono.hpp"
#include "nn/batch_norm.hpp"
#include "nn/exec.hpp"

namespace rc::model {
namespace {

// The workspace regions for one batch: n = B*K*F floats each for the trunk state and three
// block buffers, two GraphConv scratch regions of max(F, T) per row, one decoder output per
// chunk, and the PONO statistics (doubles).
struct Regions {
  float *h, *a, *b, *t, *S, *Z;
  std::vector<float*> chunk_out;
  double* stats;
};

int64_t row_width(const TrunkLayers& L) { return std::max(L.hidden, L.t_out); }

Regions carve(const TrunkLayers& L, int64_t B, float* base) {
  const int64_t n = B * L.nodes * L.hidden, w = B * L.nodes * row_width(L), m = B * L.nodes * L.t_out;
  Regions r;
  float* p = base;
  for (float** dst : {&r.h, &r.a, &r.b, &r.t}) *dst = p, p += n;
  r.S = p, p += w;
  r.Z = p, p += w;
  for (size_t c = 0; c < L.chunk_lengths.size(); ++c) r.chunk_out.push_back(p), p += m;
  const auto addr = reinterpret_cast<std::uintptr_t>(p);  // doubles: round up to 8 bytes
  r.stats = reinterpret_cast<double*>((addr + 7) & ~std::uintptr_t(7));
  return r;
}

kernels::GcLayerWeights weights(const nn::GraphConv& gc, const nn::BatchNorm1d& bn) {
  kernels::GcLayerWeights w;
  w.weight = gc.weight.value().data(), w.att = gc.att.value().data(), w.bias = gc.bias.value().data();
  w.bn_weight = bn.weight.value().data(), w.bn_bias = bn.bias.value().data();
  // Eval mode reads the running statistics and never writes them.
  w.running_mean = const_cast<float*>(bn.buffers.running_mean.data());
  w.running_var = const_cast<float*>(bn.buffers.running_var.data());
  w.bn_eps = nn::decimal_of(bn.eps);
  return w;
}

// One eval-mode GC layer: dropout(tanh(flatBN(att (h W) + bias))) without dropout.
void gc_layer(const kernels::Exec& ex, const nn::GraphConv& gc, const nn::BatchNorm1d& bn, const float* in,
              int64_t B, int64_t K, float* out, const Regions& r) {
  kernels::gc_layer_forward(ex, in, B, K, gc.in(), gc.out(), weights(gc, bn), /*training=*/false, nullptr, r.S,
                            r.Z, nullptr, out, out);
}

// GC_Block: z = layer2(layer1(h)) + h, written to out (h kept).
void gc_block(const kernels::Exec& ex, const nn::GCBlock& blk, const float* h, int64_t B, int64_t K, float* out,
              float* tmp, const Regions& r) {
  gc_layer(ex, blk.gc1, blk.bn1, h, B, K, tmp, r);
  gc_layer(ex, blk.gc2, blk.bn2, tmp, B, K, out, r);
  kernels::add_forward(ex, out, h, out, B * K * blk.gc2.out());
}

// Three GC blocks on h (kept) -> r.a, using r.b and r.t.
void gc_stack(const kernels::Exec& ex, const nn::GCStack& s, const float* h, int64_t B, int64_t K,
              const Regions& r) {
  const float* in = h;
  float* out = r.a;
  float* spare = r.b;
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    gc_block(ex, s.blocks[i], in, B, K, out, r.t, r);
    in = out;
    std::swap(out, spare);
  }
  if (in != r.a) std::copy(in, in + B * K * s.blocks.back().gc2.out(), r.a);
}

}  // namespace

PlannedPredict::PlannedPredict(TrunkLayers layers) : L_(std::move(layers)) {
  for (size_t c = 0; c < L_.chunk_lengths.size(); ++c) owner_.insert(owner_.end(), size_t(L_.chunk_lengths[c]), int(c));
}

int64_t PlannedPredict::workspace_floats(int64_t B) const {
  const int64_t n = B * L_.nodes * L_.hidden, w = B * L_.nodes * row_width(L_), m = B * L_.nodes * L_.t_out;
  const int64_t chunks = int64_t(L_.chunk_lengths.size());
  return 4 * n + 2 * w + chunks * m + 2 * 2 * B * L_.hidden + 2;  // stats: 2*B*F doubles (+ alignment)
}

// One pass of B samples: x [B, K, t_in] -> pred [B, K, t_out], with the regions at `base`.
void PlannedPredict::run_pass(const kernels::Exec& ex, const float* x, int64_t B, float* base, float* pred) const {
  const int64_t K = L_.nodes, F = L_.hidden, T = L_.t_out;
  Regions r = carve(L_, B, base);
  gc_layer(ex, L_.start->gcn, L_.start->bn1d, x, B, K, r.h, r);  // start_gcn
  const int chunks = int(L_.chunk_lengths.size());
  for (int c = 0; c < chunks; ++c) {
    gc_stack(ex, *L_.chunk_blocks[size_t(c)], r.h, B, K, r);           // gc_block_c(h) -> a
    if (L_.use_pono) {                                                   // Eq. 2 gate -> b, then h = b
      kernels::pono_forward(ex, r.a, r.h, B, K, F, L_.pono_eps, r.b, nullptr, nullptr, nullptr, r.stats);
      std::swap(r.h, r.b);  // the old h becomes a free block buffer
    } else {
      kernels::add_forward(ex, r.a, r.h, r.h, B * K * F);
    }
    gc_stack(ex, *L_.decoder, r.h, B, K, r);                           // shared decoder -> a
    const nn::GraphConv& out = *L_.decoder_out;                          // GraphConv F -> T
    kernels::graph_conv_forward(ex, r.a, B, K, F, T, out.weight.value().data(), out.att.value().data(),
                                out.bias.value().data(), r.S, r.chunk_out[size_t(c)]);
  }
  std::vector<const float*> outs(r.chunk_out.begin(), r.chunk_out.end());
  kernels::residual_chunks_forward(x, B * K, L_.t_in, T, outs.data(), owner_.data(), L_.chunk_lengths.data(), L_.mode,
                                   pred);  // Eq. 3
}

core::Tensor PlannedPredict::run(const core::Tensor& x) {
  if (x.ndim() != 3 || x.dim(1) != L_.nodes || x.dim(2) != L_.t_in)
    rc::fail("ResChunk::predict: x must be [B, " + std::to_string(L_.nodes) + ", " + std::to_string(L_.t_in) +
             "], got " + core::shape_str(x.shape()));
  const int64_t B = x.dim(0), K = L_.nodes, T = L_.t_out;
  if (B < 1) rc::fail("ResChunk::predict: empty batch");
  // Passes of kPassSamples (planned_predict.hpp): the same numbers as one pass over the batch.
  const int64_t per_pass = std::min<int64_t>(B, kPassSamples), passes = (B + per_pass - 1) / per_pass;
  const kernels::Exec pool = nn::pool_exec();
  const bool share_out = passes >= int64_t(pool.threads) && pool.threads > 1;
  const int64_t lanes = share_out ? pool.threads : 1;  // one workspace region per pass in flight
  const int64_t region = workspace_floats(per_pass);
  const size_t need = size_t(lanes * region);
  if (workspace_.size() < need) workspace_.assign(need, 0.0f);
  core::Tensor pred({B, K, T});
  auto pass = [&](const kernels::Exec& ex, int64_t p, float* base) {
    const int64_t first = p * per_pass, count = std::min(per_pass, B - first);
    run_pass(ex, x.data() + first * K * L_.t_in, count, base, pred.data() + first * K * T);
  };
  if (!share_out) {  // too few passes to share out: one after another, each kernel on the pool
    for (int64_t p = 0; p < passes; ++p) pass(pool, p, workspace_.data());
    return pred;
  }
  // One lane per thread with its own region; a lane takes whole passes from a shared counter
  // (a lane slowed by other work takes fewer) and runs their kernels serially on its thread.
  kernels::Exec serial;
  serial.thread_scratch = pool.thread_scratch;
  std::atomic<int64_t> next{0};
  core::parallel_for(lanes, 1, [&](int64_t l0, int64_t l1) {
    for (int64_t lane = l0; lane < l1; ++lane)
      for (int64_t p = next.fetch_add(1); p < passes; p = next.fetch_add(1)) pass(serial, p, workspace_.data() + lane * region);
  });
  return pred;
}

}  // namespace rc::model

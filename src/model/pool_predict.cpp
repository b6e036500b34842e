// The host's prediction of a live model through the core's trunk (see pool_predict.hpp).
#include "model/pool_predict.hpp"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "infer/forward.hpp"
#include "infer/plan.hpp"
#include "nn/pool_exec.hpp"

namespace rc::model {
namespace {

const float* model_tensor(const void* source, uint32_t layer, uint32_t role) {
  return static_cast<const TrunkWeights*>(source)->tensors[infer::tensor_index(layer, role)];
}
uint32_t model_chunk_length(const void* source, uint32_t c) {
  return static_cast<const TrunkWeights*>(source)->chunk_lengths[c];
}

infer::Trunk trunk_of(const TrunkWeights& w) {
  infer::Trunk t;
  t.dims = w.dims;
  t.pono = w.pono, t.chunk_level = w.chunk_level, t.folded = false;
  t.bn_eps = w.bn_eps, t.pono_eps = w.pono_eps;
  t.source = &w;
  t.tensor = model_tensor;
  t.chunk_length = model_chunk_length;
  return t;
}

}  // namespace

core::Tensor predict_on_pool(const TrunkWeights& weights, const core::Tensor& x, std::vector<float>& workspace) {
  const infer::TrunkDims& d = weights.dims;
  const int64_t K = d.nodes, Tin = d.t_in, T = d.t_out;
  if (x.ndim() != 3 || x.dim(1) != K || x.dim(2) != Tin)
    rc::fail("ResChunk::predict: x must be [B, " + std::to_string(K) + ", " + std::to_string(Tin) + "], got " +
             core::shape_str(x.shape()));
  const int64_t B = x.dim(0);
  if (B < 1) rc::fail("ResChunk::predict: empty batch");
  if (B > INT_MAX) rc::fail("ResChunk::predict: a batch of " + std::to_string(B) + " samples is above 2^31 - 1");
  // The pool brings each thread's GEMM scratch; the weights are the model's, native already.
  infer::PlanTarget target;
  target.gemm_in_arena = false;
  target.big_endian = false;
  infer::Plan plan;
  if (!infer::make_plan(d, 0, int(B), &plan, target)) rc::fail("ResChunk::predict: the workspace does not fit size_t");
  const int64_t passes = (B + plan.sub_batch - 1) / plan.sub_batch;
  const kernels::Exec pool = nn::pool_exec();
  const bool share_out = passes >= int64_t(pool.threads) && pool.threads > 1;
  const int64_t lanes = share_out ? pool.threads : 1;  // one region per pass in flight
  constexpr int64_t kLine = int64_t(infer::kRegionAlign / sizeof(float));
  const int64_t region = (int64_t(plan.bytes / sizeof(float)) + kLine - 1) / kLine * kLine;
  const size_t need = size_t(lanes * region + kLine);  // + the slack to a 64-byte aligned start
  if (workspace.size() < need) workspace.assign(need, 0.0f);
  float* base = infer::arena_start(workspace.data());

  const infer::Trunk trunk = trunk_of(weights);
  core::Tensor pred({B, K, T});
  if (!share_out) {  // too few passes to share out: one after another, each kernel on the pool
    infer::predict_pred1(pool, trunk, plan, base, x.data(), B, pred.data());
    return pred;
  }
  // One lane per thread with its own region; a lane takes whole passes from a shared counter
  // (a lane slowed by other work takes fewer) and runs their kernels serially on its thread.
  kernels::Exec serial;
  serial.thread_scratch = pool.thread_scratch;
  serial.self = pool.self;
  std::atomic<int64_t> next{0};
  core::parallel_for(lanes, 1, [&](int64_t l0, int64_t l1) {
    for (int64_t lane = l0; lane < l1; ++lane)
      for (int64_t p = next.fetch_add(1); p < passes; p = next.fetch_add(1)) {
        const int64_t first = p * plan.sub_batch, count = std::min<int64_t>(plan.sub_batch, B - first);
        infer::predict_pred1(serial, trunk, plan, base + lane * region, x.data() + first * K * Tin, count,
                             pred.data() + first * K * T);
      }
  });
  return pred;
}

}  // namespace rc::model

// Arena layout for one prediction (see plan.hpp).
#include "infer/plan.hpp"

#include <cstdint>
#include <limits>

#include "kernels/graph_conv.hpp"

namespace rc::infer {

bool make_plan(const BlobView& v, int batch, Plan* plan, const PlanTarget& target) {
  return make_plan(v.dims(), v.data_bytes, batch, plan, target);
}

bool make_plan(const TrunkDims& v, uint64_t weight_bytes, int batch, Plan* plan, const PlanTarget& target) {
  if (batch < 1) return false;
  const int sub_batch = batch < kSubBatch ? batch : kSubBatch;
  const uint64_t B = uint64_t(sub_batch), K = v.nodes, F = v.hidden, T = v.t_out, n = v.layout.n_chunks;
  const uint64_t wide = F > T ? F : T;
  constexpr uint64_t per_line = kRegionAlign / sizeof(float);
  auto lines = [](uint64_t floats) { return (floats + per_line - 1) / per_line * per_line; };
  uint64_t at = 0;
  bool overflow = false;
  // Reserves n floats on a cache line; every factor is < 2^13, so products of three stay far
  // below 2^64 and the running total is checked.
  auto take = [&](uint64_t floats) {
    const uint64_t start = at;
    at += lines(floats);
    if (at > (uint64_t(1) << 61)) overflow = true;
    return size_t(start);
  };
  Plan p;
  p.sub_batch = sub_batch;
  p.h = take(B * K * F);
  p.z = take(B * K * F);
  p.t1 = take(B * K * F);
  p.t2 = take(B * K * F);
  p.xhat = take(B * K * F);
  p.prod = take(B * K * wide);
  p.chunk_floats = size_t(lines(B * K * T));
  p.chunks = take(n * lines(B * K * T));
  p.stats = take(4 * B * F);  // kernels::pono_forward_scratch(B, F) = 2 B F doubles, in 64 bits
  p.outs = take(n * target.pointer_bytes / sizeof(float) + 1);
  p.lengths = take(n);
  p.owner = take(T);
  // Packing scratch for the largest product: the GraphConvs t_in -> F (start_gcn), F -> F (GC
  // blocks) and F -> T (the decoder's output), at most B samples each.
  if (target.gemm_in_arena) {
    const int64_t b = sub_batch, k = v.nodes, f = v.hidden;
    const bool any = target.any_gemm_block;
    const size_t gemm_in = kernels::graph_conv_forward_gemm_floats(b, k, v.t_in, f, any);
    const size_t gemm_mid = kernels::graph_conv_forward_gemm_floats(b, k, f, f, any);
    const size_t gemm_out = kernels::graph_conv_forward_gemm_floats(b, k, f, v.t_out, any);
    p.gemm_floats = gemm_in > gemm_mid ? gemm_in : gemm_mid;
    if (gemm_out > p.gemm_floats) p.gemm_floats = gemm_out;
    p.gemm = take(p.gemm_floats);
  }
  if (target.big_endian) {
    p.weight_floats = size_t(weight_bytes / 4);
    p.weights = take(weight_bytes / 4);
  }
  const uint64_t bytes = at * sizeof(float) + (kRegionAlign - kArenaAlign);
  // The caller's x [B, K, t_in] and y [B, K, t_out] must be addressable too (batch < 2^31 and
  // K, t_in, t_out < 2^13 each: the products stay below 2^59).
  const uint64_t frames = v.t_in > T ? v.t_in : T;
  if (uint64_t(batch) * K * frames * sizeof(float) > std::numeric_limits<size_t>::max()) overflow = true;
  if (overflow || bytes > std::numeric_limits<size_t>::max()) return false;
  p.bytes = size_t(bytes);
  *plan = p;
  return true;
}

}  // namespace rc::infer

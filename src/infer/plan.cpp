// Arena layout for one prediction (see plan.hpp).
#include "infer/plan.hpp"

#include <bit>
#include <cstdint>
#include <limits>

namespace rc::infer {

bool make_plan(const BlobView& v, int batch, Plan* plan) {
  if (batch < 1) return false;
  const uint64_t B = uint64_t(batch), K = v.nodes, F = v.hidden, T = v.t_out;
  const uint64_t wide = F > T ? F : T;
  constexpr uint64_t per_line = kRegionAlign / sizeof(float);
  uint64_t at = 0;
  bool overflow = false;
  // Reserves n floats; every factor is < 2^13, so products of three stay far below 2^64.
  auto take = [&](uint64_t n) {
    const uint64_t start = at;
    at += (n + per_line - 1) / per_line * per_line;
    if (at > (uint64_t(1) << 61)) overflow = true;
    return start;
  };
  Plan p;
  p.h = size_t(take(B * K * F));
  p.z = size_t(take(B * K * F));
  p.t1 = size_t(take(B * K * F));
  p.t2 = size_t(take(B * K * F));
  p.prod = size_t(take(B * K * wide));
  p.chunk = size_t(take(B * K * T));
  p.stats = size_t(take(4 * F));
  if constexpr (std::endian::native != std::endian::little) {
    p.weight_floats = size_t(v.data_bytes / 4);
    p.weights = size_t(take(v.data_bytes / 4));
  }
  const uint64_t bytes = at * sizeof(float) + (kRegionAlign - kArenaAlign);
  // The caller's x [B, K, t_in] must be addressable too.
  if (B * K * v.t_in * sizeof(float) > std::numeric_limits<size_t>::max()) overflow = true;
  if (overflow || bytes > std::numeric_limits<size_t>::max()) return false;
  p.bytes = size_t(bytes);
  *plan = p;
  return true;
}

}  // namespace rc::infer

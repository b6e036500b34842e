// The workspace plan: where each intermediate of one rc_predict call lives in the caller's
// arena, for a blob's configuration and a batch size. rc_predict runs the network on at most
// kSubBatch samples at a time, so the activation regions are sized for min(batch, kSubBatch) and
// the arena stops growing there; everything is computed in 64 bits and refused if it does not fit
// in size_t (32-bit targets).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

#include "infer/blob_view.hpp"

namespace rc::infer {

inline constexpr size_t kArenaAlign = 16;   // what the caller must provide
inline constexpr size_t kRegionAlign = 64;  // each region starts on a cache line

// Samples per pass of the network. In eval mode each sample's pred_1 depends on that sample alone
// (BatchNorm from running statistics, PONO per sample), and a GEMM's result does not depend on its
// row count (kernels/gemm.hpp), so passes of 8 give the numbers of one pass over the whole batch,
// bit for bit. 8 samples' [8, 63, 256] activations (0.5 MB) stay in L2; 128 samples' (8 MB) do
// not: on the paper H3.6M model, one thread, 6.4 ms per sample in passes of 8 or 16 against
// 8.9 ms in one pass of 128 (`reschunk bench infer --engine core --batch N --threads 1`).
inline constexpr int kSubBatch = 8;

// The 64-byte aligned start of an arena (the plan's offsets count from it; plan.bytes includes
// the slack from a 16-byte aligned arena).
inline float* arena_start(void* arena) {
  unsigned char* raw = static_cast<unsigned char*>(arena);
  return reinterpret_cast<float*>(raw + (kRegionAlign - reinterpret_cast<uintptr_t>(raw) % kRegionAlign) % kRegionAlign);
}

struct Plan {
  int sub_batch = 0;  // samples per pass: min(batch, kSubBatch); the regions below hold that many
  // Float offsets of the regions from the 64-byte aligned start of the arena.
  // (B below = sub_batch).
  size_t h = 0, z = 0, t1 = 0, t2 = 0;  // [B, K, F] trunk state, block state, two layer outputs
  size_t xhat = 0;                      // [B, K, F] a GC layer's pre-activation
  size_t prod = 0;                      // [B, K, max(F, T)] the h W product of a GraphConv
  size_t chunks = 0, chunk_floats = 0;  // n x [B, K, t_out] decoder outputs, one region each
  size_t stats = 0;                     // PONO statistics: 2 B F doubles
  size_t outs = 0, lengths = 0, owner = 0;  // n chunk pointers, n lengths, t_out frame owners
  size_t gemm = 0, gemm_floats = 0;     // GEMM packing scratch
  size_t weights = 0;                   // big-endian hosts: native copy of the tensor data
  size_t weight_floats = 0;             // 0 on little-endian hosts
  size_t bytes = 0;                     // arena bytes to ask for (includes alignment slack)
};

// What the arena's size depends on besides the blob and the batch: the GEMM register block (its
// packing scratch), the pointer size (the chunk pointer table) and the byte order (a big-endian
// host keeps a native copy of the weights).
struct PlanTarget {
  bool any_gemm_block = false;  // scratch for the largest register block of any target
  bool gemm_in_arena = true;    // false: the Exec brings its own GEMM scratch (a thread pool's)
  size_t pointer_bytes = sizeof(void*);
  bool big_endian = std::endian::native != std::endian::little;
};

// false if batch < 1 or a size overflows size_t. The offsets are for this build; with another
// PlanTarget only plan->bytes is meaningful (an arena size for that target).
bool make_plan(const BlobView& v, int batch, Plan* plan, const PlanTarget& target = PlanTarget{});
// The same for a trunk of these sizes whose tensors take weight_bytes (copied into the arena on
// a big-endian target; 0 when the caller's weights are already native, a live model's).
bool make_plan(const TrunkDims& d, uint64_t weight_bytes, int batch, Plan* plan, const PlanTarget& target);

}  // namespace rc::infer

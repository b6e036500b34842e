// The C entry points of reschunk_infer.h: argument checks, blob validation, the workspace plan,
// the big-endian weight copy, then the forward. No heap, no exceptions, no statics to initialise.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "infer/forward.hpp"
#include "infer/plan.hpp"
#include "infer/reschunk_infer.h"

namespace {

using rc::infer::BlobView;
using rc::infer::Plan;

constexpr const char* kMessages[RC_ERR_COUNT] = {
    "ok",
    "a required pointer is NULL",
    "misaligned pointer (blob and arena need 16-byte alignment, x and y 4-byte)",
    "truncated blob: fewer bytes than its header records",
    "not a ResChunk weights blob (bad magic)",
    "unsupported blob version (this library reads versions 1 and 2)",
    "bad byte-order mark (the blob must be stored little-endian, byte for byte)",
    "corrupted blob: checksum mismatch",
    "malformed blob: inconsistent configuration or tensor directory",
    "batch must be >= 1 and small enough for its sizes to fit in size_t",
    "arena too small (see rc_arena_bytes)",
    "x holds a non-finite value (NaN or infinity)",
    "x, y, the arena and the blob must not overlap (two of them share a byte)",
};
static_assert(sizeof(kMessages) / sizeof(kMessages[0]) == RC_ERR_COUNT, "one message per code");

// Whether [a, a + an) and [b, b + bn) share a byte. Only differences of addresses are formed, so
// nothing wraps, not even for a range that ends at the top of the address space.
bool overlaps(const void* a, size_t an, const void* b, size_t bn) {
  const uintptr_t a0 = reinterpret_cast<uintptr_t>(a), b0 = reinterpret_cast<uintptr_t>(b);
  return a0 <= b0 ? b0 - a0 < an : a0 - b0 < bn;
}

// Any two of x, y, the arena and the blob share a byte.
bool any_overlap(const void* x, size_t x_bytes, const void* y, size_t y_bytes, const void* arena, size_t arena_bytes,
                 const void* blob, size_t blob_bytes) {
  return overlaps(x, x_bytes, y, y_bytes) || overlaps(x, x_bytes, arena, arena_bytes) ||
         overlaps(x, x_bytes, blob, blob_bytes) || overlaps(y, y_bytes, arena, arena_bytes) ||
         overlaps(y, y_bytes, blob, blob_bytes) || overlaps(arena, arena_bytes, blob, blob_bytes);
}

}  // namespace

extern "C" {

int rc_blob_info(const void* blob, size_t blob_bytes, rc_info* info) {
  if (!info) return RC_ERR_NULL;
  BlobView v;
  const int rc = rc::infer::parse_blob(blob, blob_bytes, &v);
  if (rc != RC_OK) return rc;
  // Each field from its blob bytes (byte assembly, blob_format.hpp), one store each: copying the
  // view's adjacent fields lets the compiler merge them into one 16-byte load and store, which
  // faults on a core that checks alignment (Cortex-A with SCTLR.A set, or the MMU off).
  using rc::infer::load_u32;
  namespace hdr = rc::infer::hdr;
  info->joints = int(load_u32(v.base + hdr::joints));
  info->nodes = int(load_u32(v.base + hdr::nodes));
  info->t_in = int(load_u32(v.base + hdr::t_in));
  info->t_out = int(load_u32(v.base + hdr::t_out));
  info->n_chunks = int(load_u32(v.base + hdr::n_chunks));
  info->hidden = int(load_u32(v.base + hdr::hidden));
  return RC_OK;
}

size_t rc_arena_bytes(const void* blob, size_t blob_bytes, int batch) {
  BlobView v;
  Plan p;
  if (rc::infer::parse_blob(blob, blob_bytes, &v) != RC_OK || !rc::infer::make_plan(v, batch, &p)) return 0;
  return p.bytes;
}

int rc_predict(const void* blob, size_t blob_bytes, void* arena, size_t arena_bytes, const float* x, int batch,
               float* y) {
  if (!blob || !arena || !x || !y) return RC_ERR_NULL;
  if (reinterpret_cast<uintptr_t>(arena) % rc::infer::kArenaAlign != 0 ||
      reinterpret_cast<uintptr_t>(x) % alignof(float) != 0 || reinterpret_cast<uintptr_t>(y) % alignof(float) != 0)
    return RC_ERR_ALIGNMENT;
  BlobView v;
  const int rc = rc::infer::parse_blob(blob, blob_bytes, &v);
  if (rc != RC_OK) return rc;
  if (batch < 1) return RC_ERR_BATCH;
  Plan p;
  if (!rc::infer::make_plan(v, batch, &p)) return RC_ERR_BATCH;
  if (arena_bytes < p.bytes) return RC_ERR_ARENA_SMALL;
  // make_plan proved batch * nodes * max(t_in, t_out) * 4 fits in size_t: these products do not wrap
  const size_t x_count = size_t(batch) * v.nodes * v.t_in, y_count = size_t(batch) * v.nodes * v.t_out;
  if (any_overlap(x, x_count * sizeof(float), y, y_count * sizeof(float), arena, arena_bytes, blob,
                  size_t(v.total_bytes)))
    return RC_ERR_OVERLAP;
  for (size_t i = 0; i < x_count; ++i)
    if (!std::isfinite(x[i])) return RC_ERR_INPUT;

  // 64-byte aligned start inside the 16-byte aligned arena (the plan includes the slack).
  unsigned char* raw = static_cast<unsigned char*>(arena);
  raw += (rc::infer::kRegionAlign - reinterpret_cast<uintptr_t>(raw) % rc::infer::kRegionAlign) % rc::infer::kRegionAlign;
  float* a = reinterpret_cast<float*>(raw);
  const unsigned char* weights = v.base + v.data_offset;
  if constexpr (std::endian::native != std::endian::little) {
    // Big-endian host: a native-order copy of every tensor word (floats are 4-byte words).
    unsigned char* w = reinterpret_cast<unsigned char*>(a + p.weights);
    for (size_t i = 0; i < p.weight_floats; ++i) {
      const unsigned char* s = weights + 4 * i;
      const uint32_t word = uint32_t(s[0]) | uint32_t(s[1]) << 8 | uint32_t(s[2]) << 16 | uint32_t(s[3]) << 24;
      std::memcpy(w + 4 * i, &word, 4);
    }
    weights = w;
  }
  rc::infer::predict_pred1(v, weights, p, a, x, batch, y);
  return RC_OK;
}

const char* rc_error_string(int code) {
  if (code < 0 || code >= RC_ERR_COUNT) return "unknown error code";
  return kMessages[code];
}

}  // extern "C"

// The C entry points of reschunk_infer.h: argument checks, blob validation (every call, or once
// for an rc_model handle), the workspace plan, the big-endian weight copy, then the forward. No
// heap, no exceptions, no statics to initialise.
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
    "the rc_model handle holds no validated blob (rc_model_init failed or was not called)",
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

// The info fields from the blob's bytes (byte assembly, blob_format.hpp), one store each: copying
// a struct's adjacent fields lets the compiler merge them into one 16-byte load and store, which
// faults on a core that checks alignment (Cortex-A with SCTLR.A set, or the MMU off).
void fill_info(const BlobView& v, rc_info* info) {
  using rc::infer::load_u32;
  namespace hdr = rc::infer::hdr;
  info->joints = int(load_u32(v.base + hdr::joints));
  info->nodes = int(load_u32(v.base + hdr::nodes));
  info->t_in = int(load_u32(v.base + hdr::t_in));
  info->t_out = int(load_u32(v.base + hdr::t_out));
  info->n_chunks = int(load_u32(v.base + hdr::n_chunks));
  info->hidden = int(load_u32(v.base + hdr::hidden));
}

// The pointer checks every prediction makes first.
int check_pointers(const void* arena, const float* x, const float* y) {
  if (!arena || !x || !y) return RC_ERR_NULL;
  if (reinterpret_cast<uintptr_t>(arena) % rc::infer::kArenaAlign != 0 ||
      reinterpret_cast<uintptr_t>(x) % alignof(float) != 0 || reinterpret_cast<uintptr_t>(y) % alignof(float) != 0)
    return RC_ERR_ALIGNMENT;
  return RC_OK;
}

// A prediction over a validated blob: the argument checks that depend on its sizes, then the
// forward. y is written only when the result is RC_OK.
int predict_validated(const BlobView& v, void* arena, size_t arena_bytes, const float* x, int batch, float* y) {
  if (batch < 1) return RC_ERR_BATCH;
  Plan p;
  if (!rc::infer::make_plan(v, batch, &p)) return RC_ERR_BATCH;
  if (arena_bytes < p.bytes) return RC_ERR_ARENA_SMALL;
  // make_plan proved batch * nodes * max(t_in, t_out) * 4 fits in size_t: these products do not wrap
  const size_t x_count = size_t(batch) * v.nodes * v.t_in, y_count = size_t(batch) * v.nodes * v.t_out;
  if (any_overlap(x, x_count * sizeof(float), y, y_count * sizeof(float), arena, arena_bytes, v.base,
                  size_t(v.total_bytes)))
    return RC_ERR_OVERLAP;
  for (size_t i = 0; i < x_count; ++i)
    if (!std::isfinite(x[i])) return RC_ERR_INPUT;

  float* a = rc::infer::arena_start(arena);  // 64-byte aligned inside the 16-byte aligned arena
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
  const rc::infer::BlobWeights source{&v, weights};
  const rc::infer::Trunk trunk = rc::infer::blob_trunk(&source);
  rc::infer::ArenaScratch scratch{a + p.gemm, p.gemm_floats};
  rc::infer::predict_pred1(rc::infer::arena_exec(&scratch), trunk, p, a, x, batch, y);
  return RC_OK;
}

// The handle's private words: a mark that init succeeded (tied to the blob's address) and the view.
struct Handle {
  uint64_t mark;
  BlobView view;
};
static_assert(sizeof(Handle) <= sizeof(rc_model), "rc_model holds the handle");
constexpr uint64_t kHandleMark = 0x52434d4f44454c31ull;  // "RCMODEL1"

uint64_t mark_of(const void* blob) { return kHandleMark ^ uint64_t(reinterpret_cast<uintptr_t>(blob)); }

// The view of an initialised handle, or false. memcpy: rc_model is words, Handle is not.
bool handle_view(const rc_model* model, BlobView* v) {
  if (!model) return false;
  Handle h;
  std::memcpy(static_cast<void*>(&h), model, sizeof h);  // Handle is trivially copyable
  if (h.mark != mark_of(h.view.base) || !h.view.base) return false;
  *v = h.view;
  return true;
}

}  // namespace

extern "C" {

int rc_blob_info(const void* blob, size_t blob_bytes, rc_info* info) {
  if (!info) return RC_ERR_NULL;
  BlobView v;
  const int rc = rc::infer::parse_blob(blob, blob_bytes, &v);
  if (rc != RC_OK) return rc;
  fill_info(v, info);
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
  if (!blob) return RC_ERR_NULL;
  const int pointers = check_pointers(arena, x, y);
  if (pointers != RC_OK) return pointers;
  BlobView v;
  const int rc = rc::infer::parse_blob(blob, blob_bytes, &v);
  if (rc != RC_OK) return rc;
  return predict_validated(v, arena, arena_bytes, x, batch, y);
}

int rc_model_init(rc_model* model, const void* blob, size_t blob_bytes) {
  if (!model) return RC_ERR_NULL;
  std::memset(model, 0, sizeof *model);  // invalid until the blob passes
  Handle h;
  const int rc = rc::infer::parse_blob(blob, blob_bytes, &h.view);
  if (rc != RC_OK) return rc;
  h.mark = mark_of(h.view.base);
  std::memcpy(model, &h, sizeof h);
  return RC_OK;
}

int rc_model_info(const rc_model* model, rc_info* info) {
  BlobView v;
  if (!info) return RC_ERR_NULL;
  if (!handle_view(model, &v)) return model ? RC_ERR_MODEL : RC_ERR_NULL;
  fill_info(v, info);
  return RC_OK;
}

size_t rc_model_arena_bytes(const rc_model* model, int batch) {
  BlobView v;
  Plan p;
  if (!handle_view(model, &v) || !rc::infer::make_plan(v, batch, &p)) return 0;
  return p.bytes;
}

int rc_model_predict(const rc_model* model, void* arena, size_t arena_bytes, const float* x, int batch, float* y) {
  if (!model) return RC_ERR_NULL;
  const int pointers = check_pointers(arena, x, y);
  if (pointers != RC_OK) return pointers;
  BlobView v;
  if (!handle_view(model, &v)) return RC_ERR_MODEL;
  return predict_validated(v, arena, arena_bytes, x, batch, y);
}

const char* rc_error_string(int code) {
  if (code < 0 || code >= RC_ERR_COUNT) return "unknown error code";
  return kMessages[code];
}

}  // extern "C"

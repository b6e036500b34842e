/* reschunk_infer.h - C API of the ResChunk inference core (C99 and C++).
 *
 * Computes ResChunk's prediction pred_1 (paper Sec. 3: GCN trunk with PONO gates, residual
 * chunks through the shared decoder, eval-mode BatchNorm) from a weights blob held in memory.
 * Link with build/libreschunk_infer.a and -lm; nothing else (no C++ runtime, no heap, no
 * threads, no files). The blob is written by `reschunk export --format blob|c-array`
 * (format: docs/blob_format.md); `reschunk inspect M.rcb` prints what it holds.
 *
 * Memory. The blob is only read, in place (it may sit in flash or a read-only mapping). Every
 * intermediate lives in the caller's arena, whose size rc_arena_bytes() gives for a batch size
 * (it stops growing at batch 8: rc_predict runs the network on 8 samples at a time, with the
 * numbers of one pass over the whole batch);
 * nothing is kept between calls, so one arena can serve several blobs and the functions are
 * re-entrant (two threads need two arenas). The core never allocates and never aborts.
 *
 * Alignment. blob and arena: RC_BLOB_ALIGN / RC_ARENA_ALIGN (16) bytes; x and y: float (4).
 *   static float arena[N] __attribute__((aligned(16)));  or  aligned_alloc(16, bytes)
 *
 * Shapes, row-major float32, as the model's input and pred_1 (K = nodes = 3 x joints, node
 * k = 3 j + c is angle-axis component c of joint j):
 *   x [batch, nodes, t_in]    the observed frames
 *   y [batch, nodes, t_out]   the predicted frames
 * x, y, the arena and the blob must not share a byte (any overlap is RC_ERR_OVERLAP).
 *
 * Checks. Every call validates its arguments and the whole blob (magic, version, byte-order mark,
 * sizes, directory, alignment of every tensor, checksum of every byte) before it computes, and
 * returns a code (RC_OK = 0) instead of crashing; x must be finite. On any error y is not
 * written. rc_model_init / rc_model_predict (below) validate the blob once instead of per call. Cost of the checks: one pass of additions over the blob (about 1-2 ms for the
 * 17 MB paper model, BatchNorm folded, on a desktop core).
 *
 * Byte order. Blobs are little-endian on every host. On a big-endian host rc_arena_bytes()
 * includes room for a converted copy of the weights, which rc_predict() makes on every call.
 *
 * Determinism. The result does not depend on the arena's address or previous contents. For a
 * blob that keeps BatchNorm as the model holds it (version 1) it is the prediction of the full
 * model (`reschunk predict` in eval mode) computed by the same kernels; a blob with BatchNorm
 * folded into scale and shift (version 2, the default of `reschunk export`) differs from it by
 * float32 rounding only (docs/blob_format.md gives the measured size of that difference).
 */
#ifndef RESCHUNK_INFER_H
#define RESCHUNK_INFER_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RC_BLOB_ALIGN 16
#define RC_ARENA_ALIGN 16
#define RC_BLOB_VERSION 2 /* the newest blob version this library reads (it reads 1 and 2) */

/* What a blob describes. n_chunks = number of residual chunks the decoder is run for. */
typedef struct rc_info {
  int joints, nodes, t_in, t_out, n_chunks, hidden;
} rc_info;

/* Error codes (rc_error_string gives a one-line description of each). */
enum {
  RC_OK = 0,
  RC_ERR_NULL = 1,          /* a required pointer is NULL */
  RC_ERR_ALIGNMENT = 2,     /* blob/arena not 16-byte aligned, or x/y not float-aligned */
  RC_ERR_TRUNCATED = 3,     /* blob_bytes smaller than the header or than the size it records */
  RC_ERR_MAGIC = 4,         /* not a ResChunk weights blob */
  RC_ERR_VERSION = 5,       /* a blob version this library does not read */
  RC_ERR_BYTE_ORDER = 6,    /* byte-order mark wrong (blob converted or written incorrectly) */
  RC_ERR_CHECKSUM = 7,      /* stored checksum differs from the bytes: corrupted blob */
  RC_ERR_MALFORMED = 8,     /* header, configuration or tensor directory inconsistent */
  RC_ERR_BATCH = 9,         /* batch < 1, or so large that sizes overflow */
  RC_ERR_ARENA_SMALL = 10,  /* arena_bytes < rc_arena_bytes(blob, blob_bytes, batch) */
  RC_ERR_INPUT = 11,        /* x holds NaN or infinity */
  RC_ERR_OVERLAP = 12,      /* two of x, y, the arena and the blob share a byte */
  RC_ERR_MODEL = 13,        /* an rc_model handle that rc_model_init did not fill */
  RC_ERR_COUNT = 14
};

/* Validates the blob and fills *info. 0 = ok, else an error code (info untouched). */
int rc_blob_info(const void* blob, size_t blob_bytes, rc_info* info);

/* Arena bytes rc_predict needs for `batch` samples; 0 if the blob is invalid or batch < 1
 * (or the size does not fit in size_t). Grows with batch up to 8 samples, then stays. */
size_t rc_arena_bytes(const void* blob, size_t blob_bytes, int batch);

/* pred_1 for `batch` samples: x [batch, nodes, t_in] -> y [batch, nodes, t_out]. 0 = ok. */
int rc_predict(const void* blob, size_t blob_bytes, void* arena, size_t arena_bytes, const float* x, int batch,
               float* y);

/* ---- Validate once, predict many times ------------------------------------------------------
 * rc_predict validates the whole blob on every call (one pass of additions over every byte for
 * the checksum, and the directory), which a firmware that predicts in a loop pays each time.
 * rc_model_init does that validation once and records the result in a small caller-owned
 * handle; rc_model_predict then checks only its own arguments (pointers, alignment, batch, arena
 * size, overlaps, finite x) and computes, with the same numbers as rc_predict.
 *
 * What the handle assumes: the blob's bytes stay at the same address and are not modified while
 * the handle is used (the handle points at them and does not look at them again). A blob that
 * may change (reloaded, updated over the air) needs a new rc_model_init. The handle holds no
 * pointer into itself: it may be copied or moved with memcpy. Its fields are private.
 *
 * Per-call cost (`valgrind --tool=callgrind`, docs/inference.md gives the figures and the
 * command): rc_predict = validation (O(blob bytes)) + forward; rc_model_predict = O(1) argument
 * checks + a pass over x (finite) + forward; rc_model_init = the validation once. */
typedef struct rc_model {
  unsigned long long private_words[16]; /* private: the validated view of the blob */
} rc_model;

/* Validates the blob (everything rc_blob_info checks) and fills *model. 0 = ok, else an error
 * code (the handle is then marked invalid: rc_model_predict and rc_model_info on it return
 * RC_ERR_MODEL, rc_model_arena_bytes 0). */
int rc_model_init(rc_model* model, const void* blob, size_t blob_bytes);

/* What the blob describes (as rc_blob_info). 0 = ok. */
int rc_model_info(const rc_model* model, rc_info* info);

/* Arena bytes rc_model_predict needs for `batch` samples (the same as rc_arena_bytes); 0 if the
 * handle is not initialised or batch < 1 (or the size does not fit in size_t). */
size_t rc_model_arena_bytes(const rc_model* model, int batch);

/* pred_1 for `batch` samples, as rc_predict, without validating the blob again. 0 = ok. */
int rc_model_predict(const rc_model* model, void* arena, size_t arena_bytes, const float* x, int batch, float* y);

/* A static one-line description of a code ("unknown error code" for others). Never NULL. */
const char* rc_error_string(int code);

#ifdef __cplusplus
}
#endif

#endif /* RESCHUNK_INFER_H */

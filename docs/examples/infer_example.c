/* infer_example.c - the inference core from C, using only reschunk_infer.h (docs/inference.md).
 *
 *   infer_example MODEL.rcb X.f32 Y.f32 BATCH
 *
 * Loads a weights blob (written by `reschunk export --format blob`), reads BATCH samples
 * x [BATCH, nodes, t_in] as raw float32 in the host's byte order, predicts pred_1 and writes
 * y [BATCH, nodes, t_out] the same way. On a microcontroller the blob would be a const array in
 * flash (`--format c-array`) and the arena a static buffer; here both come from the C library.
 * Build: cc -std=c99 -Isrc/infer infer_example.c build/libreschunk_infer.a -lm
 * The test suite builds and runs this file (tests/infer/c_example_test.cpp). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reschunk_infer.h"

/* C99 has no aligned_alloc: over-allocate and round up (keep `raw` to free it). */
static void* alloc_aligned(size_t bytes, size_t align, void** raw) {
  unsigned char* p;
  *raw = malloc(bytes + align);
  if (!*raw) return NULL;
  p = (unsigned char*)*raw;
  return p + (align - (size_t)((unsigned long)p % align)) % align;
}

/* Whole file into a 16-byte aligned buffer (the blob's required alignment). */
static void* read_file(const char* path, size_t* bytes, void** raw) {
  FILE* f = fopen(path, "rb");
  void* buf = NULL;
  long n;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) > 0 && fseek(f, 0, SEEK_SET) == 0) {
    buf = alloc_aligned((size_t)n, RC_BLOB_ALIGN, raw);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
      free(*raw);
      *raw = NULL;
      buf = NULL;
    }
    *bytes = (size_t)n;
  }
  fclose(f);
  return buf;
}

/* Every exit after the first allocation goes through `done`, which frees what was taken; a
 * failed write leaves no output file behind. */
int main(int argc, char** argv) {
  size_t blob_bytes = 0, x_bytes = 0, arena_bytes, y_count;
  void *blob, *arena = NULL, *blob_raw = NULL, *x_raw = NULL, *arena_raw = NULL;
  float *x, *y = NULL;
  rc_info info;
  int batch, rc, written, status = 2;
  char partial[4096];
  FILE* out;
  if (argc != 5 || (batch = atoi(argv[4])) < 1) {
    fprintf(stderr, "usage: infer_example MODEL.rcb X.f32 Y.f32 BATCH\n");
    return 2;
  }
  blob = read_file(argv[1], &blob_bytes, &blob_raw);
  if (!blob) {
    fprintf(stderr, "%s: cannot read\n", argv[1]);
    goto done;
  }
  rc = rc_blob_info(blob, blob_bytes, &info);
  if (rc != RC_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], rc_error_string(rc));
    goto done;
  }
  x = (float*)read_file(argv[2], &x_bytes, &x_raw);
  if (!x || x_bytes != (size_t)batch * info.nodes * info.t_in * sizeof(float)) {
    fprintf(stderr, "%s: expected %d x %d x %d float32 values\n", argv[2], batch, info.nodes, info.t_in);
    goto done;
  }
  arena_bytes = rc_arena_bytes(blob, blob_bytes, batch);
  arena = alloc_aligned(arena_bytes, RC_ARENA_ALIGN, &arena_raw);
  y_count = (size_t)batch * info.nodes * info.t_out;
  y = (float*)malloc(y_count * sizeof(float));
  if (!arena || !y) {
    fprintf(stderr, "out of memory\n");
    goto done;
  }
  rc = rc_predict(blob, blob_bytes, arena, arena_bytes, x, batch, y);
  if (rc != RC_OK) {
    fprintf(stderr, "rc_predict: %s\n", rc_error_string(rc));
    goto done;
  }
  /* Written under a temporary name and renamed when complete: a failed write leaves no file. */
  if (strlen(argv[3]) + sizeof ".partial" > sizeof partial) {
    fprintf(stderr, "%s: path too long\n", argv[3]);
    goto done;
  }
  sprintf(partial, "%s.partial", argv[3]);
  out = fopen(partial, "wb");
  if (!out) {
    fprintf(stderr, "%s: cannot open for writing\n", partial);
    goto done;
  }
  written = fwrite(y, sizeof(float), y_count, out) == y_count;
  if (fclose(out) != 0) written = 0;
  if (!written || rename(partial, argv[3]) != 0) {
    remove(partial);
    fprintf(stderr, "%s: cannot write\n", argv[3]);
    goto done;
  }
  printf("joints %d nodes %d t_in %d t_out %d chunks %d hidden %d: arena %lu bytes, y[0] = %.9g\n", info.joints,
         info.nodes, info.t_in, info.t_out, info.n_chunks, info.hidden, (unsigned long)arena_bytes, (double)y[0]);
  status = 0;
done:
  free(y);
  free(arena_raw);
  free(x_raw);
  free(blob_raw);
  return status;
}

/* infer_cost.c - one call of each C API entry point on a blob, for instruction counts.
 *
 *   infer_cost MODEL.rcb
 *
 * Calls rc_predict, rc_model_init and rc_model_predict once each at batch 1 (x = 0.01 (k mod
 * 100) for value k), so each function's inclusive count is one call's. Run it under
 * `valgrind --tool=callgrind` and read each function's inclusive count (`make infer-cost`,
 * docs/inference.md). Exit 0 when both predictions agree bit for bit. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reschunk_infer.h"

static void* aligned16(size_t bytes, void** raw) {
  unsigned char* p;
  *raw = malloc(bytes + 16);
  if (!*raw) return NULL;
  p = (unsigned char*)*raw;
  return p + (16 - (size_t)((unsigned long)p % 16)) % 16;
}

int main(int argc, char** argv) {
  FILE* f;
  long n;
  size_t bytes, arena_bytes, i, nx, ny;
  void *blob_raw, *arena_raw, *blob, *arena;
  float *x, *y1, *y2;
  rc_info info;
  rc_model model;
  int rc1, rc2, rc3, same;
  if (argc != 2 || !(f = fopen(argv[1], "rb"))) {
    fprintf(stderr, "usage: infer_cost MODEL.rcb\n");
    return 2;
  }
  if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) <= 0 || fseek(f, 0, SEEK_SET) != 0) return 2;
  bytes = (size_t)n;
  blob = aligned16(bytes, &blob_raw);
  if (!blob || fread(blob, 1, bytes, f) != bytes) return 2;
  fclose(f);
  if (rc_blob_info(blob, bytes, &info) != RC_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], rc_error_string(rc_blob_info(blob, bytes, &info)));
    return 2;
  }
  arena_bytes = rc_arena_bytes(blob, bytes, 1);
  arena = aligned16(arena_bytes, &arena_raw);
  nx = (size_t)info.nodes * (size_t)info.t_in;
  ny = (size_t)info.nodes * (size_t)info.t_out;
  x = malloc(nx * sizeof *x);
  y1 = malloc(ny * sizeof *y1);
  y2 = malloc(ny * sizeof *y2);
  if (!arena || !x || !y1 || !y2) return 2;
  for (i = 0; i < nx; ++i) x[i] = 0.01f * (float)(i % 100);
  rc1 = rc_predict(blob, bytes, arena, arena_bytes, x, 1, y1);
  rc2 = rc_model_init(&model, blob, bytes);
  rc3 = rc_model_predict(&model, arena, arena_bytes, x, 1, y2);
  same = memcmp(y1, y2, ny * sizeof *y1) == 0;
  printf("rc_predict %d, rc_model_init %d, rc_model_predict %d, same output: %s\n", rc1, rc2, rc3, same ? "yes" : "no");
  free(blob_raw), free(arena_raw), free(x), free(y1), free(y2);
  return rc1 == RC_OK && rc2 == RC_OK && rc3 == RC_OK && same ? 0 : 1;
}

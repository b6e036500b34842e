/* time_core.c - median wall time of whole rc_predict calls at batch 1 (validation and checksum
 * included, as `reschunk bench infer --engine core --batch 1 --threads 1` times them), on a blob
 * file. Used by data_tools/bench_core_portable.sh to compare the core built with and without
 * -march=native without building the whole program twice.
 *   time_core MODEL.rcb REPS */
#define _ISOC11_SOURCE
#define _POSIX_C_SOURCE 200112L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "reschunk_infer.h"

static int cmp(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  FILE* f;
  long n;
  void *blob, *arena;
  rc_info info;
  size_t ab;
  float *x, *y;
  double* t;
  int reps, i, rc;
  if (argc != 3 || (reps = atoi(argv[2])) < 1 || !(f = fopen(argv[1], "rb"))) {
    fprintf(stderr, "usage: time_core MODEL.rcb REPS\n");
    return 2;
  }
  if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) <= 0 || fseek(f, 0, SEEK_SET) != 0) return 2;
  blob = aligned_alloc(64, ((size_t)n + 63) / 64 * 64);
  if (!blob || fread(blob, 1, (size_t)n, f) != (size_t)n) return 2;
  fclose(f);
  if ((rc = rc_blob_info(blob, (size_t)n, &info)) != RC_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], rc_error_string(rc));
    return 2;
  }
  ab = rc_arena_bytes(blob, (size_t)n, 1);
  arena = aligned_alloc(64, (ab + 63) / 64 * 64);
  x = malloc(sizeof(float) * (size_t)info.nodes * (size_t)info.t_in);
  y = malloc(sizeof(float) * (size_t)info.nodes * (size_t)info.t_out);
  t = malloc(sizeof(double) * (size_t)reps);
  if (!arena || !x || !y || !t) return 2;
  for (i = 0; i < info.nodes * info.t_in; ++i) x[i] = 0.001f * (float)(i % 101);
  for (i = 0; i < reps + 2; ++i) {  /* two warm-up calls */
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    rc = rc_predict(blob, (size_t)n, arena, ab, x, 1, y);
    clock_gettime(CLOCK_MONOTONIC, &b);
    if (rc != RC_OK) {
      fprintf(stderr, "rc_predict: %s\n", rc_error_string(rc));
      return 2;
    }
    if (i >= 2) t[i - 2] = (double)(b.tv_sec - a.tv_sec) * 1e3 + (double)(b.tv_nsec - a.tv_nsec) * 1e-6;
  }
  qsort(t, (size_t)reps, sizeof *t, cmp);
  printf("arena %zu bytes, median %.2f ms, min %.2f ms (%d calls), y[0] = %.9g\n", ab, t[reps / 2], t[0], reps, y[0]);
  return 0;
}

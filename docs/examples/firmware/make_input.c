/* make_input MODEL.rcb X.f32 : one input sample x [nodes, t_in] for the firmware test, as float32
 * in the host's byte order, from a fixed linear congruential generator (values in [-1, 1)). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "reschunk_infer.h"

int main(int argc, char** argv) {
  static uint64_t words[(64u << 20) / 8]; /* the blob, 16-byte aligned; 64 MiB at most */
  FILE *in, *out;
  size_t bytes, i, n;
  uint32_t state = 12345u;
  rc_info info;
  int rc;
  if (argc != 3) {
    fprintf(stderr, "usage: make_input MODEL.rcb X.f32\n");
    return 2;
  }
  if (!(in = fopen(argv[1], "rb"))) {
    fprintf(stderr, "%s: cannot read\n", argv[1]);
    return 2;
  }
  bytes = fread(words, 1, sizeof words, in);
  fclose(in);
  if ((rc = rc_blob_info(words, bytes, &info)) != RC_OK) {
    fprintf(stderr, "%s: %s\n", argv[1], rc_error_string(rc));
    return 2;
  }
  if (!(out = fopen(argv[2], "wb"))) {
    fprintf(stderr, "%s: cannot write\n", argv[2]);
    return 2;
  }
  n = (size_t)info.nodes * (size_t)info.t_in;
  for (i = 0; i < n; ++i) {
    float v;
    state = state * 1664525u + 1013904223u;
    v = (float)(int32_t)(state >> 8) / 8388608.0f - 1.0f; /* (state >> 8) / 2^23 - 1 */
    if (fwrite(&v, sizeof v, 1, out) != 1) {
      fprintf(stderr, "%s: write failed\n", argv[2]);
      fclose(out);
      remove(argv[2]);
      return 2;
    }
  }
  if (fclose(out) != 0) {
    fprintf(stderr, "%s: write failed\n", argv[2]);
    remove(argv[2]);
    return 2;
  }
  return 0;
}

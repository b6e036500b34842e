/* Peak float throughput of one x86-64 core, for reading the GEMM and portable-build figures in
 * docs/inference.md: 12 independent chains per loop, no memory traffic.
 *   AVX-512: vfmadd on zmm (16 floats, 2 flops each); SSE2: mulps + addps (4 floats, 1 flop each).
 * Build and run (x86-64 with AVX-512):
 *   gcc -std=c99 -O2 -mavx512f data_tools/peak_flops.c -o peak_flops && ./peak_flops
 * Two copies pinned to different cores show whether the cores share the units:
 *   taskset -c 0 ./peak_flops & taskset -c 1 ./peak_flops
 * Unpinned, the scheduler may start both on one core for the whole short run (seen on the
 * 2-core machine: 108 + 108 GFLOP/s unpinned, 207 + 200 pinned, 201-215 alone). */
#define _POSIX_C_SOURCE 199309L  /* clock_gettime under -std=c99 */
#include <immintrin.h>
#include <stdio.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define KEEP12(r) __asm__ volatile("" ::"v"(r##0), "v"(r##1), "v"(r##2), "v"(r##3), "v"(r##4), "v"(r##5), \
                                   "v"(r##6), "v"(r##7), "v"(r##8), "v"(r##9), "v"(r##10), "v"(r##11))

static void avx512(long iters) {
  const __m512 b = _mm512_set1_ps(1.0000001f), c = _mm512_set1_ps(1e-7f);
  __m512 z0 = _mm512_set1_ps(0), z1 = _mm512_set1_ps(1), z2 = _mm512_set1_ps(2), z3 = _mm512_set1_ps(3);
  __m512 z4 = _mm512_set1_ps(4), z5 = _mm512_set1_ps(5), z6 = _mm512_set1_ps(6), z7 = _mm512_set1_ps(7);
  __m512 z8 = _mm512_set1_ps(8), z9 = _mm512_set1_ps(9), z10 = _mm512_set1_ps(10), z11 = _mm512_set1_ps(11);
  const double t0 = now();
  for (long i = 0; i < iters; ++i) {
    z0 = _mm512_fmadd_ps(z0, b, c), z1 = _mm512_fmadd_ps(z1, b, c), z2 = _mm512_fmadd_ps(z2, b, c);
    z3 = _mm512_fmadd_ps(z3, b, c), z4 = _mm512_fmadd_ps(z4, b, c), z5 = _mm512_fmadd_ps(z5, b, c);
    z6 = _mm512_fmadd_ps(z6, b, c), z7 = _mm512_fmadd_ps(z7, b, c), z8 = _mm512_fmadd_ps(z8, b, c);
    z9 = _mm512_fmadd_ps(z9, b, c), z10 = _mm512_fmadd_ps(z10, b, c), z11 = _mm512_fmadd_ps(z11, b, c);
    KEEP12(z);
  }
  const double t = now() - t0;
  const __m512 s = _mm512_add_ps(_mm512_add_ps(z0, z11), _mm512_add_ps(z5, z6));
  printf("AVX-512 FMA:   %6.1f GFLOP/s (check %g)\n", (double)iters * 12 * 32 / t * 1e-9, _mm512_reduce_add_ps(s));
}

static void sse2(long iters) {
  const __m128 b = _mm_set1_ps(1.0000001f), c = _mm_set1_ps(1e-7f);
  __m128 x0 = _mm_set1_ps(0), x1 = _mm_set1_ps(1), x2 = _mm_set1_ps(2), x3 = _mm_set1_ps(3);
  __m128 x4 = _mm_set1_ps(4), x5 = _mm_set1_ps(5), x6 = _mm_set1_ps(6), x7 = _mm_set1_ps(7);
  __m128 x8 = _mm_set1_ps(8), x9 = _mm_set1_ps(9), x10 = _mm_set1_ps(10), x11 = _mm_set1_ps(11);
  const double t0 = now();
  for (long i = 0; i < iters; ++i) {  /* six multiply chains, six add chains */
    x0 = _mm_mul_ps(x0, b), x1 = _mm_add_ps(x1, c), x2 = _mm_mul_ps(x2, b), x3 = _mm_add_ps(x3, c);
    x4 = _mm_mul_ps(x4, b), x5 = _mm_add_ps(x5, c), x6 = _mm_mul_ps(x6, b), x7 = _mm_add_ps(x7, c);
    x8 = _mm_mul_ps(x8, b), x9 = _mm_add_ps(x9, c), x10 = _mm_mul_ps(x10, b), x11 = _mm_add_ps(x11, c);
    KEEP12(x);
  }
  const double t = now() - t0;
  float o[4];
  _mm_storeu_ps(o, _mm_add_ps(_mm_add_ps(x0, x1), _mm_add_ps(x10, x11)));
  printf("SSE2 mul+add:  %6.1f GFLOP/s (check %g)\n", (double)iters * 12 * 4 / t * 1e-9, o[0]);
}

int main(void) {
  avx512(200000000L);
  sse2(200000000L);
  return 0;
}

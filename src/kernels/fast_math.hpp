// Float32 exp, tanh and sigmoid for the elementwise kernels, written branch-free in portable C++
// so that a loop over an array vectorises (libm's scalar tanhf/expm1f took about half of a
// prediction's time). Every select is a bit mask (`pick`), not `?:`: GCC turned some `?:` back
// into branches after inlining and then left the loop scalar. No table, no intrinsics, no
// rounding-mode or FMA assumption: the same source gives the same bits wherever float is IEEE
// binary32 with round-to-nearest, which -ffp-contract=off keeps (the Makefile's global flag).
//
// Error against double-precision std::exp / std::tanh, measured on every float of the range
// (docs/numerics.md "Elementwise functions" has the command): exp_f32 1.221 ulp on [-87.3, 88.7),
// tanh_f32 1.343 ulp on [-12, 12) (glibc's tanhf: 2.189), sigmoid_f32 2.481 ulp on [-80, 20);
// tests/kernels/fast_math_test.cpp holds these bounds on a sample of every 1021st float. NaN in
// gives NaN out; +-inf, overflow and signed zeros behave as std::exp and std::tanh do; exp's
// subnormal results are correct to 0.778 ulp of the smallest subnormal.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace rc::kernels {

// c ? a : b as bit operations, which vectorise as compare + and/andnot/or.
inline float pick(bool c, float a, float b) {
  const uint32_t m = 0u - uint32_t(c);
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & m) | (std::bit_cast<uint32_t>(b) & ~m));
}

// exp(x) = 2^n exp(r), n = round(x / ln 2), r = x - n ln 2 in [-ln2/2, ln2/2] (Cody-Waite split
// of ln 2: n * kLn2Hi is exact for |n| < 2^9 because kLn2Hi has 9 trailing zero bits).
inline float exp_f32(float x) {
  constexpr float kLog2e = 1.44269504088896341f;
  constexpr float kLn2Hi = 0.693145751953125f;       // 0x3f317200
  constexpr float kLn2Lo = 1.428606765330187e-06f;   // ln 2 - kLn2Hi
  constexpr float kRound = 12582912.0f;               // 1.5 * 2^23: adding it rounds to an integer
  // Beyond these bounds the result is inf or 0 anyway; NaN is replaced here (no float-to-int
  // conversion of NaN) and restored at the end.
  const bool nan = !(x == x);
  float xs = pick(x < -104.0f, -104.0f, x);
  xs = pick(xs > 89.0f, 89.0f, xs);
  xs = pick(nan, 0.0f, xs);
  const float nf = (xs * kLog2e + kRound) - kRound;
  const float r = (xs - nf * kLn2Hi) - nf * kLn2Lo;
  // Taylor polynomial of exp on |r| <= 0.347 to degree 7: truncation error below 5e-9 relative.
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  // 2^n as two factors 2^n1 2^n2, each a normal float, so that n in [-150, 129] covers both the
  // subnormal results and the overflow to inf.
  const int32_t n = int32_t(nf);
  const int32_t n1 = n >> 1;  // floor(n / 2): arithmetic shift (defined since C++20)
  const int32_t n2 = n - n1;
  const float s1 = std::bit_cast<float>(uint32_t(n1 + 127) << 23);
  const float s2 = std::bit_cast<float>(uint32_t(n2 + 127) << 23);
  const float y = (p * s1) * s2;
  return pick(nan, x, y);
}

// tanh(x): for |x| < 0.625 the odd polynomial x + x z P(z), z = x^2 (coefficients from
// data_tools/fit_tanh_poly.py, relative error 1.7e-8 before rounding); otherwise
// sign(x) (1 - 2 / (exp(2|x|) + 1)), where no cancellation hurts because tanh(|x|) > 0.55.
// |x| is capped at 10 for exp: tanh rounds to 1 in float from |x| = 9.01 on.
inline float tanh_f32(float x) {
  const float ax = std::fabs(x);
  const float z = x * x;
  float p = -6.096714176e-03f;
  p = p * z + 2.099717967e-02f;
  p = p * z - 5.385090783e-02f;
  p = p * z + 1.333276927e-01f;
  p = p * z - 3.333332837e-01f;
  const float small = pick(x == 0.0f, x, x + x * (z * p));  // keeps the sign of -0
  const float capped = pick(ax > 10.0f, 10.0f, ax);            // NaN stays NaN, and so does the result
  const float large = std::copysign(1.0f - 2.0f / (exp_f32(2.0f * capped) + 1.0f), x);
  return pick(ax < 0.625f, small, large);
}

// sigmoid(x) = 1 / (1 + exp(-x)) (the PONO gate, Eq. 2).
inline float sigmoid_f32(float x) { return 1.0f / (1.0f + exp_f32(-x)); }

}  // namespace rc::kernels

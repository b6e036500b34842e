// The project's random numbers, bit for bit as docs/rng.md specifies them (contract: rng.hpp).
//
//   Rng: xoshiro256** (Blackman & Vigna) with its state filled by four splitmix64 outputs.
//   NumpyRandomState::randint: numpy's legacy masked-rejection bounded integers on MT19937
//   (evaluation protocols, section 2), which fixes the SRNN/Martinez test start frames.
// Nothing here uses std:: distributions: their algorithms are implementation-defined.
#include "core/rng.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace rc::core {
namespace {

inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

inline uint64_t splitmix64(uint64_t& x) {
  x += 0x9e3779b97f4a7c15ULL;
  uint64_t z = x;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Smallest 2^k - 1 >= v.
inline uint64_t mask_for(uint64_t v) {
  v |= v >> 1;
  v |= v >> 2;
  v |= v >> 4;
  v |= v >> 8;
  v |= v >> 16;
  v |= v >> 32;
  return v;
}

}  // namespace

uint64_t splitmix64_first(uint64_t seed) { return splitmix64(seed); }

Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (auto& word : s_) word = splitmix64(x);
}

uint64_t Rng::next_u64() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

// The top 24 bits: exactly representable, so the float is exact and < 1.
float Rng::uniform() { return static_cast<float>(next_u64() >> 40) * 0x1.0p-24f; }

double Rng::uniform_double() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

// Box-Muller, cosine branch only, no cached second value: u1 = 1 - U1 lies in (0, 1] so the log
// is finite.
float Rng::normal() {
  const double u1 = 1.0 - uniform_double();
  const double u2 = uniform_double();
  const double r = std::sqrt(-2.0 * std::log(u1));
  return static_cast<float>(r * std::cos(2.0 * 3.14159265358979323846 * u2));
}

// Eq. 6 noise, in float32 as the reference computes -log(eps - log(U + eps)).
float Rng::gumbel(double eps) { return gumbel_of_uniform(uniform(), eps); }

float Rng::gumbel_of_uniform(float u, double eps) {
  const float e = static_cast<float>(eps);
  const float inner = std::log(u + e);
  return -std::log(e - inner);
}

bool Rng::bernoulli(float p) { return uniform() < p; }

// Masked rejection: draw next_u64() & mask until the value is < n.
uint64_t Rng::below(uint64_t n) {
  if (n == 0) fail("Rng::below: the range must be non-empty (n >= 1)");
  const uint64_t mask = mask_for(n - 1);
  for (;;) {
    const uint64_t v = next_u64() & mask;
    if (v < n) return v;
  }
}

int64_t NumpyRandomState::randint(int64_t low, int64_t high) {
  if (high <= low) {
    fail("randint: high must be greater than low, got low=" + std::to_string(low) +
         " high=" + std::to_string(high));
  }
  const uint64_t r = static_cast<uint64_t>(high) - 1 - static_cast<uint64_t>(low);
  if (r == 0) return low;   // numpy consumes nothing here
  if (r == 0xFFFFFFFFULL) return low + static_cast<int64_t>(next32());
  if (r < 0xFFFFFFFFULL) {
    const uint32_t mask = static_cast<uint32_t>(mask_for(r));
    for (;;) {
      const uint32_t v = next32() & mask;
      if (v <= r) return low + static_cast<int64_t>(v);
    }
  }
  const uint64_t mask = mask_for(r);
  for (;;) {
    const uint64_t hi = next32();
    const uint64_t v = ((hi << 32) | next32()) & mask;
    if (v <= r) return static_cast<int64_t>(static_cast<uint64_t>(low) + v);
  }
}

}  // namespace rc::core

// Deterministic random numbers, specified bit for bit in docs/rng.md so any implementation can
// reproduce them: no std:: distributions (their algorithms are not specified by the standard).
//
//   Rng: xoshiro256** seeded through splitmix64(seed).
//     next_u64()    the raw 64-bit output
//     uniform()     float in [0, 1): (next_u64() >> 40) * 2^-24
//     normal()      Box-Muller in double from two uniform doubles, returned as float
//     gumbel()      -log(eps - log(U + eps)), eps = 1e-10, U = uniform() (Eq. 6 noise; as the
//                   reference draws it)
//     bernoulli(p)  uniform() < p
//   NumpyRandomState: MT19937 with init_genrand(seed) (std::mt19937 is exactly that generator)
//     and numpy's legacy RandomState.randint(low, high) masked-rejection algorithm
//     (docs/protocols.md §2).
#pragma once

#include <array>
#include <cstdint>
#include <random>

namespace rc::core {

// The first output of splitmix64 started at `seed` (docs/rng.md): a well-mixed seed derived from
// another, e.g. one per random stream of a training run.
uint64_t splitmix64_first(uint64_t seed);

class Rng {
 public:
  explicit Rng(uint64_t seed = 0);
  uint64_t next_u64();
  float uniform();
  double uniform_double();       // (next_u64() >> 11) * 2^-53, in [0, 1)
  float normal();
  float gumbel(double eps = 1e-10);
  bool bernoulli(float p);
  uint64_t below(uint64_t n);    // uniform integer in [0, n), by rejection (unbiased)
  // gumbel()'s transform of one uniform U: -log(eps - log(U + eps)) in float32.
  static float gumbel_of_uniform(float u, double eps = 1e-10);

  std::array<uint64_t, 4> state() const { return s_; }   // for checkpoints
  void set_state(const std::array<uint64_t, 4>& s) { s_ = s; }

 private:
  std::array<uint64_t, 4> s_{};
};

class NumpyRandomState {
 public:
  explicit NumpyRandomState(uint32_t seed) : mt_(seed) {}
  uint32_t next32() { return static_cast<uint32_t>(mt_()); }
  int64_t randint(int64_t low, int64_t high);  // high exclusive; throws if high <= low

 private:
  std::mt19937 mt_;
};

}  // namespace rc::core

#!/usr/bin/env python3
"""Golden values for rc::core::Rng, computed independently of the C++ code (docs/rng.md).

A direct transcription of the specification: splitmix64 seeding, xoshiro256**, and the derived
uniform / normal / gumbel / below draws. Python integers are masked to 64 bits; the float32
Gumbel steps use numpy float32 arithmetic. tests/core/rng_test.cpp holds the printed values.

    python3 data_tools/rng_golden.py
"""
import math

import numpy as np

M64 = (1 << 64) - 1


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & M64


class Xoshiro:
    def __init__(self, seed):
        x = seed & M64
        self.s = []
        for _ in range(4):  # splitmix64
            x = (x + 0x9E3779B97F4A7C15) & M64
            z = x
            z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
            z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
            self.s.append(z ^ (z >> 31))

    def next(self):
        s = self.s
        result = (rotl((s[1] * 5) & M64, 7) * 9) & M64
        t = (s[1] << 17) & M64
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        return result

    def uniform(self):
        return np.float32((self.next() >> 40) * 2.0 ** -24)

    def uniform_double(self):
        return (self.next() >> 11) * 2.0 ** -53

    def normal(self):
        u1 = 1.0 - self.uniform_double()
        u2 = self.uniform_double()
        return np.float32(math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2))

    def gumbel(self, eps=1e-10):
        e = np.float32(eps)
        u = self.uniform()
        return -np.log(e - np.log(u + e))

    def below(self, n):
        mask = n - 1
        for shift in (1, 2, 4, 8, 16, 32):
            mask |= mask >> shift
        while True:
            v = self.next() & mask
            if v < n:
                return v


def counter_bits(key, i):
    """Element i of a counter stream (docs/rng.md "Counter streams")."""
    z = (key + (i + 1) * 0x9E3779B97F4A7C15) & M64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return z ^ (z >> 31)


def counter_uniform(key, i):
    return np.float32((counter_bits(key, i) >> 40) * 2.0 ** -24)


def main():
    for seed in (0, 42):
        g = Xoshiro(seed)
        print("seed %d next_u64:" % seed, [g.next() for _ in range(4)])
        g = Xoshiro(seed)
        print("seed %d uniform:" % seed, ["%.9g" % g.uniform() for _ in range(3)])
    g = Xoshiro(7)
    print("seed 7 normal:", ["%.9g" % g.normal() for _ in range(4)])
    g = Xoshiro(7)
    print("seed 7 gumbel:", ["%.9g" % g.gumbel() for _ in range(4)])
    g = Xoshiro(3)
    print("seed 3 below(10) x10, below(2^40) x2:", [g.below(10) for _ in range(10)], [g.below(1 << 40) for _ in range(2)])
    print("counter_bits(42, 0..2):", [counter_bits(42, i) for i in range(3)])
    key = Xoshiro(5).next()  # the key a mask drawn first from Rng(5) gets
    p = np.float32(0.3)
    keep = np.float32(1.0) / (np.float32(1.0) - p)
    print("Rng(5) key %d, dropout p=0.3 mask 0..11:" % key,
          ["%.9g" % (keep if counter_uniform(key, i) >= p else 0.0) for i in range(12)])
    print("Rng(5) key, gumbel 0..3:",
          ["%.9g" % -np.log(np.float32(1e-10) - np.log(counter_uniform(key, i) + np.float32(1e-10))) for i in range(4)])


if __name__ == "__main__":
    main()

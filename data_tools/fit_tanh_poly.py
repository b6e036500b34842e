#!/usr/bin/env python3
"""Derives the small-argument tanh polynomial of src/kernels/fast_math.hpp.

For |x| < X_SMALL the kernel computes tanh(x) = x + x z P(z), z = x^2, with P of degree DEGREE.
P interpolates f(z) = (tanh(sqrt z)/sqrt z - 1)/z at the Chebyshev points of [0, X_SMALL^2],
which is within a few percent of the minimax polynomial: f's nearest singularity is the pole of
tanh at x = i pi/2 (z = -pi^2/4), far from the interval, so the coefficients converge fast.
Prints the coefficients (highest degree first, as the Horner loop uses them) and the largest
relative error of x + x z P(z) against tanh(x) in double precision, i.e. before float rounding.

Usage: python3 data_tools/fit_tanh_poly.py        (numpy only)
"""
import numpy as np

X_SMALL = 0.625
DEGREE = 4


def f(z):
    x = np.sqrt(z)
    return (np.tanh(x) / x - 1.0) / z


def main():
    hi = X_SMALL * X_SMALL
    k = np.arange(DEGREE + 1)
    nodes = 0.5 * hi * (1.0 + np.cos((2 * k + 1) * np.pi / (2 * (DEGREE + 1))))
    coeffs = np.polyfit(nodes, f(nodes), DEGREE)  # exact interpolation: DEGREE + 1 nodes
    x = np.linspace(1e-4, X_SMALL, 200001)
    z = x * x
    approx = x + x * z * np.polyval(coeffs, z)
    rel = np.max(np.abs(approx / np.tanh(x) - 1.0))
    for c in coeffs:
        print(f"{np.float32(c).item():.9e}f")
    print(f"max relative error before rounding: {rel:.3e} ({rel / 2.0**-24:.3f} half-ulp of float)")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""numpy/OpenBLAS GFLOP/s on the hot GEMM shapes of `reschunk bench gemm`, for comparison.

Same shapes, same best-of-reps timing after one warm-up call; the BLAS thread count comes from
the environment:

    OPENBLAS_NUM_THREADS=1 python3 data_tools/gemm_openblas.py
    OPENBLAS_NUM_THREADS=2 python3 data_tools/gemm_openblas.py
"""
import os
import time

import numpy as np

# (trans, m, k, n, batch), as in src/app/bench_command.cpp
SHAPES = [("NN", 8064, 256, 256, 1), ("NT", 8064, 256, 256, 1), ("TN", 256, 8064, 256, 1),
          ("NN", 63, 63, 32768, 1), ("NN", 63, 63, 256, 128), ("TN", 63, 63, 32768, 1),
          ("NT", 63, 32768, 63, 1)]


def best_time(f, reps):
    f()
    best = float("inf")
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def main(reps=10):
    rng = np.random.default_rng(0)
    mk = lambda *s: rng.random(s, dtype=np.float32) - 0.5
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    for trans, m, k, n, batch in SHAPES:
        a = mk(k, m).T if trans[0] == "T" else mk(m, k)
        if batch > 1:
            b = mk(batch, k, n)
            f = lambda: np.matmul(a, b)
        else:
            b = mk(n, k).T if trans[1] == "T" else mk(k, n)
            f = lambda: a @ b
        t = best_time(f, reps)
        print("openblas m=%d k=%d n=%d threads=%s gflops=%.2f  trans=%s batch=%d"
              % (m, k, n, threads, 2.0 * m * n * k * batch / t * 1e-9, trans, batch))


if __name__ == "__main__":
    main()

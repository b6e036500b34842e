#!/bin/sh
# The inference core built without -march (the portable build a port compiles) against
# -march=native, timed in the same minute on the same blob: compiles the core's files as the
# Makefile does (-O3, -fno-exceptions -fno-rtti, -ffp-contract=fast for the GEMM micro-kernel
# only) twice, links each with data_tools/time_core.c, and runs them alternately.
#   sh data_tools/bench_core_portable.sh MODEL.rcb [REPS]     (blob: reschunk export --format blob)
set -eu
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: bench_core_portable.sh MODEL.rcb [REPS]" >&2; exit 2; }
BLOB=$1 REPS=${2:-15}
TMP=${TMPDIR:-/tmp}/bench_core_$$
trap 'rm -rf "$TMP"' EXIT
FILES="$(ls src/infer/*.cpp) src/kernels/activations.cpp src/kernels/batch_norm.cpp src/kernels/gc_layer.cpp
  src/kernels/gemm.cpp src/kernels/gemm_micro.cpp src/kernels/graph_conv.cpp src/kernels/pono.cpp src/kernels/reduce.cpp
  src/kernels/residual_chunks.cpp"
build() {  # name march-flags
    mkdir -p "$TMP/$1"
    for f in $FILES; do
        extra=-ffp-contract=off
        if [ "$f" = src/kernels/gemm_micro.cpp ]; then
            extra=-ffp-contract=fast
            # as the Makefile: 512-bit vectors for the kernel on AVX-512 hosts
            if [ -n "$2" ] && ${CXX:-g++} $2 -dM -E -x c++ /dev/null | grep -q __AVX512F__; then extra="$extra -mprefer-vector-width=512"; fi
        fi
        ${CXX:-g++} -std=c++20 -Isrc -O3 $2 -fno-exceptions -fno-rtti $extra -c "$f" -o "$TMP/$1/$(basename "$f" .cpp).o"
    done
    ${AR:-ar} rcs "$TMP/$1/lib.a" "$TMP/$1"/*.o
    ${CC:-cc} -std=c11 -O2 -Isrc/infer data_tools/time_core.c "$TMP/$1/lib.a" -lm -o "$TMP/$1/time_core"
}
build native -march=native
build portable ""
for round in 1 2; do
    printf 'native   (-march=native): '; "$TMP/native/time_core" "$BLOB" "$REPS"
    printf 'portable (no -march):     '; "$TMP/portable/time_core" "$BLOB" "$REPS"
done

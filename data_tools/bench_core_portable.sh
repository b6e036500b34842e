#!/bin/sh
# The inference core built without -march (the portable build a port compiles) against
# -march=native and -march=x86-64-v3 (AVX2, no AVX-512; skipped where the host lacks AVX2), timed
# in the same minutes on the same blob: compiles the core's files as the Makefile does (-O3,
# -fno-exceptions -fno-rtti, -ffp-contract=fast for the GEMM micro-kernel only) per build, links
# each with data_tools/time_core.c, and runs them alternately. Prints time_core's median wall time
# of REPS calls and the CPU time per call, (user time of 2 REPS calls - of REPS calls) / REPS
# (/usr/bin/time; the file read and set-up cancel), the steadier figure on a shared machine.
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
BUILDS="native portable"
build native -march=native
build portable ""
if grep -q avx2 /proc/cpuinfo 2>/dev/null; then build v3 -march=x86-64-v3; BUILDS="native v3 portable"; fi
user_s() { /usr/bin/time -f %U "$@" 2>&1 >/dev/null | tail -1; }
for round in 1 2 3; do
    for b in $BUILDS; do
        case $b in native) label='native   (-march=native):    ';; v3) label='x86-64-v3 (AVX2, no AVX-512):';;
                   portable) label='portable (no -march):       ';; esac
        wall=$("$TMP/$b/time_core" "$BLOB" "$REPS")
        u1=$(user_s "$TMP/$b/time_core" "$BLOB" "$REPS") u2=$(user_s "$TMP/$b/time_core" "$BLOB" $((2 * REPS)))
        echo "$label $wall; cpu per call $(awk -v a="$u1" -v b="$u2" -v n="$REPS" 'BEGIN { printf "%.2f ms", (b - a) * 1000 / n }')"
    done
done

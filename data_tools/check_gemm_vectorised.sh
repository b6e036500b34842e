#!/bin/sh
# Shows that the GEMM micro-kernel's inner loop is vectorised without -march flags, on x86-64
# (SSE2 baseline), aarch64 (NEON baseline) and armhf with NEON (-mfpu=neon): compiles
# src/kernels/gemm_micro.cpp as the Makefile does (-O3 -ffp-contract=fast), disassembles
# gemm_micro_kernel and counts its packed single-precision multiply/add instructions (one per
# vector of the 4x8 block and k step: 8 fmla, or 8 mul + 8 add, in the loop). Exit status 1 if a
# target has none, i.e. its loop is scalar.
#   sh data_tools/check_gemm_vectorised.sh        (cross compilers: make cross-tools ARCH=...)
set -u
cd "$(dirname "$0")/.." || exit 2
SRC=src/kernels/gemm_micro.cpp
TMP=${TMPDIR:-/tmp}/gemm_vec_$$
mkdir -p "$TMP" || exit 2
trap 'rm -rf "$TMP"' EXIT
status=0
check() {  # name compiler objdump flags packed-regex
    name=$1 cxx=$2 objdump=$3 flags=$4 packed=$5
    if ! command -v "$cxx" >/dev/null 2>&1; then echo "$name: $cxx not installed (skipped)"; return; fi
    "$cxx" -std=c++20 -O3 -ffp-contract=fast $flags -Isrc -c "$SRC" -o "$TMP/$name.o" || { status=1; return; }
    "$objdump" -d --no-show-raw-insn "$TMP/$name.o" | awk '/<.*gemm_micro_kernel.*>:/{on=1;next} /^$/{on=0} on' > "$TMP/$name.s"
    n_packed=$(grep -Ec "$packed" "$TMP/$name.s")
    n_all=$(grep -c . "$TMP/$name.s")
    echo "$name ($flags): $n_all instructions, $n_packed packed float multiply/add"
    if [ "$n_packed" -eq 0 ]; then echo "  NOT vectorised"; status=1; fi
}
check x86-64 g++ objdump "" '(mulps|addps|vfmadd...ps)'
check aarch64 aarch64-linux-gnu-g++ aarch64-linux-gnu-objdump "" 'f(mla|mul|add)[[:space:]]+v[0-9]+\.4s'
check armhf arm-linux-gnueabihf-g++ arm-linux-gnueabihf-objdump "-mfpu=neon" 'v(mla|mul|add)\.f32[[:space:]]+q'
exit $status

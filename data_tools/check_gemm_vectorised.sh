#!/bin/sh
# Shows that the GEMM micro-kernel's inner loop is vectorised without -march flags, on x86-64
# (SSE2 baseline), aarch64 (NEON baseline) and armhf with NEON (-mfpu=neon), and with AVX2 but
# no AVX-512 (-march=x86-64-v3, the 4x16 block: 8 FMAs per k step): compiles
# src/kernels/gemm_micro.cpp as the Makefile does (-O3 -ffp-contract=off), disassembles
# gemm_micro_kernel and counts its packed single-precision multiply/add instructions (one per
# vector of the 4x8 block and k step: 8 fmla, or 8 mul + 8 add, in the loop). Exit status 1 if a
# target has none, i.e. its loop is scalar, or if the loop has more than 3 instructions per packed
# one (spills or shuffles: the AVX2 loop once had 633 instructions for 32 packed FMAs).
#   sh data_tools/check_gemm_vectorised.sh [-v]   (-v: print each inner loop;
#                                                  cross compilers: make cross-tools ARCH=...)
set -u
cd "$(dirname "$0")/.." || exit 2
SRC=src/kernels/gemm_micro.cpp
TMP=${TMPDIR:-/tmp}/gemm_vec_$$
mkdir -p "$TMP" || exit 2
trap 'rm -rf "$TMP"' EXIT
status=0
VERBOSE=0
[ "${1:-}" = -v ] && VERBOSE=1
# The inner loop: the conditional backward branch of gemm_micro_kernel whose body (branch target
# .. branch) holds the most packed multiply/adds (an unconditional jump back is not a loop's end); prints its instruction count and its packed count, and with
# -v the loop itself.
check() {  # name compiler objdump flags packed-regex
    name=$1 cxx=$2 objdump=$3 flags=$4 packed=$5
    if ! command -v "$cxx" >/dev/null 2>&1; then echo "$name: $cxx not installed (skipped)"; return; fi
    "$cxx" -std=c++20 -O3 -ffp-contract=off $flags -Isrc -c "$SRC" -o "$TMP/$name.o" || { status=1; return; }
    "$objdump" -d --no-show-raw-insn "$TMP/$name.o" | awk '/<.*gemm_micro_kernel.*>:/{on=1;next} /^$/{on=0} on' > "$TMP/$name.s"
    awk -v re="$packed" -v out="$TMP/$name.loop" '
        function hex(h,   i, v) { v = 0; h = tolower(h)
          for (i = 1; i <= length(h); i++) v = v * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1
          return v }
        { a = $1; sub(":", "", a); addr[NR] = hex(a); line[NR] = $0; tgt[NR] = -1
          if ($2 != "jmp" && $2 != "b")
            for (f = 3; f < NF; f++) if ($f ~ /^[0-9a-f]+$/ && substr($(f + 1), 1, 1) == "<") tgt[NR] = hex($f) }
        END {
          best = 0
          for (i = 1; i <= NR; i++) if (tgt[i] >= 0 && tgt[i] < addr[i]) {
            n = 0; for (j = 1; j <= i; j++) if (addr[j] >= tgt[i] && line[j] ~ re) n++
            if (n > best) { best = n; bi = i }
          }
          if (best == 0) { print "0 0"; exit }
          n = 0; for (j = 1; j <= bi; j++) if (addr[j] >= tgt[bi]) { n++; print line[j] > out }
          print n, best
        }' "$TMP/$name.s" > "$TMP/$name.count"
    read -r n_loop n_packed < "$TMP/$name.count"
    n_all=$(grep -c . "$TMP/$name.s")
    echo "$name ($cxx -O3 $flags): kernel $n_all instructions; inner loop $n_loop instructions, $n_packed packed float multiply/add"
    [ "$VERBOSE" = 1 ] && [ -f "$TMP/$name.loop" ] && sed 's/^/    /' "$TMP/$name.loop"
    if [ "$n_packed" -eq 0 ]; then echo "  NOT vectorised"; status=1
    elif [ "$n_loop" -gt $((3 * n_packed)) ]; then echo "  loop is mostly not arithmetic (spills or shuffles)"; status=1; fi
}
check x86-64 g++ objdump "" '(mulps|addps|vfmadd...ps)'
check x86-64-v3 g++ objdump "-march=x86-64-v3" 'vfmadd...ps'
check aarch64 aarch64-linux-gnu-g++ aarch64-linux-gnu-objdump "" 'f(mla|mul|add)[[:space:]]+v[0-9]+\.4s'
check armhf arm-linux-gnueabihf-g++ arm-linux-gnueabihf-objdump "-mfpu=neon" 'v(mla|mul|add)\.f32[[:space:]]+q'
exit $status

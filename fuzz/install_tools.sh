#!/usr/bin/env bash
# Makes sure $FUZZ_CXX (default clang++) can build a libFuzzer binary with ASan and UBSan; if it
# cannot, installs Debian's clang and the libFuzzer runtime of that clang version
# (libclang-rt-N-dev on Debian 12; libclang-common-N-dev on older releases). Needs apt and root
# only when something is missing.
set -euo pipefail
CXX="${FUZZ_CXX:-clang++}"

works() {
  local dir
  dir="$(mktemp -d)"
  printf '%s\n' '#include <cstdint>' '#include <cstddef>' \
    'extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }' > "$dir/t.cpp"
  "$CXX" -fsanitize=fuzzer,address,undefined "$dir/t.cpp" -o "$dir/t" > /dev/null 2>&1
  local ok=$?
  rm -rf "$dir"
  return $ok
}

if works; then exit 0; fi
if ! command -v apt-get > /dev/null; then
  echo "fuzz: $CXX cannot build libFuzzer binaries and apt-get is not available; install clang with its libFuzzer runtime" >&2
  exit 1
fi
echo "fuzz: installing clang and the libFuzzer runtime from Debian" >&2
if ! command -v "$CXX" > /dev/null; then
  apt-get update && apt-get install -y clang
fi
major="$("$CXX" --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -1)"
apt-get update
apt-get install -y "libclang-rt-${major}-dev" || apt-get install -y "libclang-common-${major}-dev"
if ! works; then
  echo "fuzz: $CXX still cannot build libFuzzer binaries (clang $major)" >&2
  exit 1
fi

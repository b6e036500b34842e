#!/bin/sh
# check_symbols.sh TRIPLE LIB : what the archive needs from outside itself (nm -u less what its own
# members define), printed one per line; fails if any of it is C++ runtime, atomics, threads or
# I/O (the core must link with the C library and libgcc alone).
set -eu
nm=$1-nm
lib=$2
$nm -u "$lib" | awk 'NF == 2 && $1 == "U" { print $2 }' | sort -u > "$lib.undef"
$nm --defined-only "$lib" | awk 'NF == 3 { print $3 }' | sort -u > "$lib.def"
comm -23 "$lib.undef" "$lib.def"
bad=$(comm -23 "$lib.undef" "$lib.def" | grep -E '^(_Z|__cxa|__gxx|_Unwind|__atomic|__sync|pthread|malloc|free|calloc|realloc|abort|printf|fprintf|puts|fwrite|__errno)' || true)
rm -f "$lib.undef" "$lib.def"
if [ -n "$bad" ]; then
  echo "check_symbols.sh: $lib needs more than the C library and libgcc:" $bad >&2
  exit 1
fi

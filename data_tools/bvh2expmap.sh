#!/bin/sh
# bvh2expmap.sh IN.bvh OUT.txt -- convert a BVH file to exponential-map text (one frame per
# line: root position, then one rotation vector per joint in the field's row-vector
# convention; see docs/motion_formats.md). A thin wrapper around `reschunk convert`.
set -u
prog=bvh2expmap.sh
. "$(dirname "$0")/common.sh"
check_args "$prog" "$#" 2 2 "IN.bvh OUT.txt"
need_reschunk "$prog"
exec "$RESCHUNK" convert --in "$1" --out "$2" --to expmap

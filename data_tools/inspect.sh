#!/bin/sh
# inspect.sh FILE -- summarise a motion file (.txt expmap text, .bvh, .csv): joints, frames,
# frame rate, value ranges per channel group, NaN/Inf count. Wraps `reschunk inspect`.
set -u
prog=inspect.sh
. "$(dirname "$0")/common.sh"
check_args "$prog" "$#" 1 1 FILE
need_reschunk "$prog"
exec "$RESCHUNK" inspect "$1"

#!/bin/sh
# inspect.sh FILE -- summarise a motion file (.txt expmap text, .bvh, .csv): joints, frames,
# frame rate, value ranges per channel group, NaN/Inf count. Wraps `reschunk inspect`.
set -u
prog=inspect.sh
if [ "$#" -ne 1 ]; then
    echo "usage: $prog FILE" >&2
    exit 2
fi
. "$(dirname "$0")/common.sh"
need_reschunk "$prog"
exec "$RESCHUNK" inspect "$1"

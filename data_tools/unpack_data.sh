#!/bin/sh
# unpack_data.sh [DEST] -- unpack and check the Human3.6M and CMU archives into DEST (default:
# build/data in the repository), using the shared data folder's unpack.sh. The shared folder
# is ../shared next to the repository unless RESCHUNK_SHARED names another.
set -u
prog=unpack_data.sh
. "$(dirname "$0")/common.sh"
check_args "$prog" "$#" 0 1 "[DEST]"
SHARED=${RESCHUNK_SHARED:-$REPO_DIR/../shared}
UNPACK=$SHARED/data/unpack.sh
if [ ! -f "$UNPACK" ]; then
    echo "$prog: $UNPACK not found (set RESCHUNK_SHARED to the folder holding data/)" >&2
    exit 2
fi
DEST=${1:-$REPO_DIR/build/data}
mkdir -p "$DEST" || exit 2
exec sh "$UNPACK" "$DEST"

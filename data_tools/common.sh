# Shared by the data_tools wrappers (sourced, not run): finds the repository root and the
# reschunk program. RESCHUNK_BIN overrides the program (default: <repo>/build/reschunk).
case $0 in
    */*) TOOLS_DIR=${0%/*} ;;
    *) TOOLS_DIR=. ;;
esac
REPO_DIR=$(cd "$TOOLS_DIR/.." && pwd) || { echo "cannot find the repository root" >&2; exit 2; }
RESCHUNK=${RESCHUNK_BIN:-$REPO_DIR/build/reschunk}
need_reschunk() {
    if [ ! -x "$RESCHUNK" ]; then
        echo "$1: reschunk program not found at $RESCHUNK (run 'make' in $REPO_DIR, or set RESCHUNK_BIN)" >&2
        exit 2
    fi
}
# check_args PROG COUNT MIN MAX USAGE: exit 2 with "usage: PROG USAGE" unless MIN <= COUNT <= MAX.
check_args() {
    if [ "$2" -lt "$3" ] || [ "$2" -gt "$4" ]; then
        echo "usage: $1 $5" >&2
        exit 2
    fi
}

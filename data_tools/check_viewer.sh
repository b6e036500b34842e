#!/bin/sh
# The animated figure in a real browser (`make viewer-check`; not part of `make test`):
#
#   data_tools/check_viewer.sh OUT_DIR
#
# Writes three pages with the reschunk program: the demo's held-out second
# (predict --hold-out --figure X.html: observed, ground truth, prediction), the demo clip alone
# (render --bvh) and its predicted continuation (render --bvh --model). For each page it opens
# PAGE#frame=0 and a later frame in headless Chromium (a fresh empty profile per run, no network
# services), takes a screenshot of each and the DOM of the later one with the console log, and
# requires: the page drew the frame it was asked for (<body data-frame="N">), no script error
# (no data-error attribute) and no console line other than the page's own
# "reschunk viewer: frame N of M"; and in every skeleton panel (the page's data-panels boxes)
# drawn pixels in both screenshots and pixels that differ between them (data_tools/ppm_diff.cpp
# on the screenshots converted by netpbm's pngtopnm). Installs Debian's chromium and netpbm when
# missing. Exit status 0 on a pass. The screenshots stay in OUT_DIR.
set -eu
. "$(dirname "$0")/common.sh"
need_reschunk check_viewer.sh
check_args data_tools/check_viewer.sh $# 1 1 OUT_DIR
OUT=$1
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

if ! command -v chromium >/dev/null || ! command -v pngtopnm >/dev/null; then
    apt-get update && apt-get install -y chromium netpbm
fi
"${CXX:-g++}" -std=c++20 -O2 -Wall -Wextra -o "$OUT/ppm_diff" "$REPO_DIR/data_tools/ppm_diff.cpp"

EX=$REPO_DIR/docs/examples/cmu_walking.txt
MODEL=$REPO_DIR/docs/models/cmu.rcb
"$RESCHUNK" predict --checkpoint "$MODEL" --input "$EX" --hold-out --figure "$OUT/held_out.html" >/dev/null 2>&1
"$RESCHUNK" convert --in "$EX" --out "$OUT/walk.bvh" >/dev/null
"$RESCHUNK" render --bvh "$OUT/walk.bvh" --out "$OUT/clip.html" >/dev/null
"$RESCHUNK" render --bvh "$OUT/walk.bvh" --model "$MODEL" --out "$OUT/continued.html" >/dev/null

# chromium ARGS...: headless, a new empty profile each time, nothing fetched in the background.
browser() {
    profile=$(mktemp -d "$OUT/profile.XXXXXX")
    status=0
    timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$profile" --force-device-scale-factor=1 --window-size=900,700 "$@" || status=$?
    rm -rf "$profile"
    return $status
}

fail=0
# check PAGE LATER_FRAME PANELS
check() {
    page=$1 later=$2 panels=$3
    name=$(basename "$page" .html)
    for f in 0 "$later"; do
        browser --screenshot="$OUT/$name-frame$f.png" "file://$page#frame=$f" >/dev/null 2>&1
        pngtopnm "$OUT/$name-frame$f.png" > "$OUT/$name-frame$f.ppm"
    done
    browser --enable-logging=stderr --v=0 --dump-dom "file://$page#frame=$later" > "$OUT/$name.dom" 2> "$OUT/$name.log"
    body=$(grep -o '<body[^>]*>' "$OUT/$name.dom" || true)
    case $body in
        *"data-frame=\"$later\""*) ;;
        *) echo "$name: the page did not draw frame $later: $body" >&2; fail=1 ;;
    esac
    case $body in *data-error*) echo "$name: script error: $body" >&2; fail=1 ;; esac
    others=$(grep 'CONSOLE' "$OUT/$name.log" | grep -v '"reschunk viewer: frame '"$later"' of ' || true)
    if [ -n "$others" ] || ! grep -q '"reschunk viewer: frame '"$later"' of ' "$OUT/$name.log"; then
        echo "$name: console: expected only 'reschunk viewer: frame $later of ...', got:" >&2
        grep 'CONSOLE' "$OUT/$name.log" >&2 || echo "(no console line)" >&2
        fail=1
    fi
    boxes=$(printf '%s\n' "$body" | sed -n 's/.*data-panels="\([0-9,;]*\)".*/\1/p' | tr ';' ' ')
    count=$(printf '%s\n' $boxes | grep -c , || true)
    if [ "$count" -ne "$panels" ]; then
        echo "$name: expected $panels skeleton panels, the page reports '$boxes'" >&2
        fail=1
        return
    fi
    status=0
    # shellcheck disable=SC2086  # one argument per box
    "$OUT/ppm_diff" "$OUT/$name-frame0.ppm" "$OUT/$name-frame$later.ppm" 200 $boxes > "$OUT/$name.diff" || status=$?
    sed "s/^/$name frame 0 vs $later: /" "$OUT/$name.diff"
    [ $status -eq 0 ] || fail=1
}

check "$OUT/held_out.html" 40 3
check "$OUT/clip.html" 75 1
check "$OUT/continued.html" 40 2
if [ $fail -ne 0 ]; then
    echo "check_viewer.sh: FAILED (screenshots in $OUT)" >&2
    exit 1
fi
echo "check_viewer.sh: every page drew the requested frames with no console error; the skeletons differ between frame 0 and the later frame (screenshots in $OUT)"

#!/usr/bin/env bash
# Ships a trained CMU checkpoint as docs/models/NAME.rcb and re-records everything that depends on it:
#
#   data_tools/record_shipped_model.sh [--name NAME] CHECKPOINT ["DESCRIPTION"]   (run from anywhere; `make` first)
#
# NAME: cmu (default; the paper configuration, the model `make demo` runs) or cmu_small (the
# microcontroller-sized configuration docs/configs/cmu_small.cfg). DESCRIPTION (one line of Markdown,
# e.g. the run and the selection rule) goes into docs/models/README.md beside the checkpoint's
# training state as `reschunk inspect` prints it.
#
# 1. reschunk export --checkpoint CHECKPOINT --format blob --out docs/models/NAME.rcb   (the shipped model)
# 2. reschunk export --checkpoint CHECKPOINT --out TMP/state.tns                        (its state dict)
# 3. data_tools/oracle_shipped_golden.py: the PyTorch oracle's pred_1 and mpjpe_mm on four windows
#    of the shipped clip docs/examples/cmu_walking.txt -> tests/eval/shipped_NAME_golden.inc
#    (the numbers the golden test tests/eval/shipped_model_test.cpp holds the blob to; they come from
#    the oracle, not from this project's code)
# 4. the demo command on that blob: docs/models/NAME_walking.svg and the held-out mpjpe table,
#    written into docs/models/README.md between the model's "recorded" markers with the
#    checkpoint's and blob's sha256
# 5. build/reschunk_tests --gtest_filter='ShippedCmuModel.*:ShippedCmuSmallModel.*:BlobPredictor*'
#
# The checkpoint is only read. Needs /usr/bin/python3 with torch and numpy and the shared oracle
# folder ($RESCHUNK_SHARED/oracle, default ../shared/oracle beside the checkout).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
NAME=cmu
if [ "${1:-}" = --name ]; then
  NAME="${2:-}"
  shift 2 || true
fi
case "$NAME" in
  cmu | cmu_small) ;;
  *) echo "record_shipped_model.sh: --name '$NAME': expected cmu or cmu_small" >&2; exit 2 ;;
esac
if [ $# -lt 1 ] || [ $# -gt 2 ] || [ ! -f "$1" ]; then
  echo "usage: data_tools/record_shipped_model.sh [--name cmu|cmu_small] CHECKPOINT [\"DESCRIPTION\"]  (a CMU checkpoint written by reschunk train)" >&2
  exit 2
fi
DESCRIPTION="${2:-}"
CKPT="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
BIN="$ROOT/build/reschunk"
ORACLE="${RESCHUNK_SHARED:-$ROOT/../shared}/oracle"
PY=/usr/bin/python3
[ -x "$BIN" ] || { echo "record_shipped_model.sh: $BIN missing: run make first" >&2; exit 2; }
[ -f "$ORACLE/reschunk_oracle.py" ] || { echo "record_shipped_model.sh: no oracle in $ORACLE (set RESCHUNK_SHARED)" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT

CLIP=docs/examples/cmu_walking.txt
BLOB=docs/models/$NAME.rcb
GOLDEN=tests/eval/shipped_${NAME}_golden.inc
FIGURE=docs/models/${NAME}_walking.svg
DOC=docs/models/README.md
# The command as the provenance and the README markers of this model's recorded block name it.
NAME_FLAG=""
[ "$NAME" = cmu ] || NAME_FLAG=" --name $NAME"
MARK="recorded by data_tools/record_shipped_model.sh$NAME_FLAG"
CKPT_SHA="$(sha256sum "$CKPT" | cut -d' ' -f1)"
CKPT_STATE="$("$BIN" inspect "$CKPT" | { grep -E '^(kind:|step |epochs done:|samples drawn:)' || true; } | paste -sd ';' | sed 's/;/; /g')"

echo "+ reschunk export (blob)"
"$BIN" export --checkpoint "$CKPT" --format blob --out "$TMP/model.rcb"
echo "+ reschunk export (state dict for the oracle)"
"$BIN" export --checkpoint "$CKPT" --out "$TMP/state.tns"
echo "+ oracle_shipped_golden.py"
"$PY" data_tools/oracle_shipped_golden.py --tns "$TMP/state.tns" --clip "$CLIP" --oracle "$ORACLE" --out "$TMP/golden.inc" \
  --blob "$BLOB" --provenance "checkpoint sha256 $CKPT_SHA ($CKPT_STATE)
command: data_tools/record_shipped_model.sh$NAME_FLAG CHECKPOINT (reschunk export --checkpoint CHECKPOINT --out state.tns; then
  /usr/bin/python3 data_tools/oracle_shipped_golden.py --tns state.tns --clip $CLIP --blob $BLOB --out $GOLDEN)"
mv "$TMP/model.rcb" "$BLOB"
mv "$TMP/golden.inc" "$GOLDEN"

echo "+ the demo command (make demo runs it on docs/models/cmu.rcb)"
DEMO_OUT="$("$BIN" predict --checkpoint "$BLOB" --input "$CLIP" --hold-out --figure "$TMP/figure.svg" 2>&1)"
echo "$DEMO_OUT"
mv "$TMP/figure.svg" "$FIGURE"
BLOB_SHA="$(sha256sum "$BLOB" | cut -d' ' -f1)"
BLOB_BYTES="$(stat -c %s "$BLOB")"
{
  echo "<!-- $MARK: begin (do not edit by hand) -->"
  echo
  [ -z "$DESCRIPTION" ] || echo "* $DESCRIPTION"
  echo "* checkpoint: $CKPT_STATE; sha256 \`$CKPT_SHA\`"
  echo "* \`$BLOB\`: $BLOB_BYTES bytes, sha256 \`$BLOB_SHA\`"
  echo "* recorded $(date -u +%Y-%m-%d)"
  echo
  echo "\`build/reschunk predict --checkpoint $BLOB --input $CLIP --hold-out --figure $FIGURE\`"
  [ "$NAME" != cmu ] || echo "(what \`make demo\` runs, figure into build/demo/):"
  echo
  echo "$DEMO_OUT" | grep '^|'
  echo
  echo "<!-- $MARK: end -->"
} > "$TMP/recorded.md"
"$PY" - "$DOC" "$TMP/recorded.md" "$MARK" <<'EOF'
import sys
doc, rec, mark = sys.argv[1], open(sys.argv[2]).read(), sys.argv[3]
text = open(doc).read()
begin, end = f"<!-- {mark}: begin", f"<!-- {mark}: end -->\n"
if begin not in text or end not in text:
    print(f"record_shipped_model.sh: {doc} has no '{begin}' ... '{end.strip()}' markers: add them where the block goes", file=sys.stderr)
    sys.exit(2)
b = text.index(begin)
e = text.index(end) + len(end)
open(doc, "w").write(text[:b] + rec + text[e:])
EOF
echo "updated $DOC, $GOLDEN, $BLOB, $FIGURE"

echo "+ golden test"
make -s build/reschunk_tests
(cd build && RESCHUNK_SOURCE="$ROOT" ./reschunk_tests --gtest_filter='ShippedCmuModel.*:ShippedCmuSmallModel.*:BlobPredictor*')
echo "done: commit $BLOB $GOLDEN $FIGURE $DOC"

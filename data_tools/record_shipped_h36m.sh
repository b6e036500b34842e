#!/usr/bin/env bash
# Ships a trained H3.6M checkpoint as docs/models/h36m.rcb and re-records its golden numbers:
#
#   data_tools/record_shipped_h36m.sh CHECKPOINT   (run from anywhere; `make` first)
#
# 1. reschunk export --checkpoint CHECKPOINT --format blob --out docs/models/h36m.rcb   (the shipped model)
# 2. reschunk export --checkpoint CHECKPOINT --out TMP/state.tns                        (its state dict)
# 3. data_tools/oracle_shipped_golden.py --synthetic: the PyTorch oracle's pred_1 on two formula
#    windows -> tests/eval/shipped_h36m_golden.inc (H3.6M data may not be shipped, so no clip)
# 4. build/reschunk_tests --gtest_filter='ShippedH36mModel.*'
# Its results on the test split (docs/results.md) come from `reschunk eval` with the data folder.
# The CMU model has its own script (record_shipped_model.sh: clip, demo and figure too).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "usage: data_tools/record_shipped_h36m.sh CHECKPOINT  (an H3.6M checkpoint written by reschunk train)" >&2
  exit 2
fi
CKPT="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
BIN="$ROOT/build/reschunk"
ORACLE="${RESCHUNK_SHARED:-$ROOT/../shared}/oracle"
[ -x "$BIN" ] || { echo "record_shipped_h36m.sh: $BIN missing: run make first" >&2; exit 2; }
[ -f "$ORACLE/reschunk_oracle.py" ] || { echo "record_shipped_h36m.sh: no oracle in $ORACLE (set RESCHUNK_SHARED)" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
CKPT_STATE="$("$BIN" inspect "$CKPT" | { grep -E '^(kind:|step |epochs done:|samples drawn:)' || true; } | paste -sd ';' | sed 's/;/; /g')"

"$BIN" export --checkpoint "$CKPT" --format blob --out "$TMP/h36m.rcb"
"$BIN" export --checkpoint "$CKPT" --out "$TMP/state.tns"
/usr/bin/python3 data_tools/oracle_shipped_golden.py --tns "$TMP/state.tns" --synthetic --oracle "$ORACLE" \
  --out "$TMP/golden.inc" --provenance "checkpoint sha256 $(sha256sum "$CKPT" | cut -d' ' -f1) ($CKPT_STATE)
command: data_tools/record_shipped_h36m.sh CHECKPOINT"
mv "$TMP/h36m.rcb" docs/models/h36m.rcb
mv "$TMP/golden.inc" tests/eval/shipped_h36m_golden.inc
echo "docs/models/h36m.rcb: $(stat -c %s docs/models/h36m.rcb) bytes, sha256 $(sha256sum docs/models/h36m.rcb | cut -d' ' -f1)"
make -s build/reschunk_tests
(cd build && RESCHUNK_SOURCE="$ROOT" ./reschunk_tests --gtest_filter='ShippedH36mModel.*')
echo "done: commit docs/models/h36m.rcb tests/eval/shipped_h36m_golden.inc"

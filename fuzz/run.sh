#!/usr/bin/env bash
# Runs libFuzzer harnesses for a bounded time each, starting from the committed seed corpora.
#   fuzz/run.sh BUILD_DIR SECONDS TARGET...      (make fuzz-smoke: every target, 30 s each)
# New inputs go to BUILD_DIR/corpus/TARGET (the committed fuzz/corpus/TARGET is only read), a
# finding is saved as BUILD_DIR/artifacts/TARGET-crash-... and makes the script exit non-zero
# after the remaining targets ran. The harnesses run side by side, one per core. Limits: 10 s per
# input, 2 GiB RSS, 1 GiB per allocation.
# The summary gives per target the executions (libFuzzer's stat::number_of_executed_units), the
# wall time and the last coverage line (cov: edges, ft: features, corp: corpus units/bytes).
set -uo pipefail
build="$1"
seconds="$2"
shift 2
# As many harnesses at once as there are cores (each is one process on one core).
parallel="$(nproc 2>/dev/null || echo 1)"

run_one() {  # target -> BUILD_DIR/fuzz_TARGET.log, and its summary line in BUILD_DIR/fuzz_TARGET.summary
  local t="$1" log="$build/fuzz_$1.log" start rc wall execs cov
  mkdir -p "$build/corpus/$t" "$build/artifacts"
  echo "fuzz $t: ${seconds} s" >&2
  start=$(date +%s)
  "$build/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "$build/corpus/$t" "fuzz/corpus/$t" > "$log" 2>&1
  rc=$?
  wall=$(( $(date +%s) - start ))
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  cov="$(grep -o 'cov: [0-9]* ft: [0-9]* corp: [0-9]*/[0-9]*[a-zA-Z]*' "$log" | tail -1)"
  if [ $rc -ne 0 ]; then
    echo "fuzz $t: FINDING (exit $rc) after ${execs:-?} executions, ${wall} s, see $log and $build/artifacts/" > "$build/fuzz_$t.summary"
  else
    echo "fuzz $t: ok, ${execs:-?} executions in ${wall} s (${cov:-no coverage line})" > "$build/fuzz_$t.summary"
  fi
}

for t in "$@"; do
  rm -f "$build/fuzz_$t.summary"
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n; done
  run_one "$t" &
done
wait
status=0
for t in "$@"; do  # the summary in the order given; a finding (or no summary at all) fails
  if ! grep -q ': ok,' "$build/fuzz_$t.summary" 2>/dev/null; then
    status=1
    tail -40 "$build/fuzz_$t.log" >&2
  fi
  cat "$build/fuzz_$t.summary" 2>/dev/null || echo "fuzz $t: no result (see $build/fuzz_$t.log)"
done
exit $status

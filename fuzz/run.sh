#!/usr/bin/env bash
# Runs libFuzzer harnesses for a bounded time each, starting from the committed seed corpora.
#   fuzz/run.sh BUILD_DIR SECONDS TARGET...      (make fuzz-smoke: every target, 30 s each)
# New inputs go to BUILD_DIR/corpus/TARGET (the committed fuzz/corpus/TARGET is only read), a
# finding is saved as BUILD_DIR/artifacts/TARGET-crash-... and makes the script exit non-zero
# after the remaining targets ran. Limits: 10 s per input, 2 GiB RSS, 1 GiB per allocation.
# The summary gives per target the executions (libFuzzer's stat::number_of_executed_units), the
# wall time and the last coverage line (cov: edges, ft: features, corp: corpus units/bytes).
set -uo pipefail
build="$1"
seconds="$2"
shift 2
status=0
summary=""
for t in "$@"; do
  mkdir -p "$build/corpus/$t" "$build/artifacts"
  log="$build/fuzz_$t.log"
  echo "fuzz $t: ${seconds} s" >&2
  start=$(date +%s)
  "$build/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "$build/corpus/$t" "fuzz/corpus/$t" > "$log" 2>&1
  rc=$?
  wall=$(( $(date +%s) - start ))
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  cov="$(grep -o 'cov: [0-9]* ft: [0-9]* corp: [0-9]*/[0-9]*[a-zA-Z]*' "$log" | tail -1)"
  if [ $rc -ne 0 ]; then
    status=1
    summary+="fuzz $t: FINDING (exit $rc) after ${execs:-?} executions, ${wall} s, see $log and $build/artifacts/"$'\n'
    tail -40 "$log" >&2
  else
    summary+="fuzz $t: ok, ${execs:-?} executions in ${wall} s (${cov:-no coverage line})"$'\n'
  fi
done
printf '%s' "$summary"
exit $status

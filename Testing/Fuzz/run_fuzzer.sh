#!/bin/sh
# Runs one libFuzzer target for a bounded time (CTest, label fuzz; docs/Robustness.md):
#   run_fuzzer.sh <fuzzer> <seed corpus dir> <work dir> <seconds>
# The committed seeds are read (never written); new inputs go to <work dir>/corpus, crashing
# inputs to <work dir>/artifacts. Prints "fuzz <name>: N executions in T s ..." and fails
# with the fuzzer's exit status on any finding.
set -u
fuzzer="$1"; seeds="$2"; work="$3"; seconds="$4"
name="$(basename "$fuzzer")"
mkdir -p "$work/corpus" "$work/artifacts"
# The writers fsync every file: a RAM folder keeps that cheap.
if [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
log="$work/fuzz.log"
"$fuzzer" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 \
  -malloc_limit_mb=1024 -timeout=10 -artifact_prefix="$work/artifacts/" \
  "$work/corpus" "$seeds" >"$log" 2>&1
rc=$?
runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
secs="$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -n 1)"
cov="$(grep -o 'cov: [0-9]*' "$log" | tail -n 1)"
if [ "$rc" -ne 0 ]; then
  tail -n 60 "$log"
  echo "fuzz $name: FAILED (exit $rc); the input is in $work/artifacts/; log $log"
  exit "$rc"
fi
echo "fuzz $name: ${runs:-?} executions in ${secs:-$seconds} s (${cov:-cov: ?}, seeds $(ls "$seeds" | wc -l))"

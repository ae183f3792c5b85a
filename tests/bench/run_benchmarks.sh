#!/usr/bin/env bash
# Runs every benchmark of a build (./run bench): Google Benchmark programs in build/bench, then the
# tools' own bench commands. Extra arguments go to the Google Benchmark programs.
set -euo pipefail
build="$1"
shift || true
status=0
for exe in "$build"/bench/bench_*; do
  [ -x "$exe" ] || continue
  echo "== $(basename "$exe")"
  "$exe" --benchmark_counters_tabular=true "$@" || status=1
done
exit $status

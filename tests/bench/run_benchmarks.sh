#!/usr/bin/env bash
# Runs every benchmark of a build (./run bench): the Google Benchmark programs in build/bench,
# then the fuzzers for a longer run than ./run test gives them. Extra arguments go to the Google
# Benchmark programs.
set -euo pipefail
build="$1"
shift || true
status=0
for exe in "$build"/bench/bench_*; do
  [ -x "$exe" ] || continue
  echo "== $(basename "$exe")"
  "$exe" --benchmark_counters_tabular=true "$@" || status=1
done
# The fuzzers' longer run (tests/fuzz/README.md): TRILLIUM_FUZZ_BENCH_SECONDS each (default 300,
# 0 skips), reporting executions per second; a finding fails the bench.
fuzz_seconds="${TRILLIUM_FUZZ_BENCH_SECONDS:-300}"
if [ "$fuzz_seconds" -gt 0 ] && [ "${TRILLIUM_NO_FUZZ:-0}" != 1 ]; then
  here="$(cd "$(dirname "$0")/../fuzz" && pwd)"
  for name in archive player; do
    echo "== fuzz_$name (${fuzz_seconds} s)"
    "$here/run_fuzzer.sh" "$build/fuzz/bin/trillium_fuzz_$name" "$build/tests/trillium-fuzz-seeds" \
      "$build/tests/fuzz_${name}_bench" "$fuzz_seconds" "$here/corpus/$name" "$here/trillium.dict" \
      || status=1
  done
fi
exit $status

#!/usr/bin/env bash
# run_fuzzer.sh FUZZER SEED_GENERATOR WORK_DIR SECONDS [CORPUS_DIR] [DICTIONARY]
# A bounded fuzz run: writes the generated seeds, adds the checked-in corpus (CORPUS_DIR, e.g.
# tests/fuzz/corpus/player), runs the libFuzzer binary for SECONDS with the dictionary, and fails
# on any crash, leak, timeout or sanitizer report. ./run test runs it for 60 s per fuzzer;
# ./run bench for longer (TRILLIUM_FUZZ_BENCH_SECONDS). Prints the executions per second. Exits
# 77 (ctest: skipped) only when the user asked for no fuzz build (TRILLIUM_NO_FUZZ=1).
set -euo pipefail
fuzzer="$1" seeds="$2" work="$3" seconds="$4" checked_in="${5:-}" dict="${6:-}"
if [ ! -x "$fuzzer" ]; then
  if [ "${TRILLIUM_NO_FUZZ:-0}" = 1 ]; then
    echo "TRILLIUM_NO_FUZZ=1: no fuzz build, fuzz run skipped"
    exit 77
  fi
  echo "error: $fuzzer not found: build it with ./run test (or the build_fuzzer step of ./run)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work/seeds" "$work/corpus" "$work/artifacts"
"$seeds" "$work/seeds"
cp "$work/seeds"/* "$work/corpus/"
if [ -n "$checked_in" ] && [ -d "$checked_in" ]; then
  cp "$checked_in"/* "$work/corpus/"
fi
extra=()
[ -n "$dict" ] && extra+=("-dict=$dict")
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
set +e
"$fuzzer" "$work/corpus" -max_total_time="$seconds" -timeout=120 -rss_limit_mb=3072 -max_len=262144 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" "${extra[@]}" >"$work/fuzz.log" 2>&1
status=$?
set -e
grep -E "^(#[0-9]+ +(INITED|DONE)|stat::|Done )" "$work/fuzz.log" || true
if [ $status -ne 0 ] || grep -qE "ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:" "$work/fuzz.log"; then
  echo "fuzzing found a problem (exit $status); log: $work/fuzz.log, inputs: $work/artifacts/" >&2
  tail -n 60 "$work/fuzz.log" >&2
  exit 1
fi
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log")
echo "no crash, leak or sanitizer report in ${seconds}s: ${runs:-?} executions, $(( ${runs:-0} / seconds )) per second"

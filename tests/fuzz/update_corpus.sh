#!/usr/bin/env bash
# update_corpus.sh BUILD NAME SECONDS: refreshes the checked-in corpus tests/fuzz/corpus/NAME of
# fuzzer trillium_fuzz_NAME (archive or player). Fuzzes for SECONDS from the generated seeds,
# the dictionary and the current corpus. Then it keeps what adds coverage beyond the generated
# seeds (libFuzzer -merge=1 onto the seeds, which every run regenerates, so they are not kept),
# inputs of at most 24 KiB, smallest first up to 2 MiB in all (merge prefers small inputs, so the
# cap drops the largest), so the corpus stays small enough to keep in git. BUILD is the Release
# build folder (its tests/trillium-fuzz-seeds and fuzz/bin/ are used).
set -euo pipefail
build="$(cd "$1" && pwd)" name="$2" seconds="$3"
here="$(cd "$(dirname "$0")" && pwd)"
fuzzer="$build/fuzz/bin/trillium_fuzz_$name"
work="$build/tests/fuzz_${name}_update"
"$here/run_fuzzer.sh" "$fuzzer" "$build/tests/trillium-fuzz-seeds" "$work" "$seconds" \
  "$here/corpus/$name" "$here/trillium.dict"
out="$here/corpus/$name"
rm -rf "$out.new"
mkdir -p "$out.new"
cp "$work/seeds"/* "$out.new/"
export ASAN_OPTIONS="detect_leaks=0:allocator_may_return_null=1"
"$fuzzer" -merge=1 -max_len=24576 -rss_limit_mb=3072 "$out.new" "$work/corpus" >"$work/merge.log" 2>&1
for f in "$work/seeds"/*; do rm -f "$out.new/$(basename "$f")"; done
total=0
while read -r size file; do
  total=$((total + size))
  [ "$total" -le $((2 << 20)) ] || rm -f "$file"
done < <(find "$out.new" -type f -printf '%s %p\n' | sort -n)
rm -rf "$out"
mv "$out.new" "$out"
echo "$out: $(ls "$out" | wc -l) inputs, $(du -sh "$out" | cut -f1)"

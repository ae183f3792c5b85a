#!/usr/bin/env bash
# samples/distributed run locally: the Slurm array script for tasks 0..3 (SLURM_ARRAY_TASK_ID),
# then merge.sh, gives the unsharded bake's bytes; so does bake-shard.sh with a Kubernetes
# JOB_COMPLETION_INDEX from another working directory. A missing shard, an index out of range
# and no index at all are errors. The Indexed Job manifest asks for as many completions as the
# shard count it passes.
#   distributed_test.sh SOURCE_DIR TRILLIUM
set -euo pipefail
src="$1"
export TRILLIUM="$2"
dist="$src/samples/distributed"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
flags=(--level 2 --dense 1 --atlas-res 32 --views 2 --rays-per-side 1)

"$TRILLIUM" generate sphere-box -o "$tmp/scene" -q
"$TRILLIUM" bake "$tmp/scene/scene.json" -o "$tmp/single.glb" "${flags[@]}" -q
single="$(sha256sum < "$tmp/single.glb")"

for i in 0 1 2 3; do
  (cd "$src" && SLURM_SUBMIT_DIR="$src" SLURM_ARRAY_TASK_ID=$i SLURM_CPUS_PER_TASK=1 \
    bash "$dist/bake-array.slurm" "$tmp/scene/scene.json" "$tmp/slurm" 4 "${flags[@]}") ||
    fail "slurm task $i"
done
"$dist/merge.sh" "$tmp/slurm" 4 "$tmp/slurm.glb" > /dev/null
[ "$(sha256sum < "$tmp/slurm.glb")" = "$single" ] || fail "the Slurm shards merged to other bytes"

mkdir -p "$tmp/elsewhere"
for i in 3 1 0 2; do
  (cd "$tmp/elsewhere" && JOB_COMPLETION_INDEX=$i \
    "$dist/bake-shard.sh" "$tmp/scene/scene.json" "$tmp/k8s" 4 "${flags[@]}") || fail "k8s index $i"
done
"$dist/merge.sh" "$tmp/k8s" 4 "$tmp/k8s.glb" > /dev/null
[ "$(sha256sum < "$tmp/k8s.glb")" = "$single" ] || fail "the Indexed Job shards merged to other bytes"

rm "$tmp/k8s/shard-2-of-4.glb"
if "$dist/merge.sh" "$tmp/k8s" 4 "$tmp/bad.glb" 2> "$tmp/err"; then fail "merged with a shard missing"; fi
grep -q "shard-2-of-4.glb is missing" "$tmp/err" || fail "the missing shard is not named: $(cat "$tmp/err")"
set +e
TRILLIUM_SHARD_INDEX=4 "$dist/bake-shard.sh" "$tmp/scene/scene.json" "$tmp/x" 4 2> /dev/null
[ $? -eq 2 ] || fail "index 4 of 4 accepted"
env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX -u TRILLIUM_SHARD_INDEX \
  "$dist/bake-shard.sh" "$tmp/scene/scene.json" "$tmp/x" 4 2> /dev/null
[ $? -eq 2 ] || fail "no index accepted"
set -e
[ ! -e "$tmp/x" ] || fail "a refused shard wrote output"

manifest="$dist/bake-indexed-job.yaml"
grep -q "completionMode: Indexed" "$manifest" || fail "the manifest is not an Indexed Job"
completions="$(sed -n 's/^  completions: *\([0-9]*\)$/\1/p' "$manifest")"
grep -q "\"/assets/out/bunny\", \"$completions\"" "$manifest" ||
  fail "the manifest's completions ($completions) differ from the shard count it passes"
echo "distributed: 4 Slurm tasks and 4 Indexed Job pods (in another order and directory) merge to the single bake's bytes"

#!/usr/bin/env bash
# One shard of a bake, for array jobs: the scheduler's task index is the shard.
#
#   bake-shard.sh SCENE OUT_DIR COUNT [trillium bake flags...]
#
# Writes OUT_DIR/shard-I-of-COUNT.glb with `trillium bake --shard I/COUNT`. I is the first of
# SLURM_ARRAY_TASK_ID (Slurm --array), JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) and
# TRILLIUM_SHARD_INDEX that is set. When every shard is done, `trillium merge` joins them into
# the single bake's bytes (merge.sh). The trillium executable is $TRILLIUM, else `trillium` on
# PATH. Give every shard the same flags.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 SCENE OUT_DIR COUNT [trillium bake flags...]" >&2
  exit 2
fi
scene="$1" out="$2" count="$3"
shift 3
index="${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:-${TRILLIUM_SHARD_INDEX:-}}}"
if ! [[ "$index" =~ ^[0-9]+$ ]] || ! [[ "$count" =~ ^[0-9]+$ ]] || [ "$index" -ge "$count" ]; then
  echo "$0: shard index '$index' is not in 0..$((count - 1)) (set SLURM_ARRAY_TASK_ID," \
    "JOB_COMPLETION_INDEX or TRILLIUM_SHARD_INDEX)" >&2
  exit 2
fi
mkdir -p "$out"
exec "${TRILLIUM:-trillium}" bake "$scene" -o "$out/shard-$index-of-$count.glb" \
  --shard "$index/$count" -q "$@"

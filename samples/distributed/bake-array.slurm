#!/usr/bin/env bash
# A bake spread over a Slurm array job: one task per shard, then a merge that waits for all.
#
#   jobid=$(sbatch --parsable --array=0-15 bake-array.slurm assets/bunny.json out/bunny 16 --preset all-frequency)
#   sbatch --dependency=afterok:$jobid --wrap "samples/distributed/merge.sh out/bunny 16 bunny.glb"
#
# The --array range must be 0..COUNT-1. Every task runs bake-shard.sh with the same arguments;
# SLURM_ARRAY_TASK_ID picks its shard. OUT_DIR must be on a file system every node sees.
#SBATCH --job-name=trillium-bake
#SBATCH --cpus-per-task=16
#SBATCH --output=trillium-bake-%A_%a.log
set -euo pipefail
here="${SLURM_SUBMIT_DIR:-$(dirname "$0")}/samples/distributed"
[ -x "$here/bake-shard.sh" ] || here="$(dirname "$0")"
exec "$here/bake-shard.sh" "$@" --threads "${SLURM_CPUS_PER_TASK:-0}"

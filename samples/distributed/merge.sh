#!/usr/bin/env bash
# Joins the shards bake-shard.sh wrote into one archive, the single bake's bytes.
#
#   merge.sh OUT_DIR COUNT OUTPUT.glb
#
# Fails, naming it, when a shard is missing. The trillium executable is $TRILLIUM, else
# `trillium` on PATH.
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 OUT_DIR COUNT OUTPUT.glb" >&2
  exit 2
fi
out="$1" count="$2" output="$3"
shards=()
for ((i = 0; i < count; ++i)); do
  f="$out/shard-$i-of-$count.glb"
  [ -f "$f" ] || { echo "$0: $f is missing (did shard $i fail?)" >&2; exit 1; }
  shards+=("$f")
done
exec "${TRILLIUM:-trillium}" merge "${shards[@]}" -o "$output"

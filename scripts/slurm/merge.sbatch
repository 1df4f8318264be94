#!/usr/bin/env bash
# The merge step after scripts/slurm/atlas.sbatch: `walker merge OUT OUT/shards/*.shard-*-of-*.jsonl`,
# which checks model hash, grid and completeness and writes OUT/<name>.{csv,json,svg,png} as an unsharded
# atlas (or basin) would (docs/cluster.md). submit-atlas submits it with --dependency=afterok:<array job>, so it
# runs only once every task has succeeded.
#
# Variables: OUT (required), WALKER (default: walker on PATH).
#SBATCH --job-name=walker-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=walker-merge-%j.out
set -euo pipefail

: "${OUT:?OUT is not set (the atlas output directory)}"
WALKER=${WALKER:-walker}

shopt -s nullglob
shards=("$OUT"/shards/*.shard-*-of-*.jsonl)
if ((${#shards[@]} == 0)); then
  echo "no shard files in $OUT/shards/" >&2
  exit 1
fi
echo "merging ${#shards[@]} shard file(s) into $OUT: $WALKER merge $OUT ${shards[*]}"
"$WALKER" merge "$OUT" "${shards[@]}"

#!/usr/bin/env bash
# One shard of a `walker atlas` grid per Slurm array task (docs/cluster.md); with COMMAND=basin,
# of a `walker basin` grid; with COMMAND=bifurcation, of a `walker bifurcation` diagram (PARAMS is
# then its one NAME=START:STOP:COUNT).
#
# Usually submitted by scripts/slurm/submit-atlas, which sets the variables below, the array size, the
# log paths and the merge job. By hand (from the directory the logs should go to):
#
#   MODEL=crossed_frames PARAMS="r=0.1:0.9:40 eta=0:1:40" OUT=atlas-out \
#     WALKER=/path/to/walker sbatch --array=0-15 scripts/slurm/atlas.sbatch
#
# Variables (exported into the job: sbatch passes the submitting shell's environment):
#   COMMAND  atlas (default), basin or bifurcation
#   MODEL    model name (as `walker atlas MODEL`), required
#   PARAMS   grid axes, space-separated NAME=START:STOP:COUNT (each becomes one --param, or one
#            --vary for a basin; a bifurcation takes one), required
#   OUT      output directory; shards go to OUT/shards/, required
#   WALKER   the walker binary (default: walker on PATH)
#   SHARDS   total number of shards N. When set, task ID computes `--shard ID/N`; this is what lets one
#            failed index be re-submitted alone (`--array=5` with SHARDS=16). When unset, walker reads
#            the array from Slurm's SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (the array must then
#            be 0..N-1, whole).
#   ATLAS_ARGS  extra arguments for `walker atlas`, `basin` or `bifurcation` (e.g. "--set phi=0.2"), split
#            on spaces
#
# The defaults below (4 tasks, 1 CPU, 2 hours) are overridden by sbatch's command line.
#SBATCH --job-name=walker-atlas
#SBATCH --array=0-3
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=walker-atlas-%A_%a.out
set -euo pipefail

: "${MODEL:?MODEL is not set (the model name, e.g. crossed_frames)}"
: "${PARAMS:?PARAMS is not set (e.g. \"r=0.1:0.9:40 eta=0:1:40\")}"
: "${OUT:?OUT is not set (the output directory)}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-(N-1)}"
WALKER=${WALKER:-walker}
COMMAND=${COMMAND:-atlas}
case $COMMAND in
  atlas) axis_flag=--param ;;
  basin) axis_flag=--vary ;;
  bifurcation) axis_flag=--param ;;
  *) echo "COMMAND=$COMMAND: not a grid command (atlas, basin or bifurcation)" >&2; exit 2 ;;
esac

args=("$COMMAND" "$MODEL")
read -r -a axes <<<"$PARAMS"
for axis in "${axes[@]}"; do args+=("$axis_flag" "$axis"); done
args+=(--out "$OUT/shards" --quiet)
if [[ -n ${SHARDS:-} ]]; then
  if ((SLURM_ARRAY_TASK_ID >= SHARDS)); then
    echo "array index $SLURM_ARRAY_TASK_ID is not below SHARDS=$SHARDS" >&2
    exit 2
  fi
  args+=(--shard "$SLURM_ARRAY_TASK_ID/$SHARDS")
fi
if [[ -n ${ATLAS_ARGS:-} ]]; then
  read -r -a extra <<<"$ATLAS_ARGS"
  args+=("${extra[@]}")
fi
# The atlas's worker threads: the CPUs Slurm gave this task, not the whole node.
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}

mkdir -p "$OUT/shards"
echo "task $SLURM_ARRAY_TASK_ID of array job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname): $WALKER ${args[*]}"
start=$SECONDS
"$WALKER" "${args[@]}"
echo "task $SLURM_ARRAY_TASK_ID done in $((SECONDS - start)) s"

#!/usr/bin/env bash
# Run a cimt design of experiments as a Slurm job array, then merge the shards.
#
#   sbatch --array=0-7 examples/doe_slurm_array.sh problems/plans/analytic-doe.toml out/doe
#   # when the array has finished (or chain it: sbatch --dependency=afterok:<jobid> ...):
#   MERGE=1 bash examples/doe_slurm_array.sh problems/plans/analytic-doe.toml out/doe
#
# Task t of an array of N tasks runs shard (t+1)/N: the points i with i % N == t, a disjoint,
# deterministic share. Each shard writes OUT/shard-K/results.csv, flushed after every point;
# a re-queued (pre-empted) task continues its file with --resume. The merge step joins the
# shards into OUT/results.csv, sorted by point index.
#
#SBATCH --job-name=cimt-doe
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=cimt-doe-%A_%a.log
#SBATCH --requeue

set -euo pipefail

PLAN=${1:?usage: doe_slurm_array.sh PLAN.toml OUTDIR}
OUT=${2:?usage: doe_slurm_array.sh PLAN.toml OUTDIR}
CIMT=${CIMT:-cimt}

if [[ "${MERGE:-0}" == "1" ]]; then
    exec "$CIMT" doe merge "$OUT"/shard-* -o "$OUT"
fi

: "${SLURM_ARRAY_TASK_ID:?run under sbatch --array=0-(N-1), or set MERGE=1 to merge}"
N=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
K=$((SLURM_ARRAY_TASK_ID + 1))
DIR="$OUT/shard-$K"

# rayon uses the CPUs Slurm gave the task.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

RESUME=()
if [[ -f "$DIR/results.csv" ]]; then
    RESUME=(--resume)
fi
"$CIMT" doe "$PLAN" -o "$DIR" --shard "$K/$N" --no-progress "${RESUME[@]}"

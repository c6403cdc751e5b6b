#!/usr/bin/env bash
# Run a cimt design of experiments as a Slurm job array, then merge the shards.
#
#   jid=$(sbatch --parsable --array=0-7 examples/doe_slurm_array.sh problems/plans/analytic-doe.toml out/doe)
#   sbatch --dependency=afterok:$jid --export=ALL,MERGE=1 --cpus-per-task=1 \
#       --output=cimt-doe-merge-%j.log examples/doe_slurm_array.sh problems/plans/analytic-doe.toml out/doe
#   # or, when the array has finished, without Slurm:
#   MERGE=1 bash examples/doe_slurm_array.sh problems/plans/analytic-doe.toml out/doe
#
# Submit from the directory that PLAN and OUTDIR are relative to (the job starts there); the
# logs go there too: cimt-doe-<array job>_<task>.log, appended to when a task is requeued.
# CIMT names the binary (default: cimt on PATH); sbatch passes the submit environment on.
#
# The tasks of an array --array=A-B (any A, step 1 or --array=A-B:S) run the shards 1/N..N/N,
# N the number of tasks: shard K holds the points i with i % N == K - 1, a disjoint,
# deterministic share. Each shard writes OUTDIR/shard-K/results.csv (flushed after every point)
# and OUTDIR/shard-K/manifest.json; a requeued (pre-empted, killed) task continues its file
# with --resume, skipping the points already in it. The merge joins the shards into
# OUTDIR/results.csv, sorted by point index. See docs/cluster.md.
#
# rayon (cimt's threads) uses the CPUs given to the task: RAYON_NUM_THREADS is set from
# --cpus-per-task (SLURM_CPUS_PER_TASK), 1 without it.
#
#SBATCH --job-name=cimt-doe
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=cimt-doe-%A_%a.log
#SBATCH --open-mode=append
#SBATCH --requeue

set -euo pipefail

usage="usage: doe_slurm_array.sh PLAN.toml OUTDIR (under sbatch --array, or with MERGE=1)"
PLAN=${1:?$usage}
OUT=${2:?$usage}
CIMT=${CIMT:-cimt}

if [[ "${MERGE:-0}" == "1" ]]; then
    shopt -s nullglob
    shards=("$OUT"/shard-*)
    if ((${#shards[@]} == 0)); then
        echo "doe_slurm_array.sh: no $OUT/shard-* to merge" >&2
        exit 2
    fi
    echo "cimt-doe: merging ${#shards[@]} shards of $OUT (job ${SLURM_JOB_ID:-none})"
    exec "$CIMT" doe merge "${shards[@]}" -o "$OUT"
fi

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
    echo "doe_slurm_array.sh: run under sbatch --array=0-(N-1), or set MERGE=1 to merge" >&2
    exit 2
fi
STEP=${SLURM_ARRAY_TASK_STEP:-1}
N=$(((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN) / STEP + 1))
K=$(((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / STEP + 1))
if [[ -n "${SLURM_ARRAY_TASK_COUNT:-}" && "$SLURM_ARRAY_TASK_COUNT" != "$N" ]]; then
    echo "doe_slurm_array.sh: the array must be a range A-B or A-B:S (got $SLURM_ARRAY_TASK_COUNT tasks for $N shards)" >&2
    exit 2
fi
DIR="$OUT/shard-$K"

# rayon uses the CPUs Slurm gave the task.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

# A requeued task (SLURM_RESTART_COUNT > 0) or a rerun continues the shard's file.
RESUME=()
if [[ -f "$DIR/results.csv" || "${SLURM_RESTART_COUNT:-0}" != "0" ]]; then
    RESUME=(--resume)
fi
echo "cimt-doe: shard $K/$N of $PLAN into $DIR (job ${SLURM_ARRAY_JOB_ID:-?}_$SLURM_ARRAY_TASK_ID," \
    "restart ${SLURM_RESTART_COUNT:-0}, RAYON_NUM_THREADS=$RAYON_NUM_THREADS${RESUME:+, --resume})"
"$CIMT" doe "$PLAN" -o "$DIR" --shard "$K/$N" --no-progress "${RESUME[@]}"

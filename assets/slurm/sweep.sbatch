#!/bin/bash
# A pendulum sweep as a Slurm job array: task K of N runs shard K/N
# (`pendulum sweep --shard K/N`, the runs i with i mod N = K) into
# DIR/shards/K-of-N/, and task 0 submits the merge as a job that starts once
# every task has succeeded (afterok on the array).  Shards resume: a
# requeued or preempted task reruns only its unfinished runs.
#
#   sbatch --array=0-99 assets/slurm/sweep.sbatch SWEEP.ini DIR [--set S.K=V]...
#
# DIR must be on a file system every node sees.  Environment: PENDULUM (the
# binary, default `pendulum` on PATH), PD_NO_MERGE_JOB=1 to merge by hand
# (`pendulum sweep --merge DIR`).  Workers per task = the CPUs Slurm gives it.
#SBATCH --job-name=pendulum-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=2
#SBATCH --requeue
set -eu
if [ $# -lt 2 ]; then
    echo "usage: sbatch --array=0-(N-1) sweep.sbatch SWEEP.ini DIR [--set S.K=V]..." >&2
    exit 2
fi
sweep=$1 dir=$2
shift 2
pendulum=${PENDULUM:-pendulum}
: "${SLURM_ARRAY_TASK_ID:?submit as an array job (sbatch --array=0-(N-1))}"
k=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:?}
# The merge, submitted once, waits for the whole array.
if [ "$k" = "${SLURM_ARRAY_TASK_MIN:-0}" ] && [ "${PD_NO_MERGE_JOB:-0}" != 1 ]; then
    sbatch --parsable --job-name=pendulum-merge --dependency="afterok:${SLURM_ARRAY_JOB_ID}" \
        --ntasks=1 --cpus-per-task=1 --output="${dir}/merge-%j.log" \
        --wrap="'$pendulum' sweep --merge '$dir'" >/dev/null
fi
exec "$pendulum" sweep "$sweep" -o "$dir" --shard "$k/$n" -j "${SLURM_CPUS_PER_TASK:-1}" -q "$@"

#!/usr/bin/env bash
# One shard of a catlas sweep as one task of a Slurm job array
# (docs/sweep.md, "On a Slurm cluster"). scripts/slurm/submit.sh submits it;
# by hand:
#
#   sbatch --array=1-N --cpus-per-task=C --output=DIR/slurm/sweep-%A_%a.out \
#     scripts/slurm/sweep.sbatch DIR N SWEEP-ARGS...
#
# Array task I (1 <= I <= N) runs
#
#   catlas sweep SWEEP-ARGS --shard I/N -j C --threads 1 -o DIR/shards/I
#
# (C = the task's CPUs, one solver thread per cell), so the N tasks together
# run every cell once and each writes only its own folder DIR/shards/I.
# `sbatch --array=I ...` with the same DIR N SWEEP-ARGS redoes shard I alone:
# the shard number is the array index, the shard count is N, never the size
# of the array. The sweep is resumable, so a task that is requeued (after a
# preemption, a node failure, or `scontrol requeue`) runs only what its
# folder does not have yet. When some cells failed (catlas sweep exit 1), the
# task requeues itself once to retry them (it marks DIR/shards/I/
# .slurm-retried-<job id>); if they fail again the task fails, and a merge job
# that depends on it with afterok does not run. The catlas binary is $CATLAS,
# else `catlas` from PATH (sbatch passes the environment of the submitter).
#SBATCH --job-name=catlas-sweep
#SBATCH --requeue
#SBATCH --open-mode=append
set -uo pipefail

die() {
  echo "sweep.sbatch: $*" >&2
  exit 2
}

(($# >= 3)) || die "usage: sbatch --array=1-N scripts/slurm/sweep.sbatch DIR N SWEEP-ARGS..."
dir=$1
count=$2
shift 2
[[ ${count} =~ ^[1-9][0-9]*$ ]] || die "N must be a whole number >= 1, got '${count}'"
index=${SLURM_ARRAY_TASK_ID:-}
[[ ${index} =~ ^[0-9]+$ ]] ||
  die "not a task of a job array (SLURM_ARRAY_TASK_ID is '${index}'); submit with sbatch --array=1-${count}"
((index >= 1 && index <= count)) ||
  die "array index ${index} is not a shard of 1..${count}; submit with sbatch --array=1-${count}"
catlas=${CATLAS:-catlas}
command -v "${catlas}" >/dev/null || die "cannot run '${catlas}' (set CATLAS to the catlas binary)"
jobs=${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-1}}
out="${dir}/shards/${index}"

echo "sweep.sbatch: job ${SLURM_JOB_ID:-?} (array ${SLURM_ARRAY_JOB_ID:-?} task ${index}," \
  "restart ${SLURM_RESTART_COUNT:-0}) on $(hostname): shard ${index}/${count}," \
  "${jobs} workers, folder ${out}"
status=0
"${catlas}" sweep "$@" --shard "${index}/${count}" -j "${jobs}" --threads 1 \
  -o "${out}" || status=$?
echo "sweep.sbatch: catlas sweep exited ${status}"
if ((status == 1)); then
  marker="${out}/.slurm-retried-${SLURM_JOB_ID:-0}"
  if [[ -n ${SLURM_JOB_ID:-} && ! -e ${marker} ]]; then
    : >"${marker}"
    echo "sweep.sbatch: some cells failed; requeueing job ${SLURM_JOB_ID} once to retry them"
    # The requeue ends this run (its exit status no longer counts); the
    # next run resumes the folder and retries the failed cells.
    scontrol requeue "${SLURM_JOB_ID}" && exit 1
    echo "sweep.sbatch: scontrol requeue failed; not retried" >&2
  else
    echo "sweep.sbatch: cells failed again after a retry; see ${out}/cells/*.log" >&2
  fi
fi
exit "${status}"

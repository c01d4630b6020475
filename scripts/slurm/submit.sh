#!/usr/bin/env bash
# Submits a catlas sweep to Slurm (docs/sweep.md, "On a Slurm cluster"): a
# job array of N shards (scripts/slurm/sweep.sbatch, shard I in DIR/shards/I)
# and a merge job (scripts/slurm/merge.sbatch, --dependency=afterok on the
# array) that joins them into DIR: results.jsonl, summary.csv, summary.svg.
#
#   scripts/slurm/submit.sh [--shards N] [--cpus-per-task C] [--time T]
#       [--mem M] [--partition P] [--account A] [--wait] SWEEP-ARGS... -o DIR
#
#   --shards N         array tasks, one shard each (default 4)
#   --cpus-per-task C  CPUs per task = cells run at once in it (default 1)
#   --time T           time limit per task (sbatch --time: MIN, H:MM:SS, D-H)
#   --mem M            memory per task (sbatch --mem, e.g. 2G)
#   --partition P, --account A   for both jobs
#   --wait             block until the merge job has ended (polling
#                      scontrol); exit 0 only if it completed (prints the
#                      summary table), else 1 with the state of every task
#
# SWEEP-ARGS are catlas sweep's cell and solver options (--grid, --robots,
# --seeds, scenario files, --time-limit, --max-iterations,
# --exploration-weight, --oracle, --quiet); --shard, -j and --threads are
# set per task, --restart is refused. The arguments of submit.sh itself are
# checked before anything is queued: --shards 1..10^6 and --cpus-per-task
# 1..1024 (what catlas sweep takes), DIR without a '%' (Slurm would expand
# it in the log file names). Other sbatch settings come from Slurm's SBATCH_*
# environment variables (SBATCH_QOS, SBATCH_CONSTRAINT, ...). The catlas
# binary is $CATLAS, else `catlas` from PATH, resolved now and passed to the
# jobs. Running the same command again resumes: finished cells are kept.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

die() {
  echo "submit.sh: $*" >&2
  exit 2
}
need_value() { (($# >= 2)) || die "$1 needs a value"; }
# whole NAME VALUE MAX: VALUE is a whole number in 1..MAX (the range catlas
# sweep takes), else the script stops here, before anything is queued.
whole() {
  [[ $2 =~ ^[1-9][0-9]{0,6}$ ]] && (($2 <= $3)) ||
    die "$1: expected a whole number in 1..$3, got '$2'"
}

shards=4
cpus=1
dir=""
wait=0
task_options=()
both_options=()
sweep_args=()
while (($#)); do
  case $1 in
    --shards) need_value "$@"; shards=$2; shift 2 ;;
    --shards=*) shards=${1#*=}; shift ;;
    --cpus-per-task) need_value "$@"; cpus=$2; shift 2 ;;
    --cpus-per-task=*) cpus=${1#*=}; shift ;;
    --time | --mem) need_value "$@"; task_options+=("$1=$2"); shift 2 ;;
    --time=* | --mem=*) task_options+=("$1"); shift ;;
    --partition | --account) need_value "$@"; both_options+=("$1=$2"); shift 2 ;;
    --partition=* | --account=*) both_options+=("$1"); shift ;;
    --wait) wait=1; shift ;;
    --wait=*) die "--wait takes no value: give --wait" ;;
    -o | --output) need_value "$@"; dir=$2; shift 2 ;;
    --output=*) dir=${1#*=}; shift ;;
    -o?*) dir=${1#-o}; shift ;;
    --shard* | -j* | --jobs* | --threads*)
      die "$1: set per array task (shard I/N, -j = --cpus-per-task, --threads 1); give --shards and --cpus-per-task" ;;
    --restart | --restart=*) die "--restart would wipe a shard each time its task is requeued; use a new -o DIR" ;;
    merge) die "the merge job is submitted with the sweep; to merge by hand: catlas sweep merge DIR/shards/* -o DIR" ;;
    -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) sweep_args+=("$1"); shift ;;
  esac
done
[[ -n ${dir} ]] || die "expected -o DIR, the folder of the merged results (shards go to DIR/shards/)"
whole --shards "${shards}" 1000000      # catlas sweep --shard I/N: N <= 10^6
whole --cpus-per-task "${cpus}" 1024   # catlas sweep -j: at most 1024
# Slurm expands %A, %a, %j, ... in the log file names (--output), and DIR,
# made absolute, is part of them.
absolute=${dir}
[[ ${dir} == /* ]] || absolute="${PWD}/${dir}"
[[ ${absolute} != *%* ]] ||
  die "DIR ${absolute} has a '%', which Slurm would expand in the log file names (${dir}/slurm/sweep-%A_%a.out); give a folder without one"
((${#sweep_args[@]})) || die "expected the sweep's cells (e.g. --grid N=5,6,7,8 --robots M=1-5 --seeds 5)"
command -v sbatch >/dev/null || die "sbatch not found: run this where Slurm's client commands are"
catlas=${CATLAS:-$(command -v catlas || true)}
[[ -n ${catlas} ]] || die "catlas not found on PATH; set CATLAS to the binary (e.g. CATLAS=build/catlas)"
[[ ${catlas} == */* && ${catlas} != /* ]] && catlas="${PWD}/${catlas}"
[[ -x ${catlas} && ! -d ${catlas} ]] || die "CATLAS=${catlas} is not an executable file"

if [[ -e ${dir}/results.jsonl && ! -e ${dir}/merge.json ]]; then
  die "${dir} holds a sweep's own results; give a new folder for the merge"
fi
mkdir -p "${dir}/shards" "${dir}/slurm" || die "cannot create ${dir}"
dir=$(cd "${dir}" && pwd)

array=$(sbatch --parsable --array="1-${shards}" --cpus-per-task="${cpus}" \
  --output="${dir}/slurm/sweep-%A_%a.out" "${task_options[@]}" \
  "${both_options[@]}" --export="ALL,CATLAS=${catlas}" \
  "${here}/sweep.sbatch" "${dir}" "${shards}" "${sweep_args[@]}")
array=${array%%;*}
merge_options=(--parsable --dependency="afterok:${array}" --kill-on-invalid-dep=yes
  --cpus-per-task=1 --time=10 --output="${dir}/slurm/merge-%j.out"
  "${both_options[@]}" --export="ALL,CATLAS=${catlas}")
merge=$(sbatch "${merge_options[@]}" "${here}/merge.sbatch" "${dir}" "${shards}")
merge=${merge%%;*}
echo "submit.sh: array job ${array}: ${shards} shards in ${dir}/shards/; merge job ${merge}" \
  "(after every shard succeeded) writes ${dir}/summary.csv and summary.svg; logs ${dir}/slurm/"
if ((wait == 0)); then
  echo "submit.sh: follow with: squeue -j ${array},${merge}"
  exit 0
fi

# --wait: poll the merge job until it has ended (sbatch --wait is no help:
# it polls ever more rarely, and gives 0 for a job cancelled because a
# shard failed), every 2 s at first, then at most every 10 s.
job_state() {  # job_state ID: the JobState of job ID (empty once forgotten)
  scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2 || true
}
waited=0
unknown=0
while true; do
  state=$(job_state "${merge}")
  case ${state} in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED) break ;;
    "") ((++unknown < 3)) || break ;;  # not found three times running
    *) unknown=0 ;;
  esac
  pause=$((2 + waited / 30))
  ((pause <= 10)) || pause=10
  sleep "${pause}"
  waited=$((waited + pause))
done
if [[ ${state} == COMPLETED ]]; then
  cat "${dir}/slurm/merge-${merge}.out"
  echo "submit.sh: merged ${shards} shards into ${dir} (merge job ${merge})"
  exit 0
fi
reason=$(scontrol show job -o "${merge}" 2>/dev/null | grep -o 'Reason=[^ ]*' || true)
echo "submit.sh: merge job ${merge} ended ${state:-in an unknown state} ${reason}, not COMPLETED; the shard tasks:" >&2
scontrol show job -o "${array}" 2>/dev/null | sed -E 's/^(JobId=[^ ]+).* (ArrayTaskId=[^ ]+).* (JobState=[^ ]+) (Reason=[^ ]+).* (Restarts=[^ ]+).* (ExitCode=[^ ]+).*/  \1 \2 \3 \4 \5 \6/' >&2 || true
echo "submit.sh: logs in ${dir}/slurm/; fix the cause and run the same command again (finished cells are kept)" >&2
exit 1

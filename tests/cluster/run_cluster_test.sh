#!/usr/bin/env bash
# The Slurm scripts (scripts/slurm/, docs/sweep.md "On a Slurm cluster") on
# a one-node Slurm cluster started here: munged, slurmctld and slurmd run in
# the background with a slurm.conf, a munge key, ports, state, spool and log
# folders of their own in a temporary folder (SLURM_CONF points at it; no
# system file is read or written), the node being this host with `nproc`
# CPUs. Then:
#
#  1. scripts/slurm/submit.sh --wait submits a reduced paper grid (8 cells)
#     as an array of 4 shards plus the merge job. One cell of shard 2 fails
#     on the first run (its result path is made a folder); the task requeues
#     itself and the retry runs it. The test checks that every shard ran
#     exactly its cells (index % 4 == I-1), that the merged results.jsonl
#     has every cell once, and that it and summary.csv equal those of the
#     same sweep run locally in one process (run times left out).
#  2. At the same time, a second submission whose shard 3 fails every time:
#     the task is retried once, fails, the merge job is cancelled and
#     submit.sh --wait exits 1 and names the failed task.
#  3. Resuming as docs/sweep.md says: the same submit.sh command again (no
#     cell runs twice, the merge is unchanged); and, the fault removed, the
#     failed shard alone (sbatch --array=3 sweep.sbatch ...) and a merge by
#     hand (catlas sweep merge DIR/shards/{1..4} -o DIR), equal to the local
#     sweep.
#
# Every daemon started is stopped by its pid on exit, also on failure; when a
# daemon cannot start, the test fails and prints its log. Needs root (slurmd
# starts jobs as their user) and the Debian packages slurmctld slurmd
# slurm-client munge (scripts/setup.sh). CATLAS_CLUSTER_KEEP=1 keeps the
# temporary folder.
#
# Usage: bash tests/cluster/run_cluster_test.sh CATLAS_BINARY
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
start_time=$(date +%s)

say() { echo "cluster test: $*"; }
fail() {
  echo "cluster test: FAILED: $*" >&2
  exit 1
}

(($# == 1)) || fail "usage: run_cluster_test.sh CATLAS_BINARY"
[[ -x $1 ]] || fail "$1 is not an executable (the catlas binary)"
catlas=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
((EUID == 0)) || fail "needs root: slurmd starts the jobs as their user (CI runs as root)"
for tool in munged mungekey munge unmunge slurmctld slurmd sbatch scontrol \
  sinfo squeue scancel timeout; do
  command -v "${tool}" >/dev/null ||
    fail "${tool} not found (bash scripts/setup.sh installs slurmctld slurmd slurm-client munge)"
done
# Nothing from a surrounding Slurm job or the user's settings leaks in.
while read -r name; do unset "${name}"; done < <(compgen -e |
  grep -E '^(SLURM|SBATCH|SQUEUE|SINFO|SCONTROL|SCANCEL|SALLOC|SRUN)_' || true)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/catlas-cluster.XXXXXX")
chmod 755 "${tmp}"
# munge's socket path must fit a Unix socket address (108 bytes).
((${#tmp} <= 80)) || fail "the temporary folder ${tmp} has too long a path (set TMPDIR=/tmp)"
mkdir -p "${tmp}/munge" "${tmp}/state" "${tmp}/spool" "${tmp}/log" "${tmp}/bin"
chmod 755 "${tmp}/munge"
export SLURM_CONF=${tmp}/slurm.conf

daemon_pids=()
daemon_logs=()
submit_pids=()

show_log() {  # show_log FILE: its last 60 lines, indented
  [[ -s $1 ]] || return 0
  echo "---- $1 (last 60 lines) ----" >&2
  tail -n 60 "$1" | sed 's/^/  /' >&2
}

cleanup() {
  local status=$? i pid n
  trap - EXIT INT TERM
  for pid in "${submit_pids[@]}"; do kill -TERM "${pid}" 2>/dev/null || true; done
  if ((${#daemon_pids[@]} >= 2)) && kill -0 "${daemon_pids[1]}" 2>/dev/null; then
    # slurmctld runs: cancel the jobs of this cluster (SLURM_CONF is ours),
    # let them end.
    scancel $(squeue -h -o %i 2>/dev/null) 2>/dev/null || true
    for ((n = 0; n < 50; ++n)); do
      [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  for ((i = ${#daemon_pids[@]} - 1; i >= 0; --i)); do
    pid=${daemon_pids[i]}
    kill -TERM "${pid}" 2>/dev/null || continue
    for ((n = 0; n < 50; ++n)); do
      kill -0 "${pid}" 2>/dev/null || break
      sleep 0.2
    done
    kill -KILL "${pid}" 2>/dev/null || true
    wait "${pid}" 2>/dev/null || true
  done
  if ((status != 0)); then
    for log in "${daemon_logs[@]}"; do show_log "${log}"; done
    for log in "${tmp}"/out*/slurm/*.out; do [[ -e ${log} ]] && show_log "${log}"; done
  fi
  if [[ ${CATLAS_CLUSTER_KEEP:-0} == 1 || ! -d ${tmp} ]]; then
    echo "cluster test: kept ${tmp}" >&2
  else
    rm -rf "${tmp}"
  fi
  exit "${status}"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# start_daemon NAME COMMAND...: starts it in the background (in the
# foreground mode of the daemon, so $! is its pid), output in log/NAME.out.
start_daemon() {
  local name=$1
  shift
  "$@" >"${tmp}/log/${name}.out" 2>&1 </dev/null &
  daemon_pids+=($!)
  daemon_logs+=("${tmp}/log/${name}.out")
}

# wait_ready NAME SECONDS CHECK...: polls CHECK until it succeeds; fails when
# the daemon exits or SECONDS pass (cleanup then prints the daemons' logs).
wait_ready() {
  local name=$1 seconds=$2 i pid=${daemon_pids[-1]}
  shift 2
  for ((i = 0; i < seconds * 5; ++i)); do
    if ! kill -0 "${pid}" 2>/dev/null; then
      local code=0
      wait "${pid}" || code=$?
      fail "${name} exited (status ${code}) instead of starting; its log follows"
    fi
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.2
  done
  fail "${name} was not ready after ${seconds} s; its log follows"
}

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ctld_port=0
for ((try = 0; try < 20; ++try)); do
  p=$((10000 + RANDOM % 20000))
  if port_free "${p}" && port_free $((p + 1)); then
    ctld_port=${p}
    break
  fi
done
((ctld_port > 0)) || fail "no two free TCP ports found"
host=$(hostname -s)

# munge: a key of its own (never /etc/munge/munge.key), socket, pid, seed.
mungekey --create --keyfile="${tmp}/munge/munge.key" ||
  fail "mungekey could not create ${tmp}/munge/munge.key"
chmod 600 "${tmp}/munge/munge.key"
socket=${tmp}/munge/munge.socket
start_daemon munged munged --foreground --force --key-file="${tmp}/munge/munge.key" \
  --socket="${socket}" --pid-file="${tmp}/munge/munged.pid" \
  --log-file="${tmp}/log/munged.log" --seed-file="${tmp}/munge/munged.seed"
munge_ok() { munge -n -S "${socket}" | unmunge -S "${socket}"; }
wait_ready munged 20 munge_ok

cat >"${SLURM_CONF}" <<EOF
# One-node test cluster of tests/cluster/run_cluster_test.sh.
ClusterName=catlastest
SlurmctldHost=${host}(127.0.0.1)
SlurmctldPort=${ctld_port}
SlurmdPort=$((ctld_port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start again
# (default 120 s).
AuthInfo=socket=${socket},cred_expire=5
StateSaveLocation=${tmp}/state
SlurmdSpoolDir=${tmp}/spool
SlurmctldPidFile=${tmp}/slurmctld.pid
SlurmdPidFile=${tmp}/slurmd.pid
SlurmctldLogFile=${tmp}/log/slurmctld.log
SlurmdLogFile=${tmp}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# The main scheduling loop every second (default 60 s), so that a requeued
# task starts as soon as it may.
SchedulerParameters=sched_interval=1
ReturnToService=2
KillWait=5
NodeName=${host} NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=${host} Default=YES MaxTime=INFINITE State=UP
EOF

start_daemon slurmctld slurmctld -D -f "${SLURM_CONF}"
ctld_up() { scontrol ping | grep -q 'is UP'; }
wait_ready slurmctld 30 ctld_up
start_daemon slurmd slurmd -D -f "${SLURM_CONF}" -N "${host}"
node_idle() { [[ $(sinfo -h -N -o %t) == idle ]]; }
wait_ready slurmd 30 node_idle
say "one-node Slurm up in $(($(date +%s) - start_time)) s: ${host}, $(nproc) CPUs, port ${ctld_port}, ${tmp}"

# The reduced paper grid: 8 cells, in the documented order (each N, each M,
# seeds 0..S-1).
grid=(--grid N=5,6 --robots M=1,2 --seeds 2 --time-limit 10)
cells=()
for n in 5 6; do
  for m in 1 2; do
    for s in 0 1; do cells+=("n${n}-m${m}-s${s}"); done
  done
done

# The jobs run the real binary through this wrapper, which makes one cell
# fail: its result path becomes a folder, so its `catlas run -o` cannot write
# ("once": only in the shard's first sweep; "always": in every one).
cat >"${tmp}/bin/catlas" <<EOF
#!/usr/bin/env bash
while read -r shard cell mode; do
  if [[ " \$* " == *" -o \${shard} "* ]]; then
    blocker=\${shard}/cells/\${cell}.result.json
    if [[ \${mode} == always || ! -e \${shard}/.fault-done ]]; then
      mkdir -p "\${blocker}/blocked" && : >"\${shard}/.fault-done"
    else
      rm -rf "\${blocker}"
    fi
  fi
done <"${tmp}/faults"
exec "${catlas}" "\$@"
EOF
chmod 755 "${tmp}/bin/catlas"
out=${tmp}/out
bad=${tmp}/out-bad
# Cell 1 (n5-m1-s1) is in shard 2, cell 2 (n5-m2-s0) in shard 3.
printf '%s\n' "${out}/shards/2 ${cells[1]} once" \
  "${bad}/shards/3 ${cells[2]} always" >"${tmp}/faults"

submit() {  # the command of docs/sweep.md, with the wrapper as CATLAS
  # (exec: run in the background, the pid is that of timeout, which passes
  # a TERM from cleanup on to submit.sh)
  CATLAS=${tmp}/bin/catlas exec timeout 240 bash "${src}/scripts/slurm/submit.sh" \
    --shards 4 --cpus-per-task 1 --time 10 --wait "${grid[@]}" -o "$1"
}
submit_start=$(date +%s)
submit "${bad}" >"${tmp}/submit-bad.log" 2>&1 &
submit_pids+=($!)
submit "${out}" >"${tmp}/submit.log" 2>&1 &
submit_pids+=($!)
# (waiting in `wait` lets a signal end the test at once, through cleanup)
bad_status=0
wait "${submit_pids[0]}" || bad_status=$?
status=0
wait "${submit_pids[1]}" || status=$?
submit_pids=()
say "both submissions ended after $(($(date +%s) - submit_start)) s"
((status == 0)) || {
  cat "${tmp}/submit.log" >&2
  fail "submit.sh --wait exited ${status} (124: it timed out)"
}

# The reference: the same sweep in one local process.
"${catlas}" sweep "${grid[@]}" -j 2 --threads 1 --quiet -o "${tmp}/local" >/dev/null ||
  fail "the local sweep failed"

ok_ids() {  # ok_ids RESULTS: the ids of its ok lines, sorted
  grep '"status":"ok"' "$1" | grep -o '"id":"[^"]*"' | cut -d'"' -f4 | LC_ALL=C sort
}
all_ids() {  # all_ids RESULTS: the ids of all its lines, sorted, each once
  grep -o '"id":"[^"]*"' "$1" | cut -d'"' -f4 | LC_ALL=C sort -u
}
sorted() { printf '%s\n' "$@" | LC_ALL=C sort; }
untimed() {  # untimed RESULTS: its lines without the run times, sorted
  sed -E 's/"(solve_)?seconds":[^,}]*,?//g' "$1" | LC_ALL=C sort
}

# 1. Each shard ran exactly its cells; shard 2 retried its failed cell.
for i in 1 2 3 4; do
  mine=()
  for ((c = i - 1; c < ${#cells[@]}; c += 4)); do mine+=("${cells[c]}"); done
  [[ $(all_ids "${out}/shards/${i}/results.jsonl") == "$(sorted "${mine[@]}")" &&
    $(ok_ids "${out}/shards/${i}/results.jsonl") == "$(sorted "${mine[@]}")" ]] ||
    fail "shard ${i} did not run exactly its cells ${mine[*]}: $(all_ids "${out}/shards/${i}/results.jsonl" | tr '\n' ' ')"
done
history=$(grep -o '"id":"[^"]*"\|"status":"[a-z]*"' "${out}/shards/2/results.jsonl" |
  paste -d' ' - - | grep "\"${cells[1]}\"" | cut -d'"' -f8 | tr '\n' ' ')
[[ ${history} == "failed ok " ]] ||
  fail "shard 2 should hold a failed, then an ok line for ${cells[1]}, not: ${history}"
[[ $(grep -c '^sweep.sbatch: job ' "${out}"/slurm/sweep-*_2.out) == 2 &&
  $(grep -c 'requeueing job' "${out}"/slurm/sweep-*_2.out) == 1 ]] ||
  fail "task 2 should have run twice (once requeued)"
for i in 1 3 4; do
  [[ $(grep -c '^sweep.sbatch: job ' "${out}"/slurm/sweep-*_"${i}".out) == 1 ]] ||
    fail "task ${i} should have run once"
done

# The merge: every cell once, all ok, equal to the local run.
[[ $(grep -o '"id":"[^"]*"' "${out}/results.jsonl" | cut -d'"' -f4 | LC_ALL=C sort) == "$(sorted "${cells[@]}")" ]] ||
  fail "the merged results.jsonl does not hold every cell exactly once: $(cat "${out}/results.jsonl")"
[[ $(ok_ids "${out}/results.jsonl" | wc -l) == "${#cells[@]}" ]] ||
  fail "a merged cell is not ok"
[[ $(untimed "${out}/results.jsonl") == "$(untimed "${tmp}/local/results.jsonl")" ]] ||
  fail "the merged results differ from the local sweep's: $(diff <(untimed "${tmp}/local/results.jsonl") <(untimed "${out}/results.jsonl"))"
# summary.csv without mean_seconds, max_seconds (columns 6, 7).
[[ $(cut -d, -f1-5,8- "${out}/summary.csv") == "$(cut -d, -f1-5,8- "${tmp}/local/summary.csv")" ]] ||
  fail "summary.csv differs from the local sweep's: $(diff "${tmp}/local/summary.csv" "${out}/summary.csv")"
[[ $(wc -l <"${out}/summary.csv") == 5 ]] || fail "summary.csv should have a header and 4 groups"
grep -q '<svg' "${out}/summary.svg" || fail "no summary.svg"
grep -q 'merged 4 shards' "${tmp}/submit.log" || fail "submit.sh did not report the merge"
say "merged: $(wc -l <"${out}/results.jsonl") cells, summary.csv equals the local sweep's"

# 2. A shard that fails for good: retried once, then no merge, exit 1.
((bad_status == 1)) || {
  cat "${tmp}/submit-bad.log" >&2
  fail "submit.sh --wait with a failing shard exited ${bad_status}, expected 1"
}
[[ ! -e ${bad}/results.jsonl ]] || fail "the merge ran although shard 3 failed"
grep -q 'ended CANCELLED Reason=DependencyNeverSatisfied' "${tmp}/submit-bad.log" &&
  grep -q 'ArrayTaskId=3 JobState=FAILED' "${tmp}/submit-bad.log" ||
  fail "submit.sh did not report the cancelled merge and the failed task 3: $(cat "${tmp}/submit-bad.log")"
[[ $(grep -c "\"id\":\"${cells[2]}\".*\"status\":\"failed\"" "${bad}/shards/3/results.jsonl") == 2 ]] ||
  fail "the failing cell should have run twice (one retry)"
say "a shard failing twice cancels the merge and submit.sh exits 1"

# 3. Resuming, as docs/sweep.md says, both at once: the same submit.sh
# command again (complete shards run nothing, the merge is redone); and,
# the cause fixed, the failed shard submitted alone, then merged by hand.
cp "${out}/results.jsonl" "${tmp}/merged-before.jsonl"
lines_before=$(cat "${out}"/shards/*/results.jsonl | wc -l)
printf '%s\n' "${out}/shards/2 ${cells[1]} once" >"${tmp}/faults"
rm -r "${bad}/shards/3/cells/${cells[2]}.result.json"  # the fix
resume_start=$(date +%s)
submit "${out}" >"${tmp}/submit-again.log" 2>&1 &
submit_pids+=($!)
shard3=$(sbatch --parsable --array=3 --cpus-per-task=1 --time=10 \
  --output="${bad}/slurm/sweep-%A_%a.out" --export=ALL,CATLAS="${tmp}/bin/catlas" \
  "${src}/scripts/slurm/sweep.sbatch" "${bad}" 4 "${grid[@]}")
shard3=${shard3%%;*}
for ((n = 0; n < 600; ++n)); do
  [[ -z $(squeue -h -j "${shard3}" 2>/dev/null) ]] && break
  sleep 0.2
done
again_status=0
wait "${submit_pids[0]}" || again_status=$?
submit_pids=()
say "resubmissions ended after $(($(date +%s) - resume_start)) s"
((again_status == 0)) || {
  cat "${tmp}/submit-again.log" >&2
  fail "the same submit.sh command again exited ${again_status}"
}
[[ $(cat "${out}"/shards/*/results.jsonl | wc -l) == "${lines_before}" ]] ||
  fail "submitting again ran cells that were done"
cmp -s "${out}/results.jsonl" "${tmp}/merged-before.jsonl" ||
  fail "merging again changed results.jsonl"
[[ $(scontrol show job -o "${shard3}" | grep -o 'JobState=[A-Z]*') == JobState=COMPLETED ]] ||
  fail "shard 3 submitted alone did not complete: $(scontrol show job -o "${shard3}")"
"${catlas}" sweep merge "${bad}"/shards/{1..4} -o "${bad}" >/dev/null ||
  fail "merging by hand failed"
[[ $(untimed "${bad}/results.jsonl") == "$(untimed "${tmp}/local/results.jsonl")" ]] ||
  fail "after shard 3 alone, the hand merge differs from the local sweep: $(diff <(untimed "${tmp}/local/results.jsonl") <(untimed "${bad}/results.jsonl"))"
say "submitting again resumes; one shard alone, merged by hand, completes the failed sweep"
say "passed in $(($(date +%s) - start_time)) s"

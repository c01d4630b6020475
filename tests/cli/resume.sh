#!/usr/bin/env bash
# A run killed with SIGKILL (or interrupted with Ctrl-C) and resumed with
# `catlas run --resume` gives the result of the same run never stopped
# (timings aside). The kill lands while a given solve of the run hangs (the
# solver's test hook, docs/cbc.md), so the iteration it stops in varies with
# N and is the same on every machine.
# Usage: resume.sh CATLAS_BINARY SOURCE_DIR
set -euo pipefail
catlas=$1
cd "$2"
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

same() {  # same A B: the two result files agree but for timings
  python3 - "$1" "$2" <<'PY'
import json, sys
sys.path.insert(0, "scripts")  # the source folder (cd above)
from compare_results import differences, cut_by_time
def strip(d):
    for it in d["iterations"]:
        for k in ("solve_seconds", "build_seconds"):
            it.pop(k, None)
        for r in it.get("repairs", []):
            r.pop("solve_seconds", None)
    return d
a, b = (strip(json.load(open(p))) for p in sys.argv[1:3])
if a != b:
    print("  differ at: " + ", ".join(differences(a, b)) + "; cut by time: " +
          (", ".join(sorted(set(cut_by_time(a)) | set(cut_by_time(b)))) or
           "none"), file=sys.stderr)
    sys.exit("the resumed result differs from the uninterrupted one")
if "resume" in b:
    sys.exit("the finished run still has a resume object")
PY
}

# kill_at SCENARIO OPTIONS... : runs once through, then for several solves N
# kills a run hanging in its N-th solve, resumes it and compares.
check_kills() {
  local scenario=$1 tag=$2
  shift 2
  "${catlas}" run "${scenario}" "$@" --quiet -o "${work}/${tag}-full.json"
  local resumed=0
  for n in 2 5 9 14 20; do
    local out="${work}/${tag}-${n}.json"
    rm -f "${out}"
    CATLAS_TEST_SOLVER_FAULT="hang@${n}" "${catlas}" run "${scenario}" "$@" \
      --quiet -o "${out}" &
    local pid=$!
    # Kill it outright a moment later: in its N-th solve, which hangs, or
    # wherever a slower machine has it then.
    sleep 0.7
    if ! kill -0 "${pid}" 2>/dev/null; then
      wait "${pid}" || true
      continue  # the run had fewer solves: nothing to resume
    fi
    kill -9 "${pid}"
    wait "${pid}" 2>/dev/null || true
    [[ -f ${out} ]] || continue  # killed in its first iteration
    # Killed after its last journal (the run had fewer solves and was still
    # exiting, e.g. slowly under a sanitizer): the finished result, nothing
    # to resume.
    if ! python3 -c 'import json,sys; sys.exit("resume" not in json.load(open(sys.argv[1])))' "${out}"; then
      same "${work}/${tag}-full.json" "${out}" || fail "${tag}: finished before solve ${n}"
      continue
    fi
    echo "${tag}: killed in solve ${n} after" \
      "$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["iterations"]))' "${out}")" \
      "iterations"
    "${catlas}" run --resume "${out}" --quiet ||
      fail "${tag}: resume after solve ${n} exited $?"
    same "${work}/${tag}-full.json" "${out}" || fail "${tag}: solve ${n}"
    resumed=$((resumed + 1))
  done
  ((resumed >= 2)) || fail "${tag}: only ${resumed} runs were killed mid-way"
}

# The time limits are far above what the rounds take, also in a sanitizer
# build on a loaded machine: no search of either run may be cut by the time
# limit's safety nets (docs/planner.md), or the two runs would differ by the
# machine's load.
check_kills examples/tiny-carry.json tiny --seed 3 --time-limit 300
check_kills examples/tiny-carry.json tiny-norepair --seed 5 --repair off \
  --time-limit 300
check_kills examples/planetary.json case-study --seed 1 --max-iterations 4 \
  --time-limit 120

# Ctrl-C: the loop stops after the iteration it is in, writes its result
# with what --resume needs, and the resumed run ends as the uninterrupted one.
"${catlas}" run examples/planetary.json --seed 2 --max-iterations 6 \
  --time-limit 120 --quiet -o "${work}/cs2-full.json"
out="${work}/interrupted.json"
interrupted=0
for attempt in 1 2 3; do
  rm -f "${out}"
  "${catlas}" run examples/planetary.json --seed 2 --max-iterations 6 \
    --time-limit 120 --quiet -o "${out}" &
  pid=$!
  for _ in $(seq 1 200); do  # until the journal holds an iteration
    sleep 0.05
    [[ -f ${out} ]] && break
  done
  kill -INT "${pid}" 2>/dev/null || true
  rc=0
  wait "${pid}" || rc=$?
  if [[ ${rc} == 130 ]]; then
    interrupted=1
    break
  fi
  [[ ${rc} == 0 ]] || fail "interrupted run exited ${rc}"
done
((interrupted)) || fail "the run ended before Ctrl-C reached it, three times"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['interrupted'] and 'resume' in d" "${out}" ||
  fail "the interrupted result cannot be resumed"
"${catlas}" run --resume "${out}" --quiet
same "${work}/cs2-full.json" "${out}" || fail "resume after Ctrl-C"

# What --resume refuses: a finished run, other settings, a changed scenario.
expect_error() {  # expect_error ID COMMAND...
  local id=$1 rc=0
  shift
  local err
  err=$("$@" 2>&1 >/dev/null) || rc=$?
  [[ ${rc} == 2 ]] || fail "$*: exit ${rc}, expected 2: ${err}"
  grep -q "\[${id}\]" <<<"${err}" || fail "$*: expected [${id}]: ${err}"
}
expect_error resume.finished "${catlas}" run --resume "${work}/tiny-full.json"
expect_error cli.resume_options "${catlas}" run --resume "${out}" --seed 4
# Every setting of the table that changes results, the new ones too.
expect_error cli.resume_options "${catlas}" run --resume "${out}" --gap 0.01
expect_error cli.resume_options "${catlas}" run --resume "${out}" --patience 3
cp examples/tiny-carry.json "${work}/scenario.json"
CATLAS_TEST_SOLVER_FAULT="hang@6" "${catlas}" run "${work}/scenario.json" \
  --seed 3 --time-limit 1 --quiet -o "${work}/edited.json" &
pid=$!
sleep 1
kill -9 "${pid}"
wait "${pid}" 2>/dev/null || true
sed -i 's/"seed": 7/"seed": 8/' "${work}/scenario.json"
expect_error resume.scenario "${catlas}" run --resume "${work}/edited.json"
echo "killed and interrupted runs resume to the uninterrupted result"

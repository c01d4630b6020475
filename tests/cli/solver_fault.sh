#!/usr/bin/env bash
# A solver that crashes inside every solve (the test hook
# CATLAS_TEST_SOLVER_FAULT, docs/cbc.md) fails those solves, not catlas:
# plan reports solver_failed with the reason and still writes a plan, run
# and a sweep cell go on to the end and write their results.
# Usage: solver_fault.sh CATLAS_BINARY SOURCE_DIR
set -euo pipefail
catlas=$1
cd "$2"
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# plan: the round falls back on its start.
out=$(CATLAS_TEST_SOLVER_FAULT=abort "${catlas}" plan examples/tiny-carry.json \
  -o "${work}/plan.json") || fail "plan exited $?: ${out}"
grep -q '^status: solver_failed$' <<<"${out}" || fail "plan status: ${out}"
grep -q '^reason: the solver crashed (signal 6' <<<"${out}" ||
  fail "plan reason: ${out}"
"${catlas}" check examples/tiny-carry.json "${work}/plan.json" >/dev/null || fail "the fallback plan does not check"

# run: every round from the second on fails; the loop runs its iterations.
out=$(CATLAS_TEST_SOLVER_FAULT=segv@2- "${catlas}" run examples/tiny-carry.json \
  --seed 0 -o "${work}/result.json" 2>&1) || fail "run exited $?: ${out}"
grep -q '(solver_failed)' <<<"${out}" || fail "run progress: ${out}"
grep -q '^not converged after 5 iterations$' <<<"${out}" ||
  fail "run end: ${out}"
python3 - "${work}/result.json" <<'PY' || fail "run result"
import json, sys
r = json.load(open(sys.argv[1]))
statuses = [i["status"] for i in r["iterations"]]
assert len(statuses) == 5, statuses
assert "solver_failed" in statuses, statuses
PY

# sweep: its workers solve in their own process; one that dies is resumed
# in isolation, and the cells finish.
out=$(CATLAS_TEST_SOLVER_FAULT=abort@4 "${catlas}" sweep \
  examples/tiny-carry.json --seeds 2 -j 1 -o "${work}/sweep" 2>&1) ||
  fail "sweep exited $?: ${out}"
grep -q 'tiny-carry-s0 killed by signal 6; resuming it in isolation' \
  <<<"${out}" || fail "sweep retry: ${out}"
python3 - "${work}/sweep/results.jsonl" <<'PY' || fail "sweep records: ${out}"
import json, sys
records = [json.loads(line) for line in open(sys.argv[1])]
assert len(records) == 2, records
assert all(r["status"] == "ok" for r in records), records
PY
# Every run isolated (--isolate on): no worker dies.
out=$(CATLAS_TEST_SOLVER_FAULT=abort "${catlas}" sweep examples/tiny-carry.json \
  --seeds 1 -j 1 --isolate on -o "${work}/sweep-on" 2>&1) ||
  fail "sweep --isolate on exited $?: ${out}"
grep -q 'resuming' <<<"${out}" && fail "an isolated worker died: ${out}"
# Without isolation at all (--isolate off) the cell fails, and says so.
rc=0
out=$(CATLAS_TEST_SOLVER_FAULT=abort "${catlas}" sweep examples/tiny-carry.json \
  --seeds 1 -j 1 --isolate off -o "${work}/sweep-off" 2>&1) || rc=$?
[[ ${rc} == 1 ]] || fail "sweep --isolate off exited ${rc}: ${out}"
grep -q 'killed by signal 6' "${work}/sweep-off/results.jsonl" ||
  fail "sweep --isolate off record"
echo "solver faults contained in plan, run and sweep"

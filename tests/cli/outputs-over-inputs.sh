#!/usr/bin/env bash
# catlas run --save-plans DIR and --report DIR (and catlas sweep -o DIR)
# write files of fixed names into DIR; an input of the run (the scenario,
# its LOMAP file) in DIR under one of those names was replaced. Each such run is refused before any
# work starts (exit 2, cli.overwrite_input) and the input stays as it was.
# Usage: outputs-over-inputs.sh CATLAS (run in the source folder).
set -u
catlas=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
refused() {  # FILE ARGS...: catlas ARGS must refuse to write over FILE
  local file=$1
  shift
  local before out rc
  before=$(cksum <"$file")
  out=$("$catlas" "$@" 2>&1)
  rc=$?
  if [[ $rc -ne 2 || $out != *"[cli.overwrite_input]"* ]]; then
    printf 'FAIL: catlas %s -> exit %d:\n%s\n' "$*" "$rc" "$out"
    failed=1
  fi
  if [[ $(cksum <"$file") != "$before" ]]; then
    echo "FAIL: catlas $* changed $file"
    failed=1
  fi
}
mkdir "$work/plans" "$work/report" "$work/lomap"
# The scenario under a name --save-plans writes (iteration 0's plan) ...
cp examples/tiny-carry.json "$work/plans/iteration-0-plan.json"
refused "$work/plans/iteration-0-plan.json" run \
  "$work/plans/iteration-0-plan.json" --max-iterations 1 --quiet \
  --save-plans "$work/plans"
# ... or the temporary file of one (iteration 1 of 2).
cp examples/tiny-carry.json "$work/plans/iteration-1-stocks.json.tmp"
refused "$work/plans/iteration-1-stocks.json.tmp" run \
  "$work/plans/iteration-1-stocks.json.tmp" --max-iterations 2 --quiet \
  --save-plans "$work/plans"
# The scenario as the report's index.html.
cp examples/tiny-carry.json "$work/report/index.html"
refused "$work/report/index.html" run "$work/report/index.html" \
  --max-iterations 1 --quiet --report "$work/report"
# The scenario's LOMAP file as a report picture.
sed 's/"lomap": "planetary-10x15.yaml"/"lomap": "run.svg"/' \
  examples/planetary.json >"$work/lomap/planetary.json"
cp examples/planetary-10x15.yaml "$work/lomap/run.svg"
refused "$work/lomap/run.svg" run "$work/lomap/planetary.json" \
  --max-iterations 1 --quiet --report "$work/lomap"
# catlas sweep -o DIR: a scenario file as DIR/sweep.json (--restart removed
# it) or as a cell's log in DIR/cells (truncated by the worker).
mkdir -p "$work/sweep/cells"
cp examples/tiny-line.json "$work/sweep/sweep.json"
refused "$work/sweep/sweep.json" sweep "$work/sweep/sweep.json" --restart \
  --quiet --time-limit 10 -j 1 -o "$work/sweep"
cp examples/tiny-line.json "$work/sweep/cells/tiny.log"
refused "$work/sweep/cells/tiny.log" sweep "$work/sweep/cells/tiny.log" \
  --quiet --time-limit 10 -j 1 -o "$work/sweep"
# A name the run does not write (iteration 5 of a 2-iteration run) is fine.
cp examples/tiny-carry.json "$work/plans/iteration-5-plan.json"
if ! "$catlas" run "$work/plans/iteration-5-plan.json" --max-iterations 2 \
  --quiet --repair off --save-plans "$work/plans" >/dev/null; then
  echo "FAIL: a run whose scenario the run does not overwrite was refused"
  failed=1
fi
[[ $failed -eq 0 ]] && echo "outputs over inputs: every run and sweep refused"
exit $failed

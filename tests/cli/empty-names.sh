#!/usr/bin/env bash
# An option that names a file or a folder, given as '' (which the golden
# cases cannot express): a command-line error naming the option, exit 2.
# Before, plan -o '', run -o '', --save-plans '' and --report '' wrote
# nothing without a word, render --stocks '' drew the truth, and plan
# --stocks '' said "cannot read the file" without a file.
# Usage: empty-names.sh CATLAS (run in the source folder).
set -u
catlas=$1
failed=0
rm -f out/test-cli/never.svg
expect() {  # OPTION ARGS...: catlas ARGS must refuse OPTION's empty value
  local option=$1
  shift
  local out rc
  out=$("$catlas" "$@" 2>&1)
  rc=$?
  if [[ $rc -ne 2 || $out != *"catlas: error: $option: expected a file name, got ''"* ]]; then
    printf 'FAIL: catlas %s -> exit %d:\n%s\n' "$*" "$rc" "$out"
    failed=1
  fi
}
scenario=examples/tiny-carry.json
plan=tests/cli/data/plan-tiny-carry.json
expect --output plan "$scenario" -o ''
expect --stocks plan "$scenario" --stocks ''
expect --omega plan "$scenario" --omega ''
expect --variance plan "$scenario" --risk 0.1 --variance ''
expect --write-lp plan "$scenario" --write-lp ''
expect --write-mps plan "$scenario" --write-mps ''
expect --output run "$scenario" -o ''
expect --save-plans run "$scenario" --save-plans ''
expect --report run "$scenario" --report ''
expect --output render "$scenario" -o ''
expect --stocks render "$scenario" "$plan" --stocks '' -o out/test-cli/never.svg
expect --omega render "$scenario" --omega '' -o out/test-cli/never.svg
expect --output sweep "$scenario" -o ''
expect --output sweep merge tests/cli/data/sweep/shard-1 -o ''
if [[ -e out/test-cli/never.svg ]]; then
  echo "FAIL: render wrote out/test-cli/never.svg"
  failed=1
fi
[[ $failed -eq 0 ]] && echo "empty names: every option refused"
exit $failed

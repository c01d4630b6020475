#!/usr/bin/env bash
# The paper's case study from a clean clone: installs the dependencies,
# builds catlas (Release, build/) and runs the main job on
# examples/planetary.json: up to ten iterations of the loop, an oracle round, the
# result in out/planetary-result.json, every round's files in
# out/planetary-plans/ and the report in out/planetary-report/index.html.
# Extra arguments are passed on to catlas run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lib.sh
build_catlas

# MAIN JOB: the paper's case study, the iterative loop with the simulator,
# then an oracle round (planned on the truth) as the reference.
mkdir -p out
build/catlas validate examples/planetary.json > /dev/null
# The paper's loop, without repair during execution (docs/results.md, "Risk and repair").
build/catlas run examples/planetary.json --max-iterations 10 --oracle --repair off \
  --save-plans out/planetary-plans --report out/planetary-report \
  -o out/planetary-result.json "$@"
echo "run-case-study: open out/planetary-report/index.html in a browser"

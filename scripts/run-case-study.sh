#!/usr/bin/env bash
# The paper's case study from a clean clone: installs the dependencies,
# builds catlas (Release, build/) and runs the main job on
# examples/planetary.json. Extra arguments are passed on to catlas.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh

quietly() {  # runs a command, showing its output only if it fails
  local log
  log=$(mktemp)
  if ! "$@" >"${log}" 2>&1; then
    cat "${log}" >&2
    rm -f "${log}"
    echo "run-case-study: failed: $*" >&2
    exit 1
  fi
  rm -f "${log}"
}
echo "run-case-study: building catlas (build/)"
quietly cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCATLAS_WERROR=ON \
  -DCATLAS_SANITIZE=OFF
quietly cmake --build build --target catlas_cli -j"${JOBS:-2}"

# MAIN JOB: the paper's case study, the iterative loop with the simulator,
# then an oracle round (planned on the truth) as the reference.
mkdir -p out
build/catlas validate examples/planetary.json > /dev/null
build/catlas run examples/planetary.json --max-iterations 10 --oracle \
  --save-plans out/planetary-plans --report out/planetary-report \
  -o out/planetary-result.json "$@"
echo "run-case-study: open out/planetary-report/index.html in a browser"

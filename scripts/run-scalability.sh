#!/usr/bin/env bash
# The paper's scalability study from a clean clone: installs the
# dependencies, builds catlas (Release, build/) and sweeps the paper's grid
# (N = 5..8, M = 1..5, 5 resource placements each: 100 runs of the loop) in
# out/scalability/ (results.jsonl, summary.csv, summary.svg). Resumable: run
# it again after an interruption. Extra arguments are passed on to
# catlas sweep (e.g. -j 4, --shard 1/3).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/lib.sh
build_catlas
build/catlas sweep --grid N=5,6,7,8 --robots M=1,2,3,4,5 --seeds 5 \
  -o out/scalability "$@"

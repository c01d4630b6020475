#!/usr/bin/env bash
# Planner benchmark: model size, build and solve time, nodes and peak memory
# of single planning rounds, with and without the constructive MIP start,
# measured side by side in one run. Usage: bash scripts/bench.sh [TIME_LIMIT]
set -euo pipefail
cd "$(dirname "$0")/.."
limit=${1:-60}
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target catlas_cli > /dev/null
cases=(
  "planetary-oracle|examples/planetary.json --stocks truth --alpha 0"
  "planetary-round0|examples/planetary.json --stocks zero --alpha 1"
  "planetary-truth-alpha0.5|examples/planetary.json --stocks truth --alpha 0.5"
  "grid-8x8-m5-oracle|examples/scalability-8x8-m5.json --stocks truth --alpha 0"
  "grid-8x8-m5-round0|examples/scalability-8x8-m5.json --stocks zero --alpha 1"
)
printf '%-26s %-9s %-9s %-6s %-6s %-8s %-8s %-6s %-8s %-8s %-7s\n' \
  case start status sat exp vars rows nodes build_s solve_s peak_MB
for entry in "${cases[@]}"; do
  name=${entry%%|*}
  args=${entry#*|}
  for start in heuristic plain; do
    extra=""
    [[ $start == plain ]] && extra="--no-heuristic"
    # shellcheck disable=SC2086
    out=$(/usr/bin/time -f 'peak_kb: %M' build/catlas plan $args $extra \
            --threads 2 --time-limit "$limit" 2>&1 || true)
    get() { grep -m1 "^$1:" <<<"$out" | awk '{print $2}'; }
    printf '%-26s %-9s %-9s %-6s %-6s %-8s %-8s %-6s %-8s %-8s %-7s\n' \
      "$name" "$start" "$(get status)" "$(get satisfaction)" "$(get exploration)" \
      "$(get variables)" "$(get constraints)" "$(get nodes)" "$(get build_seconds)" \
      "$(get solve_seconds)" "$(( $(get peak_kb) / 1024 ))"
  done
done

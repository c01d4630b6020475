#!/usr/bin/env bash
# The trade-off of risk-aware stocks and repair during execution (docs/results.md,
# "Risk and repair"): the case study's loop for ε in {0, 0.05, 0.2} x repair
# {off, on}, seeds 1-7, both exploration weights, and one table row per
# setting (iterations to planned 1, iterations executed below planned, mean
# executed J_sat per iteration, total solve time, converged runs).
#
#   bash scripts/risk-repair-table.sh [OUT_DIR]
#
# Environment: WEIGHTS (default "0.001 1"), RISKS ("0 0.05 0.2"), SEEDS
# ("1 2 3 4 5 6 7"), TIME_LIMIT (10 s per round), THREADS (1),
# MAX_ITERATIONS (10), CATLAS (build/catlas). A run whose result file exists
# is not run again (delete OUT_DIR to start over).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/risk-repair}
catlas=${CATLAS:-build/catlas}
weights=${WEIGHTS:-0.001 1}
risks=${RISKS:-0 0.05 0.2}
seeds=${SEEDS:-1 2 3 4 5 6 7}
time_limit=${TIME_LIMIT:-10}
threads=${THREADS:-1}
max_iterations=${MAX_ITERATIONS:-10}
mkdir -p "$out"
[ -x "$catlas" ] || { echo "no $catlas: build first" >&2; exit 2; }

for w in $weights; do
  for eps in $risks; do
    for repair in off on; do
      for s in $seeds; do
        f="$out/w$w-eps$eps-repair$repair-s$s.json"
        [ -s "$f" ] && continue
        "$catlas" run examples/planetary.json --seed "$s" \
          --max-iterations "$max_iterations" --time-limit "$time_limit" \
          --threads "$threads" --exploration-weight "$w" --risk "$eps" \
          --repair "$repair" --quiet -o "$f"
      done
    done
  done
done

python3 - "$out" "$weights" "$risks" "$seeds" <<'EOF'
import json, sys
out, weights, risks, seeds = sys.argv[1], *(a.split() for a in sys.argv[2:])
tol = 1e-6
print("| w | ε | repair | first iteration with planned 1 (from 0; mean, min–max) | "
      "executed < planned | mean executed J_sat | repairs taken / tried | "
      "converged | "
      "total solve s |")
print("|---|---|---|---|---|---|---|---|---|")
for w in weights:
    for eps in risks:
        for repair in ("off", "on"):
            first, below, iters, executed, solve, conv, repairs, taken = \
                [], 0, 0, 0.0, 0.0, 0, 0, 0
            for s in seeds:
                d = json.load(open(f"{out}/w{w}-eps{eps}-repair{repair}-s{s}.json"))
                conv += bool(d["converged"])
                its = d["iterations"]
                hit = [i["iteration"] for i in its
                       if i["satisfaction_planned"] >= 1 - tol]
                first.append(hit[0] if hit else None)
                for i in its:
                    iters += 1
                    executed += i["satisfaction_executed"]
                    below += (i["satisfaction_executed"] <
                              i["satisfaction_planned"] - tol)
                    solve += i.get("solve_seconds", 0)
                    for r in i.get("repairs", []):
                        repairs += 1
                        taken += bool(r.get("accepted"))
                        solve += r.get("solve_seconds", 0)
            reached = [x for x in first if x is not None]
            to_one = (f"{sum(reached) / len(reached):.2f} "
                      f"({min(reached)}–{max(reached)})" if reached else "—")
            if len(reached) < len(first):
                to_one += f", {len(first) - len(reached)} never"
            print(f"| {w} | {eps} | {repair} | {to_one} | {below} of {iters} | "
                  f"{executed / iters:.3f} | {taken} / {repairs} | {conv} of {len(seeds)} | "
                  f"{solve:.1f} |")
EOF

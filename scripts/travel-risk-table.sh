#!/usr/bin/env bash
# Travel risk and repair on the case study's map with uncertain crater
# crossings (README, "Travel uncertainty"; examples/planetary-travel.json):
# the loop for the travel risk EPS in {none (the nominal weights), 0, 0.05,
# 0.2, 0.5} x repair {off, on}, seeds 1..SEEDS, one table row per setting
# (planned J_sat, executed J_sat, iterations executed as planned, iterations
# that achieve their planned J_sat, success probability, solve time), then
# the check of the travel risk over seeds 1..CHECK_SEEDS without repair: the
# fraction of executions (iterations planning J_sat > 0) that achieve their
# planned J_sat against 1 - EPS, with its standard error.
#
#   bash scripts/travel-risk-table.sh [OUT_DIR]
#
# Environment: RISKS (default "none 0 0.05 0.2 0.5"), SEEDS (50),
# CHECK_SEEDS (200), MAX_ITERATIONS (6), TIME_LIMIT (3 s per round),
# JOBS (2 runs at a time, one solver thread each), CATLAS (build/catlas). A
# run whose result file exists is not run again (delete OUT_DIR to start
# over).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/travel-risk}
catlas=${CATLAS:-build/catlas}
risks=${RISKS:-none 0 0.05 0.2 0.5}
seeds=${SEEDS:-50}
check_seeds=${CHECK_SEEDS:-200}
max_iterations=${MAX_ITERATIONS:-6}
time_limit=${TIME_LIMIT:-3}
jobs=${JOBS:-2}
scenario=examples/planetary-travel.json
mkdir -p "$out"
[ -x "$catlas" ] || { echo "no $catlas: build first" >&2; exit 2; }

# One line per run: EPS REPAIR SEED, seed by seed, so that a run stopped
# part way has every setting for its first seeds (start it again to go on,
# or print the tables of those seeds with smaller SEEDS and CHECK_SEEDS).
runs() {
  local last=$seeds
  [ "$check_seeds" -gt "$seeds" ] && last=$check_seeds
  for s in $(seq 1 "$last"); do
    for eps in $risks; do
      for repair in off on; do
        [ "$repair" = on ] && [ "$s" -gt "$seeds" ] && continue
        [ "$repair" = off ] && [ "$s" -gt "$seeds" ] && [ "$s" -gt "$check_seeds" ] && continue
        echo "$eps $repair $s"
      done
    done
  done
}
one_run() {
  local eps=$1 repair=$2 s=$3
  local f="$out/eps$eps-repair$repair-s$s.json"
  [ -s "$f" ] && return 0
  local risk=()
  [ "$eps" != none ] && risk=(--travel-risk "$eps")
  "$catlas" run "$scenario" --seed "$s" --max-iterations "$max_iterations" \
    --time-limit "$time_limit" --threads 1 "${risk[@]}" --repair "$repair" \
    --isolate off --quiet -o "$f.tmp" && mv "$f.tmp" "$f"
}
export -f one_run
export out catlas scenario max_iterations time_limit
start=$(date +%s)
runs | xargs -P "$jobs" -L 1 bash -c 'one_run "$@" || exit 255' _
echo "runs: $(( $(date +%s) - start )) s wall" >&2

python3 - "$out" "$risks" "$seeds" "$check_seeds" <<'EOF'
import json, math, sys
out, risks, seeds, check_seeds = sys.argv[1], sys.argv[2].split(), \
    int(sys.argv[3]), int(sys.argv[4])
tol = 1e-6


def iterations(eps, repair, last):
    for s in range(1, last + 1):
        d = json.load(open(f"{out}/eps{eps}-repair{repair}-s{s}.json"))
        yield from d["iterations"]


print(f"Seeds 1–{seeds}, per iteration (all iterations of all runs):\n")
print("| travel risk EPS | repair | iterations | planned J_sat | executed J_sat | "
      "executed as planned | achieved planned J_sat | success probability | "
      "repairs taken / tried | solve s per iteration |")
print("|---|---|---|---|---|---|---|---|---|---|")
for eps in risks:
    for repair in ("off", "on"):
        its = list(iterations(eps, repair, seeds))
        n = len(its)
        planned = sum(i["satisfaction_planned"] for i in its) / n
        executed = sum(i["satisfaction_executed"] for i in its) / n
        as_planned = sum(bool(i["travel"]["as_planned"]) for i in its) / n
        achieved = sum(i["satisfaction_executed"] >=
                       i["satisfaction_planned"] - tol for i in its) / n
        success = sum(i["success_probability"] for i in its) / n
        tried = sum(len(i.get("repairs", [])) for i in its)
        taken = sum(bool(r.get("accepted")) for i in its
                    for r in i.get("repairs", []))
        solve = sum(i.get("solve_seconds", 0) +
                    sum(r.get("solve_seconds", 0) for r in i.get("repairs", []))
                    for i in its) / n
        name = "none (nominal)" if eps == "none" else eps
        print(f"| {name} | {repair} | {n} | {planned:.3f} | {executed:.3f} | "
              f"{as_planned:.3f} | {achieved:.3f} | {success:.3f} | "
              f"{taken} / {tried} | {solve:.2f} |")

print(f"\nSeeds 1–{check_seeds}, repair off, the iterations that plan J_sat > 0:\n")
print("| travel risk EPS | executions | achieved planned J_sat | standard error | "
      "1 − EPS | at least 1 − EPS within 3 SE | executed as planned | "
      "mean success probability |")
print("|---|---|---|---|---|---|---|---|")
for eps in risks:
    its = [i for i in iterations(eps, "off", check_seeds)
           if i["satisfaction_planned"] > tol]
    n = len(its)
    p = sum(i["satisfaction_executed"] >= i["satisfaction_planned"] - tol
            for i in its) / n
    se = math.sqrt(p * (1 - p) / n)
    as_planned = sum(bool(i["travel"]["as_planned"]) for i in its) / n
    success = sum(i["success_probability"] for i in its) / n
    if eps == "none":
        target, holds = "—", "—"
    else:
        target = f"{1 - float(eps):.2f}"
        holds = "yes" if p + 3 * se >= 1 - float(eps) else "NO"
    name = "none (nominal)" if eps == "none" else eps
    print(f"| {name} | {n} | {p:.3f} | {se:.3f} | {target} | {holds} | "
          f"{as_planned:.3f} | {success:.3f} |")
EOF

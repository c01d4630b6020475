#!/usr/bin/env bash
# Planner benchmark: model size, build and solve time, nodes and peak memory
# of single planning rounds, measured side by side in one run:
#   1. single rounds of the case study and of the sweep's largest cell
#      (8x8, M = 5), with catlas' constructive start and without it;
#   2. a round whose belief cannot pay for every task (tests/data/relay-round),
#      and every round of the case study's loop, replayed from the belief and
#      uncertainty map the loop planned on (catlas run --save-plans);
#   3. the shape suite (tests/data/shapes/cases.tsv): missions of every shape
#      with their optima, with the start and with CBC alone, the wall time of
#      each `catlas plan` (the bounds and the until cases included; SHAPES_ONLY=1:
#      this section alone);
#   4. with SCALE=1, the scaling table: one oracle round of the paper's
#      generated grid for N = 10, 20, 40, 60, 80, 100 and M = N/2 and N
#      robots per class (3 classes), one thread: wall time, peak memory,
#      columns built and status (SCALE_ONLY=1: this section alone;
#      SCALE_N="10 20" other sizes; SCALE_TSV=FILE also writes the rows as
#      TSV, which scripts/scale-plot.py draws as docs/img/scale.svg).
#   5. determinism (DETERMINISM_ONLY=1: this section alone): the case study's
#      loop at both weights (seeds DET_SEEDS, default 1) and the paper grid's
#      8x8 cells at w = 1 (robots DET_ROBOTS, default 1-5, seeds DET_GRID_SEEDS,
#      default 2), run twice, idle and with a busy loop on every core; the
#      result files compared timings aside (scripts/compare_results.py):
#      identical, or the rows where the time limit's safety net cut a search.
#      DET_BIN=PATH runs it with another catlas binary (e.g. the sanitizer
#      build's, build-asan/catlas); DET_TIME_LIMIT=S sets every round's time
#      limit, the safety net (default: the scenarios' own, 60 s), e.g. for a
#      build many times slower than Release.
#   6. with EXPLORE_SCALE=1 (EXPLORE_SCALE_ONLY=1: this section alone),
#      exploration at scale: one round at w = alpha = 1 on an N x N grid
#      (N = 60, 150, 200, 300; EXPLORE_N other sizes) with the paper's
#      mission at K = 3N, 3 robots per class, the truth as stocks: too large
#      for its model, so the start on the graph, explored, is the result;
#      status, J_sat, J_exp, wall time, peak memory and what stopped it.
# Usage: bash scripts/bench.sh [TIME_LIMIT]   (default 60 s per round)
# BASELINE=PATH runs every round also with the catlas binary at PATH (e.g. a
# build of an earlier commit), one line each, next to this build's
# ("binary" column: this / base), so that before/after figures come from one
# run on the same machine state.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=${1:-60}
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target catlas_cli > /dev/null
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT

binaries=("this|build/catlas")
if [[ -n ${BASELINE:-} ]]; then
  [[ -x ${BASELINE} ]] || { echo "bench: BASELINE=${BASELINE} is not an executable" >&2; exit 2; }
  binaries+=("base|${BASELINE}")
fi

header() {
  printf '%-26s %-6s %-9s %-9s %-6s %-6s %-8s %-8s %-6s %-8s %-8s %-7s\n' \
    case binary start status sat exp vars rows nodes build_s solve_s peak_MB
}
# CBC alone: the whole model without the start and, where the binary has the
# split, without the until cases (docs/planner.md, lever 9).
plain_args() {
  echo --no-heuristic
  if "$1" plan --help 2>/dev/null | grep -- --no-until-cases > /dev/null; then
    echo --no-until-cases
  fi
}
# bench_round NAME START ARGS...: one `catlas plan` per binary, one line of
# figures each.
bench_round() {
  local name=$1 start=$2 out entry label bin
  shift 2
  local extra=()
  for entry in "${binaries[@]}"; do
    label=${entry%%|*}
    bin=${entry#*|}
    extra=()
    [[ $start == plain ]] && mapfile -t extra < <(plain_args "${bin}")
    out=$(/usr/bin/time -f 'peak_kb: %M' "${bin}" plan "$@" "${extra[@]}" \
            --threads "${round_threads:-2}" --time-limit "${limit}" -o "${work}/plan.json" 2>&1 || true)
    get() { grep -m1 "^$1:" <<<"${out}" | awk '{print $2}'; }
    printf '%-26s %-6s %-9s %-9s %-6s %-6s %-8s %-8s %-6s %-8s %-8s %-7s\n' \
      "${name}" "${label}" "${start}" "$(get status)" "$(get satisfaction)" \
      "$(get exploration)" "$(get variables)" "$(get constraints)" "$(get nodes)" \
      "$(get build_seconds)" "$(get solve_seconds)" "$(( $(get peak_kb) / 1024 ))"
  done
}

# The shape suite (tests/data/shapes/cases.tsv): every case once with the
# start and once as CBC alone (plain_args), one thread; `opt` says whether the
# proven J_sat equals the kept optimum (within the gap 0.001), `slower`
# whether the start took more than 10 % + 0.5 s longer than CBC alone.
shape_suite() {
  local bin=${1:-build/catlas} name shape check args optimum how line
  printf '%-26s %-46s %-7s | %-11s %-8s %-8s %-8s | %-11s %-8s %-8s %-8s | %-3s %-6s\n' \
    case shape optimum status J_sat bound wall_s status J_sat bound wall_s opt slower
  while IFS=$'\t' read -r name shape check args optimum how; do
    [[ -z ${name} || ${name} == \#* ]] && continue
    read -r -a argv <<<"${args}"
    line=()
    for start in heuristic plain; do
      local extra=()
      [[ ${start} == plain ]] && mapfile -t extra < <(plain_args "${bin}")
      out=$(/usr/bin/time -f 'wall: %e' "${bin}" plan "tests/data/shapes/${name}.json" \
              "${argv[@]}" "${extra[@]}" --threads 1 --time-limit "${limit}" 2>&1 || true)
      get() { grep -m1 "^$1:" <<<"${out}" | awk '{print $2}'; }
      line+=("$(get status)" "$(get satisfaction)" "$(get best_bound)" "$(get wall)")
    done
    local opt slower
    opt=$(awk -v st="${line[0]}" -v j="${line[1]}" -v o="${optimum}" 'BEGIN {
      split(o, f, "/"); v = (2 in f) ? f[1] / f[2] : f[1];
      print (st == "optimal" && j != "" && j <= v + 1e-6 && j >= v * 0.999 - 1e-6) ? "yes" : "no" }')
    slower=$(awk -v a="${line[3]}" -v b="${line[7]}" 'BEGIN { print (a > 1.1 * b + 0.5) ? "SLOWER" : "-" }')
    printf '%-26s %-46s %-7s | %-11s %-8s %-8s %-8s | %-11s %-8s %-8s %-8s | %-3s %-6s\n' \
      "${name}" "${shape:0:46}" "${optimum}" "${line[@]}" "${opt}" "${slower}"
  done < tests/data/shapes/cases.tsv
}

# Untils of resource tasks on the case study's map (tests/data/until), which
# the start does not prove: with the start and CBC alone, one thread.
until_rounds() {
  echo
  echo "== untils of resource tasks the start does not prove (tests/data/until), one thread"
  header
  round_threads=1
  for f in tests/data/until/*.json; do
    for start in heuristic plain; do
      bench_round "$(basename "${f}" .json)" "${start}" "${f}" --stocks truth --alpha 0
    done
  done
  round_threads=2
}

# The determinism check: the same runs idle and under full load.
determinism() {
  local det=${work}/det seeds=${DET_SEEDS:-1} robots=${DET_ROBOTS:-1,2,3,4,5}
  local grid_seeds=${DET_GRID_SEEDS:-2} label w s i status=0
  local bin=${DET_BIN:-build/catlas}
  local net=()
  [[ -n ${DET_TIME_LIMIT:-} ]] && net=(--time-limit "${DET_TIME_LIMIT}")
  mkdir -p "${det}"
  echo
  echo "== determinism (${bin}): case study at w = 0.001 and 1 (seeds ${seeds}), 8x8 cells at w = 1"
  echo "   (M = ${robots}, ${grid_seeds} seeds), idle and with $(nproc) busy loops; timings aside"
  [[ -n ${DET_TIME_LIMIT:-} ]] && echo "   time limit (the safety net) ${DET_TIME_LIMIT} s"
  det_runs() {
    for w in 0.001 1; do
      for s in ${seeds//,/ }; do
        "${bin}" run examples/planetary.json --exploration-weight "${w}" --seed "${s}" \
          "${net[@]}" --quiet -o "${det}/$1-planetary-w${w}-s${s}.json" > /dev/null
      done
    done
    "${bin}" sweep --grid N=8 --robots "M=${robots}" --seeds "${grid_seeds}" \
      --exploration-weight 1 "${net[@]}" -j 1 --quiet -o "${det}/$1-grid" > /dev/null
  }
  local t0=${SECONDS}
  det_runs idle
  echo "   idle: $(( SECONDS - t0 )) s"
  local busy=()
  for (( i = 0; i < $(nproc); ++i )); do
    (while :; do :; done) &
    busy+=($!)
  done
  t0=${SECONDS}
  det_runs loaded || status=$?
  kill "${busy[@]}"
  wait "${busy[@]}" 2> /dev/null || true
  echo "   loaded: $(( SECONDS - t0 )) s"
  [[ ${status} == 0 ]] || { echo "determinism: a loaded run failed (${status})"; return 1; }
  for w in 0.001 1; do
    for s in ${seeds//,/ }; do
      python3 scripts/compare_results.py "${det}/idle-planetary-w${w}-s${s}.json" \
        "${det}/loaded-planetary-w${w}-s${s}.json" || status=1
    done
  done
  python3 scripts/compare_results.py "${det}/idle-grid" "${det}/loaded-grid" || status=1
  return "${status}"
}

if [[ ${DETERMINISM_ONLY:-0} == 1 ]]; then
  determinism
  exit $?
fi

# One timed `catlas plan` with binary BIN (timed_plan BIN ARGS...): its output
# in ${out}, its wall time and peak memory (MB) in ${wall} and ${peak};
# plan_field NAME prints the value of its line "NAME: value" (nothing for a
# refused round, which prints no figures).
timed_plan() {
  local bin=$1
  shift
  out=$(/usr/bin/time -f 'time: %e %M' "${bin}" plan "$@" 2>&1 || true)
  read -r wall peak < <({ grep -m1 '^time:' <<<"${out}" || true; } |
                          awk '{print $2, int($3 / 1024)}')
}
plan_field() { { grep -m1 "^$1:" <<<"${out}" || true; } | awk '{print $2}'; }

# The scaling table: per N and M one `catlas sweep --max-iterations 0` cell
# (the paper's generator, seed 0) planned once per binary, one thread, the
# default memory limit.
scale_table() {
  local n m entry label bin cell out wall peak
  echo
  echo "== the scaling table: one oracle round of the N x N grid, M robots per class (3 classes), one thread"
  printf '%-5s %-5s %-7s %-7s %-6s %-9s %-6s %-10s %-8s %-8s %-8s\n' \
    N M robots states binary status sat model columns wall_s peak_MB
  [[ -n ${SCALE_TSV:-} ]] && printf 'N\tM\trobots\tstates\tbinary\tstatus\tsat\tmodel\tcolumns\twall_s\tpeak_MB\n' > "${SCALE_TSV}"
  for n in ${SCALE_N:-10 20 40 60 80 100}; do
    for m in $(( n / 2 )) "${n}"; do
      build/catlas sweep --grid "N=${n}" --robots "M=${m}" --seeds 1 \
        --max-iterations 0 -j 1 --quiet -o "${work}/scale-${n}-${m}" > /dev/null 2>&1 || true
      cell="${work}/scale-${n}-${m}/cells/n${n}-m${m}-s0.json"
      for entry in "${binaries[@]}"; do
        label=${entry%%|*}
        bin=${entry#*|}
        timed_plan "${bin}" "${cell}" --stocks truth --alpha 0 \
          --threads 1 --time-limit "${limit}" -o "${work}/plan.json"
        local status model columns
        status=$(plan_field status)
        [[ -z ${status} ]] && status=refused
        columns=$(plan_field variables)
        model=built
        [[ ${columns:-0} == 0 && ${status} != refused ]] && model=none
        [[ ${status} == refused ]] && model=-
        printf '%-5s %-5s %-7s %-7s %-6s %-9s %-6s %-10s %-8s %-8s %-8s\n' \
          "${n}" "${m}" "$(( 3 * m ))" "$(( n * n ))" "${label}" "${status}" \
          "$(plan_field satisfaction)" "${model}" "${columns:--}" "${wall}" "${peak}"
        [[ -n ${SCALE_TSV:-} ]] && printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' \
          "${n}" "${m}" "$(( 3 * m ))" "$(( n * n ))" "${label}" "${status}" \
          "$(plan_field satisfaction)" "${model}" "${columns:--}" "${wall}" "${peak}" >> "${SCALE_TSV}"
      done
      rm -rf "${work}/scale-${n}-${m}"
    done
  done
}

# Section 6: exploration on maps too large for the model (see the header).
explore_scale() {
  echo "== exploration at scale: one round, w = alpha = 1, the start on the graph"
  printf '%-5s %-7s %-6s %-9s %-4s %-9s %-8s %-8s %-12s\n' \
    N states binary status sat exp wall_s peak_MB stopped_by
  for n in ${EXPLORE_N:-60 150 200 300}; do
    python3 - "${n}" "${work}/explore-${n}.json" <<'PY'
import json, sys
n, path = int(sys.argv[1]), sys.argv[2]
k, m = 3 * n, 3
sensor = lambda s: {"radius": 0, "sigma": {"h1": s, "h2": s}}
json.dump({
    "name": f"explore-{n}x{n}",
    "environment": {"grid": {"rows": n, "cols": n, "wait": True, "weight": 1,
                             "labels": {"BottomRight": [[0, n - 1]],
                                        "TopRight": [[n - 1, n - 1]]}}},
    "resources": [{"name": "h1", "divisible": True},
                  {"name": "h2", "divisible": True}],
    "classes": [{"name": c, "capabilities": [c], "capacity": 50,
                 "sensor": sensor(s)} for c, s in (("a", .5), ("b", .8), ("c", .5))],
    "robots": [{"class": "a", "count": m, "start": "r0c0"},
               {"class": "b", "count": m, "start": f"r{n - 1}c0"},
               {"class": "c", "count": m, "start": f"r{n // 2}c0"}],
    "belief": {"prior_mean": 0, "prior_variance": 3.0},
    "truth": {"h1": {f"r{n - 2}c{n // 2}": 19, "r3c5": 19, f"r4c{n - 6}": 7},
              "h2": {f"r{n // 2}c{n - 5}": 9, f"r{n // 2}c4": 18,
                     f"r{n - 5}c{n - 2}": 18}},
    "specification": f"F[0,{k}] T(1, BottomRight, {{(a,{m}),(c,2)}}, {{(h1,30)}}) && "
                     f"F[0,{k}] T(1, TopRight, {{(b,{m}),(c,1)}}, {{(h2,30)}})",
}, open(path, "w"), indent=1)
PY
    for entry in "${binaries[@]}"; do
      label=${entry%%|*}
      bin=${entry#*|}
      timed_plan "${bin}" "${work}/explore-${n}.json" --stocks truth \
        --alpha 1 --exploration-weight 1 --threads 1 --time-limit "${limit}" \
        -o "${work}/plan.json"
      stopped=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["statistics"].get("stopped_by", "-"))' \
                  "${work}/plan.json" 2>/dev/null || echo -)
      printf '%-5s %-7s %-6s %-9s %-4s %-9s %-8s %-8s %-12s\n' "${n}" "$(( n * n ))" "${label}" \
        "$(plan_field status)" "$(plan_field satisfaction)" "$(plan_field exploration)" \
        "${wall}" "${peak}" "${stopped}"
    done
  done
}

if [[ ${EXPLORE_SCALE_ONLY:-0} == 1 ]]; then
  explore_scale
  exit 0
fi

if [[ ${SCALE_ONLY:-0} == 1 ]]; then
  scale_table
  exit 0
fi

if [[ ${SHAPES_ONLY:-0} == 1 ]]; then
  echo "== the shape suite (tests/data/shapes): with the start | CBC alone (--no-heuristic --no-until-cases)"
  shape_suite
  until_rounds
  exit 0
fi

echo "== single rounds, with and without the constructive start"
header
cases=(
  "planetary-oracle|examples/planetary.json --stocks truth --alpha 0"
  "planetary-round0|examples/planetary.json --stocks zero --alpha 1"
  "planetary-truth-alpha0.5|examples/planetary.json --stocks truth --alpha 0.5"
  "grid-8x8-m5-oracle|examples/scalability-8x8-m5.json --stocks truth --alpha 0"
  "grid-8x8-m5-round0|examples/scalability-8x8-m5.json --stocks zero --alpha 1"
)
for entry in "${cases[@]}"; do
  name=${entry%%|*}
  read -r -a args <<<"${entry#*|}"
  for start in heuristic plain; do
    bench_round "${name}" "${start}" "${args[@]}"
  done
done

echo
echo "== a round the stock cannot fully pay (tests/data/relay-round: the case study's"
echo "   round 2, seed 1: 38.46 h2 of the 40 wanted), with and without the start"
header
for start in heuristic plain; do
  bench_round "planetary-short-h2" "${start}" examples/planetary.json \
    --stocks tests/data/relay-round/stocks.json \
    --omega tests/data/relay-round/omega.json --alpha 0.64
done

echo
echo "== the case study's rounds (loop with --time-limit ${limit}, replayed)"
build/catlas run examples/planetary.json --max-iterations 8 --quiet --repair off \
  --time-limit "${limit}" --save-plans "${work}/loop" -o "${work}/result.json"
header
alpha=1
for i in 0 1 2 3 4 5 6 7; do
  [[ -f ${work}/loop/iteration-${i}-stocks.json ]] || break
  bench_round "planetary-round${i}" heuristic examples/planetary.json \
    --stocks "${work}/loop/iteration-${i}-stocks.json" \
    --omega "${work}/loop/iteration-${i}-omega.json" --alpha "${alpha}"
  alpha=$(awk -v a="${alpha}" 'BEGIN { printf "%.10g", a * 0.8 }')
done

echo
echo "== the shape suite (tests/data/shapes): with the start | CBC alone (--no-heuristic --no-until-cases)"
shape_suite

until_rounds

determinism || true

if [[ ${SCALE:-0} == 1 ]]; then
  scale_table
fi

if [[ ${EXPLORE_SCALE:-0} == 1 ]]; then
  explore_scale
fi

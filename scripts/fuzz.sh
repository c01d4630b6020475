#!/usr/bin/env bash
# Runs one libFuzzer target of tests/fuzz for a fixed time:
#   bash scripts/fuzz.sh TARGET SECONDS      (TARGET: formula, scenario,
#                                             lomap, plan, stocks, or all)
# Builds the fuzz build (build-fuzz/: clang, ASan + UBSan, -DCATLAS_FUZZ=ON)
# first if needed, replays the seed corpus tests/fuzz/corpus/TARGET, then
# mutates for SECONDS seconds. New inputs go to build-fuzz/corpus/TARGET
# (kept between runs, never into the repository); a crash, a broken contract
# (abort), a leak, an input slower than 10 s or above 2 GB of memory stops the
# run with a non-zero exit and leaves the input in
# build-fuzz/artifacts/TARGET/ (replay it: build-fuzz/fuzz_TARGET FILE).
# SECONDS = 0 only replays the corpora (the seeds and build-fuzz/corpus).
# FUZZ_SEED sets libFuzzer's random seed (default 0: a new one each run;
# scripts/test.sh uses 1). JOBS (default 2) sets the build parallelism.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
targets=(formula scenario lomap plan stocks)
if (($# != 2)) || ! [[ $2 =~ ^[0-9]+$ ]]; then
  echo "usage: bash scripts/fuzz.sh TARGET SECONDS  (TARGET: ${targets[*]} or all)" >&2
  exit 2
fi
if [[ $1 == all ]]; then
  selected=("${targets[@]}")
elif [[ " ${targets[*]} " == *" $1 "* ]]; then
  selected=("$1")
else
  echo "fuzz: unknown target '$1' (expected one of: ${targets[*]} all)" >&2
  exit 2
fi
seconds=$2

if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: clang++ not found (bash scripts/setup.sh installs it)" >&2
  exit 1
fi
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
if [[ ! -f build-fuzz/CMakeCache.txt ]]; then
  cmake -S . -B build-fuzz -DCATLAS_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1" \
    -DCATLAS_WERROR=ON "${launcher[@]}" >/dev/null
fi
cmake --build build-fuzz -j"${JOBS:-2}" >/dev/null

# Longest input tried: YAML is slow to parse, so LOMAP inputs stay short.
max_len_of() {
  case $1 in
    lomap) echo 8192 ;;
    *) echo 65536 ;;
  esac
}

dict_of() {
  case $1 in
    formula) echo tests/fuzz/formula.dict ;;
    lomap) echo tests/fuzz/yaml.dict ;;
    *) echo tests/fuzz/json.dict ;;
  esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "${selected[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/artifacts/$t"
  log="build-fuzz/fuzz-$t.log"
  status=0
  if ((seconds > 0)); then
    echo "fuzz: $t for ${seconds}s (seeds tests/fuzz/corpus/$t)"
    run=(-max_total_time="$seconds")
  else
    echo "fuzz: $t: replaying the corpus"
    run=(-runs=0)
  fi
  "build-fuzz/fuzz_$t" "${run[@]}" -seed="${FUZZ_SEED:-0}" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$(max_len_of "$t")" -print_final_stats=1 \
    -dict="$(dict_of "$t")" -artifact_prefix="build-fuzz/artifacts/$t/" \
    "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" >"$log" 2>&1 || status=$?
  # The last status line: executions, coverage, corpus.
  grep -E '^#[0-9]+[[:space:]]+(DONE|INITED)' "$log" | tail -1 || true
  if ((status != 0)); then
    echo "fuzz: $t FAILED (exit $status); log $log, input in build-fuzz/artifacts/$t/:" >&2
    grep -E 'ERROR|contract|SUMMARY|Test unit written' "$log" | head -20 >&2 || true
    exit 1
  fi
done

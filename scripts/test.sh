#!/usr/bin/env bash
# Builds and tests catlas: the clang-format check, a Release build (build/)
# and an ASan+UBSan build (build-asan/), both with warnings as errors, each
# followed by its ctest run (unit tests, CLI golden tests, format check, and
# in build/ the install test, the cluster test (scripts/slurm/ on a one-node
# Slurm it starts, tests/cluster/), the Python suite and the tests labelled
# slow or heavy, which the sanitizer run leaves out: ctest -LE "slow|heavy"),
# then the fuzz build (build-fuzz/, clang, ASan+UBSan) replaying the seed
# corpora of tests/fuzz and running each fuzz target FUZZ_SECONDS (default
# 30) seconds. Exits non-zero on the first failure.
# Run `bash scripts/setup.sh` first (the README's test command does).
# JOBS (default 2) sets the build and ctest parallelism; KEEP_GOING=1 runs
# the later stages after a failed one (the exit status is still non-zero).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
jobs=${JOBS:-2}
timings=()
failed=()

summary() {
  printf '  %s\n' "${timings[@]}"
  printf '  %-24s %5ds\n' "total" $(($(date +%s) - total_start))
}

stage() {  # stage NAME COMMAND...: runs the command, records its wall time
  local name=$1 start status=0
  shift
  echo "==> ${name}"
  start=$(date +%s)
  "$@" || status=$?
  timings+=("$(printf '%-24s %5ds' "${name}" $(($(date +%s) - start)))")
  if ((status != 0)); then
    echo "==> FAILED: ${name} (exit ${status})" >&2
    failed+=("${name}")
    if [[ ${KEEP_GOING:-0} != 1 ]]; then
      echo "==> wall times:" >&2
      summary >&2
      exit 1
    fi
  fi
}

run_ctest() {  # run_ctest BUILD_DIR [CTEST ARGS...]
  local dir=$1
  shift
  ctest --test-dir "${dir}" --output-on-failure -j"${jobs}" --timeout 900 "$@"
}

total_start=$(date +%s)
stage "format check" bash scripts/check-format.sh

stage "release configure" cmake -S . -B build -DCMAKE_BUILD_TYPE=Release \
  -DCATLAS_WERROR=ON -DCATLAS_SANITIZE=OFF -DCATLAS_BUILD_TESTS=ON \
  -DCATLAS_PYTHON=ON
stage "release build" cmake --build build -j"${jobs}"
stage "release ctest" run_ctest build

# The sanitizer build leaves out the Python module (its pybind11 files are
# the slowest to compile; SANITIZE_PYTHON=1 builds it and runs the pytest
# suite with the sanitizer runtime preloaded) and the tests labelled slow or
# heavy (long end-to-end checks of results whose code paths the unit, CLI
# and fuzz tests run under the sanitizers too).
sanitize_python=OFF
[[ ${SANITIZE_PYTHON:-0} == 1 ]] && sanitize_python=ON
stage "asan configure" cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DCATLAS_WERROR=ON -DCATLAS_SANITIZE=ON -DCATLAS_BUILD_TESTS=ON \
  -DCATLAS_PYTHON="${sanitize_python}"
stage "asan build" cmake --build build-asan -j"${jobs}"
stage "asan ctest" run_ctest build-asan -LE "slow|heavy"

stage "fuzz build, replay, run" env FUZZ_SEED="${FUZZ_SEED:-1}" \
  bash scripts/fuzz.sh all "${FUZZ_SECONDS:-30}"

if ((${#failed[@]})); then
  echo "==> FAILED: ${failed[*]}; wall times:" >&2
  summary >&2
  exit 1
fi
echo "==> all passed; wall times:"
summary

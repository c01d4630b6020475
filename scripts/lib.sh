# Shared by the run-*.sh scripts (sourced, not run): installs the
# dependencies and builds the catlas binary (Release, build/).

quietly() {  # runs a command, showing its output only if it fails
  local log
  log=$(mktemp)
  if ! "$@" >"${log}" 2>&1; then
    cat "${log}" >&2
    rm -f "${log}"
    echo "$(basename "$0"): failed: $*" >&2
    exit 1
  fi
  rm -f "${log}"
}

build_catlas() {
  bash scripts/setup.sh
  echo "$(basename "$0"): building catlas (build/)"
  quietly cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCATLAS_WERROR=ON \
    -DCATLAS_SANITIZE=OFF
  quietly cmake --build build --target catlas_cli -j"${JOBS:-2}"
}

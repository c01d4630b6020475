#!/usr/bin/env bash
# Installs every Debian package catlas needs to build, test and run.
# Idempotent: does nothing (and prints nothing) when all packages are present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  coinor-libcbc-dev coinor-cbc
  libeigen3-dev nlohmann-json3-dev catch2 libcli11-dev libyaml-cpp-dev
  clang-format time
  # the cluster test (tests/cluster/): a one-node Slurm for scripts/slurm/
  slurmctld slurmd slurm-client munge
  # The Python module (python/, docs/python.md), its tests and examples.
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  # pip install . of the Python package offline (pyproject.toml, setup.py:
  # setuptools builds the extension with CMake), in a venv (tests/python/
  # test_pip_install.py), its stubs checked with mypy --strict, and what
  # RunResult.to_dataframe() and run(progress=...) work with
  python3-venv python3-setuptools python3-wheel python3-pip mypy python3-pandas
  python3-tqdm
  # the schema test (tests/schema/): `catlas schema` against the reader
  python3-jsonschema
  # the viewer's browser tests (tests/python/test_viewer.py): headless
  # Chromium driven by Selenium
  chromium chromium-driver python3-selenium
  # the fuzz targets (tests/fuzz/): clang with libFuzzer
  clang libfuzzer-14-dev libclang-rt-14-dev
)
# `setup.sh --docs` also installs what scripts/render-docs.sh needs to turn
# the SVG pictures into the PNG files under docs/img (not needed to build,
# test or run catlas).
if [[ ${1:-} == --docs ]]; then
  packages+=(librsvg2-bin)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

#!/usr/bin/env bash
# Checks that ctest runs every Catch2 test case of the test binary: a test
# name CMake cannot hold in a list (a ";", an unbalanced "[" or "]") makes
# catch_discover_tests split it or drop every case after it, without an
# error. Compares the binary's own list (the cases ctest registers one by one:
# all but the [case-study] and [time-limit] tags) with the unit-labelled
# entries ctest knows. Usage: check-test-discovery.sh BUILD_DIR TEST_BINARY
set -euo pipefail
build=$1
binary=$2
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT
"${binary}" --list-test-names-only "~[case-study]~[time-limit]" |
  sed 's/^ *//' | grep -v '^$' | sort > "${work}/binary" || true
ctest --test-dir "${build}" -N -L '^unit$' | sed -n 's/^ *Test *#[0-9]*: //p' |
  grep -vxF -e loop.case-study -e solver.time-limit | sort > "${work}/ctest" || true
if ! cmp -s "${work}/binary" "${work}/ctest"; then
  echo "test discovery: the test binary's cases and ctest's entries differ" \
    "(< binary only, > ctest only):" >&2
  diff "${work}/binary" "${work}/ctest" | grep '^[<>]' >&2 || true
  echo "a name with \";\" or an unbalanced \"[\" or \"]\" breaks CMake's lists" >&2
  exit 1
fi
echo "test discovery: $(wc -l < "${work}/binary") test cases, each a ctest entry"

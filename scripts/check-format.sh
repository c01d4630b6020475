#!/usr/bin/env bash
# Checks that the C++ sources under include/ src/ apps/ tests/ python/ are
# formatted with clang-format (.clang-format at the repo root). Exits 0 when clean,
# 1 listing the offending files, 77 (skipped) when clang-format is missing.
# `bash scripts/check-format.sh --fix` reformats them in place instead.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if ! command -v clang-format >/dev/null 2>&1; then
  echo "format: SKIPPED: clang-format not found (bash scripts/setup.sh installs it)"
  exit 77
fi
mapfile -t files < <(find include src apps tests python -type f \
  \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | LC_ALL=C sort)
if ((${#files[@]} == 0)); then
  echo "format: no sources found"
  exit 1
fi
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
  exit 0
fi
# One clang-format run over all files; it names each unformatted file in a
# "file:line:col: error: code should be clang-formatted" line.
if ! out=$(clang-format --dry-run --Werror "${files[@]}" 2>&1); then
  echo "format: these files are not clang-formatted ($(clang-format --version)):"
  names=$(grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<<"${out}" | cut -d: -f1 | sort -u || true)
  if [[ -n ${names} ]]; then sed 's/^/  /' <<<"${names}"; else echo "${out}"; fi
  echo "format: fix with: clang-format -i FILES  (or bash scripts/check-format.sh --fix)"
  exit 1
fi
echo "format: ${#files[@]} files clean"

#!/usr/bin/env bash
# Checks the layering of docs/architecture.md on every #include "..." line of
# include/, src/, apps/, tests/ and python/src/: a file may include headers of
# its own stage and of the stages below it, never of a stage above. Exits 0
# when the layering holds, 1 listing each offending line (file:line: A
# includes B).
#
# A file's stage: include/catlas/NAME.hpp by the table below; src/STAGE/...
# by its folder; apps/ and tests/ sit above every stage (a stage's tests may
# use a higher stage to check it, e.g. the planner's plans executed by the
# simulator). python/src/ (the bindings) sits above every stage too, but
# includes public headers (catlas/NAME.hpp) and its own files only, never a
# private header of src/: the module is a user of the installed API.
#
# It also checks the private namespace: every header under src/ declares its
# contents in namespace catlas::detail (or a namespace nested in it, e.g.
# catlas::detail::check); outside any namespace it holds only comments and
# preprocessor lines, and the only other namespace it may open at file level
# is std (specialisations of std templates). A bare `namespace catlas {` (or
# catlas::OTHER) in a private header is an error, and so is a header without
# a `namespace catlas::detail` block.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# The stages, lowest first. A stage may include the ones listed after it.
declare -A allowed=(
  [io]=""
  [spec]="io"
  [world]="io spec"
  [milp]="io"
  [plan]="io spec world"
  [check]="io spec world plan"
  [planner]="io spec world plan check milp"
  [loop]="io spec world plan check milp planner"
  [report]="io spec world plan check milp planner loop"
  [sweep]="io spec world plan check milp planner loop report"
  [apps]="io spec world plan check milp planner loop report sweep"
  [tests]="io spec world plan check milp planner loop report sweep"
  [python]="io spec world plan check milp planner loop report sweep"
)
# The stage of each public header.
declare -A public=(
  [error]=io [io]=io [limits]=io [settings]=io [tolerance]=io
  [formula]=spec
  [environment]=world [lomap]=world [scenario]=world [stocks]=world
  [milp]=milp [solver]=milp
  [plan]=plan
  [monitor]=check
  [planner]=planner
  [belief]=loop [execution]=loop [loop]=loop [travel]=loop
  [render]=report
  [sweep]=sweep
)

stage_of_file() {  # prints the stage of a source file, or nothing
  local f=$1 name
  case ${f} in
    include/catlas/*.hpp)
      name=$(basename "${f}" .hpp)
      echo "${public[${name}]:-unknown:${f}}" ;;
    src/*/*) cut -d/ -f2 <<<"${f}" ;;
    tests/*) echo tests ;;
    apps/*) echo apps ;;
    python/src/*) echo python ;;
  esac
}

stage_of_include() {  # prints the stage of an included header
  local h=$1 name
  case ${h} in
    catlas/*.hpp)
      name=$(basename "${h}" .hpp)
      echo "${public[${name}]:-unknown:${h}}" ;;
    */*) cut -d/ -f1 <<<"${h}" ;;
    *) echo local ;;  # same folder (e.g. tests' temp_dir.hpp)
  esac
}

status=0
checked=0
while IFS= read -r file; do
  from=$(stage_of_file "${file}")
  [[ -z ${from} ]] && continue
  case ${file} in tests/cli/* | tests/install/* | tests/fuzz/*) continue ;; esac
  if [[ ${from} == unknown:* ]]; then
    echo "architecture: ${file}: public header without a stage (add it to scripts/check-architecture.sh)"
    status=1
    continue
  fi
  if [[ -z ${allowed[${from}]+x} ]]; then
    echo "architecture: ${file}: folder '${from}' is not a stage of docs/architecture.md"
    status=1
    continue
  fi
  while IFS=: read -r line header; do
    to=$(stage_of_include "${header}")
    [[ ${to} == local || ${to} == "${from}" ]] && continue
    checked=$((checked + 1))
    if [[ ${from} == python && ${header} != catlas/* ]]; then
      echo "architecture: ${file}:${line}: the bindings include ${header}, a private header (python/src includes public headers only)"
      status=1
    elif [[ ${to} == unknown:* ]]; then
      echo "architecture: ${file}:${line}: includes ${header}, a header without a stage"
      status=1
    elif [[ " ${allowed[${from}]} " != *" ${to} "* ]]; then
      echo "architecture: ${file}:${line}: ${from} includes ${header} (${to}), a higher stage"
      status=1
    fi
  done < <(grep -n '^#include "' "${file}" | sed -E 's/^([0-9]+):#include "([^"]+)".*/\1:\2/')
done < <(find include src apps tests python/src -type f \( -name '*.cpp' -o -name '*.hpp' \) | LC_ALL=C sort)

if ((status == 0)); then
  echo "architecture: ${checked} cross-stage includes, all downward"
fi

# The private namespace: each src/**/*.hpp in catlas::detail. The awk follows
# the namespaces a header opens and closes (clang-format writes the closing
# `}  // namespace NAME` comment) and reports any declaration at file level
# and any file-level namespace other than catlas::detail[::...] and std.
namespace_status=0
headers=0
while IFS= read -r header; do
  headers=$((headers + 1))
  if ! awk -v file="${header}" '
    function fail(msg) { print "architecture: " file ":" FNR ": " msg; bad = 1 }
    /^[[:space:]]*(\/\/|#|$)/ && depth == 0 { next }
    /^[[:space:]]*namespace[^;]*\{[[:space:]]*\}/ {  # namespace X {}: opens nothing
      if (depth == 0) fail("declares outside namespace catlas::detail: " $0)
      next
    }
    /^[[:space:]]*namespace[^;]*\{/ {
      name = $0
      sub(/^[[:space:]]*namespace[[:space:]]*/, "", name)
      sub(/[[:space:]]*\{.*$/, "", name)
      if (depth == 0) {
        if (name ~ /^catlas::detail(::[A-Za-z_][A-Za-z_0-9]*)*$/) detail = 1
        else if (name != "std")
          fail("namespace " (name == "" ? "{ (anonymous)" : name) \
               " at file level; private headers declare in catlas::detail")
      }
      depth++
      next
    }
    /^[[:space:]]*\}[[:space:]]*\/\/ namespace/ { depth--; next }
    depth == 0 { fail("declares outside namespace catlas::detail: " $0) }
    END {
      if (!detail) { print "architecture: " file ": no namespace catlas::detail block"; bad = 1 }
      exit bad
    }' "${header}"; then
    namespace_status=1
  fi
done < <(find src -type f -name '*.hpp' | LC_ALL=C sort)
if ((namespace_status == 0)); then
  echo "architecture: ${headers} private headers, all in namespace catlas::detail"
else
  status=1
fi

# The project stands alone: no file refers to the reference material it was
# first described in, which a clone does not have.
outside='\.\./shared|cbc-notes\.md|code-review\.md'
if grep -rnE "${outside}" include src apps tests docs examples python cmake \
    README.md CMakeLists.txt scripts --exclude=check-architecture.sh; then
  echo "architecture: the lines above refer to files outside the repository"
  status=1
fi
exit "${status}"

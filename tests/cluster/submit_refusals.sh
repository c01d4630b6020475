#!/usr/bin/env bash
# scripts/slurm/submit.sh refuses bad arguments itself, before anything is
# queued, without a cluster: sbatch here is a stand-in that only notes that
# it was called. Each case must exit 2 with its message, sbatch not called
# and DIR not created. Before, --restart=1 and --wait=1 slipped past the
# refusals (to catlas sweep in every task), a % in DIR was expanded by
# Slurm in the --output file names, and --cpus-per-task 2000 or --shards
# 99999999 were queued and failed in every task (catlas takes -j up to 1024
# and --shard N up to 10^6).
# Usage: bash tests/cluster/submit_refusals.sh CATLAS_BINARY
set -u
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
[[ -x $1 ]] || { echo "usage: submit_refusals.sh CATLAS_BINARY" >&2; exit 1; }
CATLAS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
export CATLAS
work=$(mktemp -d)
trap 'rm -rf "${work}"' EXIT
mkdir "${work}/bin"
cat >"${work}/bin/sbatch" <<STUB
#!/usr/bin/env bash
echo "\$*" >>"${work}/sbatch-called"
exit 1
STUB
chmod +x "${work}/bin/sbatch"
export PATH="${work}/bin:${PATH}"
cd "${work}" || exit 1
failed=0
refused() {  # MESSAGE ARGS...: submit.sh ARGS must exit 2 saying MESSAGE
  local message=$1
  shift
  local out rc
  rm -rf "${work}/sbatch-called" "${work}/out"*
  out=$(bash "${src}/scripts/slurm/submit.sh" "$@" 2>&1)
  rc=$?
  if [[ ${rc} -ne 2 || ${out} != *"${message}"* ]]; then
    printf 'FAIL: submit.sh %s -> exit %d, expected 2 and "%s":\n%s\n' \
      "$*" "${rc}" "${message}" "${out}"
    failed=1
  fi
  if [[ -e ${work}/sbatch-called ]]; then
    echo "FAIL: submit.sh $* called sbatch $(cat "${work}/sbatch-called")"
    failed=1
  fi
  if compgen -G "${work}/out*" >/dev/null; then
    echo "FAIL: submit.sh $* created $(compgen -G "${work}/out*")"
    failed=1
  fi
}
cells=(--grid N=2 --robots M=1)
refused "--restart" "${cells[@]}" --restart -o out
refused "--restart" "${cells[@]}" --restart=1 -o out
refused "--restart" "${cells[@]}" --restart=true -o out
refused "--wait takes no value" "${cells[@]}" --wait=1 -o out
refused "set per array task" "${cells[@]}" --shard=1/2 -o out
refused "set per array task" "${cells[@]}" -j4 -o out
refused "Slurm would expand" "${cells[@]}" -o out%j
refused "Slurm would expand" "${cells[@]}" -o "out/100%"
refused "--cpus-per-task: expected a whole number in 1..1024" "${cells[@]}" \
  --cpus-per-task 2000 -o out
refused "--cpus-per-task: expected a whole number in 1..1024" "${cells[@]}" \
  --cpus-per-task=99999999999999999999 -o out
refused "--cpus-per-task: expected a whole number in 1..1024" "${cells[@]}" \
  --cpus-per-task 0 -o out
refused "--shards: expected a whole number in 1..1000000" "${cells[@]}" \
  --shards 99999999 -o out
refused "--shards: expected a whole number in 1..1000000" "${cells[@]}" \
  --shards=08 -o out
refused "-o DIR" "${cells[@]}" -o ""
refused "-o DIR" "${cells[@]}"
# A working directory with a % in it: DIR is made absolute.
mkdir "${work}/100%"
(cd "${work}/100%" && refused "Slurm would expand" "${cells[@]}" -o out)
# Good arguments reach sbatch (which fails here: exit 1, DIR made).
rm -f "${work}/sbatch-called"
bash "${src}/scripts/slurm/submit.sh" "${cells[@]}" --shards 2 \
  --cpus-per-task 1024 -o out >/dev/null 2>&1
if [[ ! -e ${work}/sbatch-called ]]; then
  echo "FAIL: good arguments did not reach sbatch"
  failed=1
fi
((failed == 0)) && echo "submit.sh: every bad argument refused before sbatch"
exit "${failed}"

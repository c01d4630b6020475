#!/usr/bin/env bash
# Joins the N shard folders of a sweep that scripts/slurm/sweep.sbatch wrote
# (DIR/shards/1 .. DIR/shards/N) into DIR: DIR/results.jsonl (one line per
# cell), DIR/summary.csv, DIR/summary.svg, DIR/merge.json
# (docs/sweep.md, "On a Slurm cluster"). scripts/slurm/submit.sh submits it
# with --dependency=afterok on the array job; by hand, on any machine:
#
#   catlas sweep merge DIR/shards/1 ... DIR/shards/N -o DIR
#
# Every shard folder is named, so a missing one is an error, not a smaller
# summary. The catlas binary is $CATLAS, else `catlas` from PATH.
#SBATCH --job-name=catlas-merge
set -uo pipefail

if (($# != 2)) || ! [[ $2 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: sbatch scripts/slurm/merge.sbatch DIR N" >&2
  exit 2
fi
dir=$1
shards=()
for ((i = 1; i <= $2; ++i)); do shards+=("${dir}/shards/${i}"); done
exec "${CATLAS:-catlas}" sweep merge "${shards[@]}" -o "${dir}"

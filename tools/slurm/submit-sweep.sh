#!/usr/bin/env bash
# Submits a vehsim sweep to Slurm: a job array of SHARDS tasks (sweep.sbatch, one shard each) and
# a merge job that runs after all of them succeed (merge.sbatch). Prints the two job ids.
#
#   tools/slurm/submit-sweep.sh SPEC OUT_DIR SHARDS [sbatch options for the array...]
#   e.g. tools/slurm/submit-sweep.sh sweep.json /scratch/me/run1 200 --cpus-per-task=4 --time=1:00:00
#
# VEHSIM (default: vehsim on PATH) is passed on to the jobs.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 SPEC OUT_DIR SHARDS [sbatch options...]" >&2
  exit 2
fi
spec=$(realpath "$1")
out=$(realpath -m "$2")
shards=$3
shift 3
case "$shards" in '' | *[!0-9]* | 0) echo "$0: SHARDS must be a whole number >= 1, got '$shards'" >&2; exit 2 ;; esac
[ -f "$spec" ] || { echo "$0: $spec: no such spec" >&2; exit 2; }
here=$(dirname "$(realpath "$0")")
mkdir -p "$out"
env=(--export="ALL,SPEC=$spec,OUT_DIR=$out,SHARDS=$shards,VEHSIM=${VEHSIM:-vehsim}")
array=$(sbatch --parsable --array="1-$shards" --chdir="$out" "${env[@]}" "$@" "$here/sweep.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --chdir="$out" "${env[@]}" "$here/merge.sbatch")
echo "array $array merge ${merge%%;*}"

#!/usr/bin/env bash
# Merges the shards of a sweep (sweep.sbatch) into $OUT_DIR/sweep.sqlite, with OMPL benchmark logs
# in $OUT_DIR/ompl; submitted with --dependency=afterok on the array, so it runs once every shard
# has finished.
#SBATCH --job-name=vehsim-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=vehsim-merge-%j.out
set -euo pipefail
: "${OUT_DIR:?set OUT_DIR}" "${SHARDS:?set SHARDS to the array size}"
shards=()
for k in $(seq 1 "$SHARDS"); do
  f="$OUT_DIR/results-$k.jsonl"
  [ -f "$f" ] || { echo "vehsim-merge: $f: missing (shard $k of $SHARDS did not finish)" >&2; exit 2; }
  shards+=("$f")
done
exec "${VEHSIM:-vehsim}" db merge "${shards[@]}" --db "$OUT_DIR/sweep.sqlite" --ompl-logs "$OUT_DIR/ompl"

#!/usr/bin/env bash
# One shard of a vehsim sweep per task of a Slurm job array: task K of an array 1-N races shard
# K/N into $OUT_DIR/results-K.jsonl. A task that is killed and run again resumes its shard.
#
#   sbatch --array=1-N --export=ALL,SPEC=/abs/spec.json,OUT_DIR=/abs/results,SHARDS=N sweep.sbatch
#
# submit-sweep.sh submits it with the merge job after it. VEHSIM names the vehsim binary
# (default: vehsim on PATH); the task races on its --cpus-per-task cores.
#SBATCH --job-name=vehsim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=vehsim-sweep-%A_%a.out
set -euo pipefail
: "${SPEC:?set SPEC to the sweep spec}" "${OUT_DIR:?set OUT_DIR}" "${SHARDS:?set SHARDS to the array size}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-$SHARDS}"
exec "${VEHSIM:-vehsim}" sweep "$SPEC" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$OUT_DIR/results-$SLURM_ARRAY_TASK_ID.jsonl"

#!/usr/bin/env bash
# The sweep of README "Sweeps → At scale": the course terrains and 320 MovingAI queries
# (bench/sweeps/course_and_corpus.json, the corpus beside the repository in ../shared) × drone and
# car × seeds 1-4, raced whole and as four shards (--jobs 2 each), both merged, compared
# and reported, with the times, memory and sizes the README gives.
#   bash bench/sweep.sh [OUT_DIR]   (default build/sweep; about 12 minutes on 2 cores; SPEC and
#   VEHSIM override the spec and the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
vehsim=${VEHSIM:-build/bin/vehsim}
spec=${SPEC:-bench/sweeps/course_and_corpus.json}
out=${1:-build/sweep}
[ -x "$vehsim" ] || { echo "bench/sweep.sh: build first (cmake --workflow --preset release)" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out"
t() { /usr/bin/time -f "$1: %e s, %M KB" "${@:2}"; }
t "whole sweep" "$vehsim" sweep "$spec" --jobs 2 --out "$out/whole.jsonl"
for k in 1 2 3 4; do t "shard $k/4" "$vehsim" sweep "$spec" --jobs 2 --shard "$k/4" --out "$out/results-$k.jsonl"; done
t "merge whole" "$vehsim" db merge "$out/whole.jsonl" --db "$out/whole.sqlite"
t "merge shards" "$vehsim" db merge "$out"/results-{1,2,3,4}.jsonl --db "$out/sharded.sqlite" --ompl-logs "$out/ompl"
t "merge shards again" "$vehsim" db merge "$out"/results-{1,2,3,4}.jsonl --db "$out/sharded.sqlite"
t "report" "$vehsim" db report "$out/sharded.sqlite" --png-dir "$out/report" >/dev/null
python3 - "$out/whole.sqlite" "$out/sharded.sqlite" <<'PY'
import sqlite3, sys
cols = ("git_commit, world, vehicle, racer, seed, options, finished, refused, race_time_s, collisions, "
        "path_length_m, trajectory_hash, sweep_run")
whole, sharded = (sqlite3.connect(db).execute(f"SELECT {cols} FROM runs ORDER BY sweep_run").fetchall()
                  for db in sys.argv[1:])
print(f"sharded against whole: {len(sharded)} and {len(whole)} rows, {'identical' if whole == sharded else 'DIFFERENT'}")
for row in sqlite3.connect(sys.argv[1]).execute(
        "SELECT vehicle, count(*), sum(finished), sum(refused IS NOT NULL), sum(coalesce(collisions, 0)) "
        "FROM runs GROUP BY vehicle"):
    print("%s: %d runs, %d finished, %d refused, %d collisions" % row)
sys.exit(0 if whole == sharded else 1)
PY
ls -l "$out"/*.jsonl "$out"/*.sqlite
echo "report: $out/report"

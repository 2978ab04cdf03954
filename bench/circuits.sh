#!/usr/bin/env bash
# Circuits raced for laps, and reference laps on them. For each track file of TRACKS_DIR (the
# shipped worlds/circuits by default, or the TUM database's tracks/): the race line beside it
# (NAME_raceline.csv, or NAME.csv in RACELINES_DIR: the database's racelines/) and the centre
# line timed by the QSS flying lap of the course car's measured limits, beside the car racer's own
# line timed the same way and its flying lap raced in Bullet (vehsim_track_reference); then both
# racers' 2-lap races. Writes bench/CIRCUITS.md.
#   bash bench/circuits.sh [TRACKS_DIR [RACELINES_DIR]]
set -euo pipefail
cd "$(dirname "$0")/.."
tracks=${1:-worlds/circuits}
lines=${2:-$tracks}
cmake --preset release >/dev/null
cmake --build --preset release --target vehsim vehsim_track_reference >/dev/null
out=bench/CIRCUITS.md
files=$(ls "$tracks"/*.csv | grep -v '_raceline\.csv$')
raceline() {
  local name=$1
  for f in "$lines/${name}_raceline.csv" "$lines/$name.csv"; do
    if [ -f "$f" ] && [ "$f" != "$tracks/$name.csv" ]; then echo "$f"; return; fi
  done
}
{
  echo "# Circuits: reference laps and races"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(. /etc/os-release && echo "$PRETTY_NAME"), $(g++ --version | head -1)."
  echo "Date: $(date -u +%Y-%m-%d). Command: \`bash bench/circuits.sh $*\` ($(echo "$files" | wc -l) tracks of \`$tracks\`)."
  echo
  echo "## Reference laps"
  echo
  echo "Each line closed, resampled every 0.5 m and timed by the quasi-steady-state flying lap"
  echo "(vehsim/planners/qss.hpp) of the course car's limits measured in Bullet (drive, braking and"
  echo "lateral acceleration by speed; its top speed). The reference line is the TUM database's"
  echo "minimum-curvature race line; the vehsim car line is the car racer's own (its minimum-curvature"
  echo "line 1 m inside its sides). The flying lap is the second of two laps the car racer races on"
  echo "the track in Bullet; the last column is its ratio to the reference line's QSS lap."
  echo
  first=1
  for f in $files; do
    name=$(basename "$f" .csv)
    table=$(build/bin/vehsim_track_reference "$f" $(raceline "$name"))
    if [ $first = 1 ]; then echo "$table"; first=0; else echo "$table" | tail -n +3; fi
  done
  echo
  echo "## Races of 2 laps"
  echo
  echo "\`vehsim run --world TRACK.csv --laps 2 --json\` for each racer: the race's time, its best lap"
  echo "(the second, flying), its planning time (one thread of the machine above, the plan's Bullet"
  echo "verification included), its collisions, and its certified lower bound (docs/circuits.md)."
  echo
  echo "| track | drone s | drone best lap s | drone plan ms | drone hits | drone bound s | car s | car best lap s | car plan ms | car hits | car bound s |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  for f in $files; do
    row="| $(basename "$f" .csv)"
    for racer in drone car; do
      json=$(build/bin/vehsim run --world "$f" --racer "$racer" --laps 2 --set planner_threads=1 --json)
      row="$row $(python3 -c '
import json, sys
r = json.loads(sys.argv[1]); best = r.get("best_lap_s")
cells = ["%.2f" % r["race_time_s"] if r["finished"] else "DNF", "%.2f" % best if best else "-",
         "%.0f" % (1000 * r["planning_time_s"]), str(r["collisions"])]
cells.append("%.2f" % r["lower_bound_s"] if r["lower_bound_s"] else "-")
print("| " + " | ".join(cells))' "$json" "$racer")"
    done
    echo "$row |"
  done
} > "$out"
echo "wrote $out"

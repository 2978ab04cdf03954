#!/usr/bin/env bash
# Reference laps on the shipped circuits (worlds/circuits): the TUM database's race line and the
# centre line, each timed by the QSS flying lap of the course car's measured limits. Writes
# bench/CIRCUITS.md.
#   bash bench/circuits.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release --target vehsim_track_reference >/dev/null
out=bench/CIRCUITS.md
{
  echo "# Reference laps on the shipped circuits"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(. /etc/os-release && echo "$PRETTY_NAME"), $(g++ --version | head -1)."
  echo "Date: $(date -u +%Y-%m-%d). Command: \`bash bench/circuits.sh\`."
  echo
  echo "Each line closed, resampled every 0.5 m and timed by the quasi-steady-state flying lap"
  echo "(vehsim/planners/qss.hpp) of the course car's limits measured in Bullet (drive, braking and"
  echo "lateral acceleration by speed; its top speed). *raceline* is the database's minimum-curvature"
  echo "race line; the centre line is the track file's own."
  echo
  first=1
  for track in Monza Suzuka Norisring; do
    table=$(build/bin/vehsim_track_reference "worlds/circuits/$track.csv" "worlds/circuits/${track}_raceline.csv")
    if [ $first = 1 ]; then echo "$table"; first=0; else echo "$table" | tail -n +3; fi
  done
} > "$out"
echo "wrote $out"

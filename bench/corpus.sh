#!/usr/bin/env bash
# Drone path quality and car races over the MovingAI corpus (../shared/corpus/movingai):
# writes bench/CORPUS.md.
#   bash bench/corpus.sh [--per-map N] [--car-per-map N] [--seed S]   (default 40 and 10 queries per map, seed 1)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release --target vehsim_corpus_paths >/dev/null
out=bench/CORPUS.md
table=$(build/bin/vehsim_corpus_paths --per-map 40 --car-per-map 10 "$@")
{
  echo "# Planning over the MovingAI corpus: drone paths, car races"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(. /etc/os-release && echo "$PRETTY_NAME"), $(g++ --version | head -1)."
  echo "Date: $(date -u +%Y-%m-%d). Command: \`bash bench/corpus.sh${*:+ $*}\`."
  echo
  echo "Scenario lines with an optimal octile length of 10-110 cells, sampled per map with a fixed"
  echo "seed; 8 m cells, 4 m goal tolerance, the drone's sphere (2.7 m). *path* is the drone's planned"
  echo "path (RRT*, seed 1) to the goal region; *reference* a Theta* path on a 1 m raster of the"
  echo "sphere's free space, every piece checked exactly (collision-free, so it can only overestimate"
  echo "the shortest). *path search ms* is the search that gives *path* (raster guide and RRT*), on"
  echo "one core; *whole plan ms* the whole drone plan before the release (the search, then the racing"
  echo "line: smoothing, reshaping for time, timing and its verifying rollouts, then the minimum-time"
  echo "flight). Each query's plan is made three times, the same bit for bit, and timed by the fastest."
  echo "The car then races the first 10 of each map's queries whole (plan, verifying drives, Bullet):"
  echo "finished (collisions counted), or refused with a one-line reason (printed on stderr)."
  echo
  echo "$table"
} > "$out"
echo "wrote $out"

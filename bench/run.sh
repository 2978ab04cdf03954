#!/usr/bin/env bash
# Runs every benchmark on a Release build and writes bench/RESULTS.md (Markdown).
#   bash bench/run.sh            (after the README's first command has built build/)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release >/dev/null
out=bench/RESULTS.md
{
  echo "# vehsim benchmarks"
  echo
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(. /etc/os-release && echo "$PRETTY_NAME"), $(g++ --version | head -1)."
  echo "Date: $(date -u +%Y-%m-%d)."
  echo
  if [ -x build/bin/vehsim_bench_ompl ]; then
    echo "## RRT* against OMPL (median of 3 seeds)"
    echo
    build/bin/vehsim_bench_ompl
    echo
  fi
  echo "## Car: distance-only lower bound (a straight full-throttle run in Bullet)"
  echo
  build/bin/vehsim_car_bound
  echo
  if [ -x build/bin/vehsim_car_reference ]; then
    echo "## Car: its own references (limits measured in Bullet; quasi-steady-state laps of them along its racing line and along the minimum-time path of its route)"
    echo
    build/bin/vehsim_car_reference | sed 's/^## /### /'
    echo
  fi
  echo "## Google Benchmark"
  echo
  echo '```'
  build/bin/vehsim_bench --benchmark_format=console 2>/dev/null | grep -E '^(BM_|Benchmark|-)'
  echo '```'
} > "$out"
echo "wrote $out"

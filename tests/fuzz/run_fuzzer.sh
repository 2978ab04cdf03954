#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time from its seed corpora, within memory limits.
# Usage: run_fuzzer.sh FUZZER SECONDS WORK_DIR SEED_DIR...
# New inputs go to WORK_DIR/corpus (never into the seeds); a crash, leak, sanitizer report,
# timeout or over-limit allocation leaves its input in WORK_DIR/artifacts and fails the run.
# Seed directories that do not exist are skipped (the shared corpus is optional).
set -euo pipefail
fuzzer=$1 seconds=$2 work=$3
shift 3
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
seeds=()
for d in "$@"; do [ -d "$d" ] && seeds+=("$d"); done
exec "$fuzzer" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=256 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" "${seeds[@]}"

#!/usr/bin/env bash
# Memory a sweep holds per case: runs the same tiny grid at two sizes
# (0.2 ms cases of the demo, so the time is the study's own) and prints the
# growth of the peak resident set per added case. The figure behind
# kStudyBytesPerCase (include/snakesim/studies/sweep.hpp), which bounds a
# grid by the memory the machine has.
# Usage: bench/sweep_memory.sh [BUILD_DIR] [SMALL] [LARGE]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}" small="${2:-1000}" large="${3:-5000}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
peak_kb() {
  local n="$1"
  /usr/bin/time -f "%M" -o "$tmp/rss_$n" "$build/snakesim" sweep "$here/experiments/demo_serpentine_002.yaml" \
    --grid "gait.alpha=0.1:$(awk -v n="$n" 'BEGIN { printf "%.6f", 0.1 + 0.0001 * (n - 1) }'):0.0001" \
    --set run.duration=0.0002 --out "$tmp/sweep_$n" >/dev/null
  cat "$tmp/rss_$n"
}
a=$(peak_kb "$small")
b=$(peak_kb "$large")
awk -v a="$a" -v b="$b" -v n1="$small" -v n2="$large" 'BEGIN {
  printf "sweep memory: %d cases %.1f MB, %d cases %.1f MB peak RSS; %.0f bytes per case\n",
         n1, a / 1024, n2, b / 1024, 1024 * (b - a) / (n2 - n1) }'

#!/usr/bin/env bash
# Instructions per demo step (16 links, RK4, Coulomb ground, computed
# torque) of one or more snakesim binaries, counted by callgrind: repeatable
# on a loaded machine, unlike wall time. The step cost is the difference of
# two runs (0.02 s and 0.12 s: 1000 steps), so set-up and output cancel.
#   bench/instructions_per_step.sh build/snakesim [OTHER_BUILD/snakesim ...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scenario="$here/experiments/demo_serpentine_002.yaml"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for bin in "$@"; do
  counts=()
  for T in 0.02 0.12; do
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$bin" run "$scenario" --set run.duration=$T \
      --set output.rate=10 --out "$tmp/out_$T" >/dev/null 2>"$tmp/err"
    counts+=("$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/err")")
  done
  echo "$bin: $(( (counts[1] - counts[0]) / 1000 )) instructions per step"
done

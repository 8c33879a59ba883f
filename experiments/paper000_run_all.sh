#!/usr/bin/env bash
# Paper 000 experiments in one command: flat ground (mu 0.82 and 0.40), the
# stair with k_c = 0 and 10.1, the Fig. 9 k_c sweep (0..15 by 0.1, 60 s each; runs that do
# not climb are marked and have no climbing speed), a golden-section search on k_c
# and the sensitivity to the values the paper leaves out.
# Usage: experiments/paper000_run_all.sh [SNAKESIM_BINARY] [OUTDIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
exe="${1:-$here/../build/snakesim}"
out="${2:-$here/../out/paper000}"
python3 "$here/paper000_analysis.py" "$exe" "$out" --sweep --sensitivity
echo "numbers: $out/paper000_summary.json; Fig. 9: $out/fig9_kc_vs_speed.csv"

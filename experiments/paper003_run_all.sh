#!/usr/bin/env bash
# Paper 003 (pneumatic muscle snake) in one command: the Fig. 27 locomotion
# experiment (experiments/paper003_locomotion.yaml, 36 s), the same wave as a
# valve table, and the sensitivity to every value the paper leaves out (one
# `snakesim run --set ...` per case). Writes OUT/paper003_table.md (the table
# in README.md and docs/muscle.md) and OUT/paper003_summary.json.
# Usage: experiments/paper003_run_all.sh [SNAKESIM_BINARY] [OUTDIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
exe="${1:-$here/../build/snakesim}"
out="${2:-$here/../out/paper003}"
/usr/bin/python3 "$here/paper003_analysis.py" "$exe" "$out"
echo "numbers: $out/paper003_table.md, $out/paper003_summary.json"

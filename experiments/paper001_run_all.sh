#!/usr/bin/env bash
# Paper 001 experiments in one command: the simulation study (Figs. 4-9:
# velocity against alpha, omega and delta; N = 5, 10, 20; lateral
# undulation and eel-like; complex and control-oriented model) and the
# robot-like case (Figs. 13-16: velocity and average power, n = 9). The
# control-oriented model runs under both readings of its l
# (environment.water.l_reading: half_length, the file's default, and
# link_length, Table 2's "length of a link").
# 12 sweeps, 560 runs of 30 s simulated time (about 46 s on 2 cores).
# experiments/paper001_claims.py OUTDIR prints the claims docs/water.md quotes.
# Usage: experiments/paper001_run_all.sh [SNAKESIM_BINARY] [OUTDIR]
# Writes OUTDIR/<model>_<parameter>/results.csv (+ sweep.json).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
exe="${1:-$here/../build/snakesim}"
out="${2:-$here/../out/paper001}"
mkdir -p "$out"
start=$(date +%s)

# ranges (rad): alpha 5..60 deg by 5, omega 30..210 deg/s by 30, delta 10..90 deg by 10
alpha="gait.alpha=0.0872664626:1.0471975512:0.0872664626"
omega="gait.omega=0.5235987756:3.6651914292:0.5235987756"
delta="gait.delta=0.1745329252:1.5707963268:0.1745329252"
links="robot.links=[5,10,20]"
patterns="gait.pattern=[lateral_undulation,eel_like]"

# A sweep whose cases did not all run exits 3: lateral undulation at N = 20
# and delta 10 deg starts coiled through itself and is refused (its row says
# why; paper001_claims.py lists it). Any other exit stops the script.
sweep() {
  local rc=0
  "$exe" sweep "$@" --force || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || exit "$rc"
}

# Figs. 4-9: both models, N = 5, 10, 20, both gaits
for p in alpha omega delta; do
  sweep "$here/paper001_complex.yaml" --grid "$links" --grid "$patterns" --grid "${!p}" \
    --out "$out/complex_$p"
  for reading in half_length link_length; do
    sweep "$here/paper001_control_oriented.yaml" --grid "$links" --grid "$patterns" --grid "${!p}" \
      --set "environment.water.l_reading=$reading" --out "$out/control_oriented_${reading}_$p"
  done
done
# Figs. 13-16 (simulation panels): robot-like case, both gaits
for p in alpha omega delta; do
  sweep "$here/paper001_robot.yaml" --grid "$patterns" --grid "${!p}" --out "$out/robot_$p"
done
echo "paper001: done in $(( $(date +%s) - start )) s; results under $out/*/results.csv"

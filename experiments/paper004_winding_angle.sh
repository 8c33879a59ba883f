#!/bin/sh
# Paper 004 (Fig. 9): the initial winding angle alpha_0 that maximises the
# locomotive efficiency J (paper 004 eq 13), found by golden-section search
# as the paper does, for K_n = 1, 2, 3 and mu_t = 0 ... 0.3 at mu_n = 0.8,
# and for mu_n = 0.6, 0.8, 1.0 at mu_t = 0.1 (K_n = 1). The environment is
# the paper's for Fig. 9, read from its garbled text as: normal mu_n = 0.8,
# l_n = 0 m, f_s,n = 5 N; tangential mu_t = 0 ... 0.3, l_t = 0 m, f_s,t = 0 N;
# the robot, gait profile (a = 1 m/s^2, T = 8 s) and controller are
# paper004_case1.yaml's. Bracket 10 ... 90 deg, tolerance 0.005 rad.
#
# Writes OUT/Kn<K>_mut<mu_t>[_mun<mu_n>]/ (runs.csv, search.json, best.yaml),
# OUT/optimal_alpha.csv and OUT/optimal_alpha.png (optimal alpha_0 against
# mu_t, one line per K_n). Two searches run at a time; a rerun reads back
# what an earlier run finished (--resume).
#
#   experiments/paper004_winding_angle.sh [--docs]   (--docs: the table into docs/studies.md)
set -eu
cd "$(dirname "$0")/.."
BIN=${SNAKESIM:-build/snakesim}
OUT=${OUT:-out/paper004_winding}
mkdir -p "$OUT"
jobs() {
  for kn in 1 2 3; do
    for mut in 0 0.05 0.1 0.15 0.2 0.25 0.3; do echo "$kn $mut 0.8"; done
  done
  for mun in 0.6 1.0; do echo "1 0.1 $mun"; done
}
jobs | xargs -P 2 -L 1 sh -c '
  kn=$1 mut=$2 mun=$3
  dir="'"$OUT"'/Kn${kn}_mut${mut}_mun${mun}"
  "'"$BIN"'" search experiments/paper004_case1.yaml --key gait.alpha --bracket 0.174533,1.570796 --tol 0.005 \
    --maximise locomotive_efficiency --set gait.K_n=$kn \
    --set environment.ground.mu_n=$mun --set environment.ground.f_static_n=5 --set environment.ground.l_n=0 \
    --set environment.ground.mu_t=$mut --set environment.ground.f_static_t=0 --set environment.ground.l_t=0 \
    --out "$dir" --resume > "$dir.log" 2>&1
  code=$?
  # exit 2 after running: the bracket does not bracket (search.json says bracketed: false)
  if [ $code -ne 0 ] && [ $code -ne 2 ]; then echo "search failed: $dir (see $dir.log)"; exit 255; fi
  echo "K_n $kn mu_t $mut mu_n $mun: $(grep "^best:" "$dir.log")"
' sh
if [ "${1:-}" = "--docs" ]; then
  /usr/bin/python3 experiments/paper004_winding_angle_plot.py "$OUT" --docs docs/studies.md
else
  /usr/bin/python3 experiments/paper004_winding_angle_plot.py "$OUT"
fi

#!/bin/sh
# Paper 002 (Kalani & Akbarzadeh) sec. III: its Taguchi L32 study, once with
# Coulomb friction (paper002_coulomb.yaml, eq 15) and once with viscous
# friction (paper002_viscous.yaml, eq 16). Factors and levels: paper 002
# Table 1; the L32(2^1 4^9) columns 1-4 reproduce the rows the paper prints
# (Tables 2-3). --array L32 because that is the paper's array (the smallest
# that holds these factors is L16(4^4 2^3)); its 32 runs are 32 distinct cases. Response: energy per distance (paper 002 eq 14),
# smaller-the-better S/N (eqs 17-18). Nothing here is tuned to the paper:
# the values the paper leaves out are in the two YAML files with reasons.
#
# Writes OUT/coulomb/ and OUT/viscous/ (design.csv, runs.csv, anova.csv,
# main_effects.csv, optimum.json) and OUT/tables.md (snakesim beside the
# paper). With --docs it also puts those tables into docs/studies.md.
# A rerun reads back what an earlier (even killed) run finished (--resume).
#
#   experiments/paper002_taguchi.sh [--docs]
set -eu
cd "$(dirname "$0")/.."
BIN=${SNAKESIM:-build/snakesim}
OUT=${OUT:-out/paper002_taguchi}
for friction in coulomb viscous; do
  "$BIN" taguchi "experiments/paper002_$friction.yaml" \
    --factor 'gait.K_n=1,2' \
    --factor 'robot.link_length=0.08,0.10,0.12,0.14' \
    --factor 'robot.link_mass=0.10,0.12,0.14,0.16' \
    --factor 'gait.alpha=0.4,0.5,0.6,0.7' \
    --response energy_per_distance_J_per_m --goal smaller --array L32 \
    --out "$OUT/$friction" --resume
done
if [ "${1:-}" = "--docs" ]; then
  /usr/bin/python3 experiments/paper002_taguchi_tables.py "$OUT" --docs docs/studies.md > "$OUT/tables.md"
else
  /usr/bin/python3 experiments/paper002_taguchi_tables.py "$OUT" > "$OUT/tables.md"
fi
echo "tables: $OUT/tables.md"

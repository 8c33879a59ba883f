#!/bin/sh
# Strong scaling of an MPI sweep (issue 12 item 6): the same sweep of
# CASES cases under `mpirun -np 1` and `mpirun -np 2` (--jobs 1 per rank, so
# one rank runs one case at a time), REPEATS times each, alternating 1 and 2
# ranks so that a change of the machine's load hits both alike. Prints each
# wall time (and the CPU time, user + sys, of all ranks, from /usr/bin/time),
# the median per rank count, the speed-up T1/T2 and the
# efficiency T1/(2 T2), the machine's load average before and after, and
# checks that the two results.csv are the same bytes. It asserts nothing
# about the speed-up (the numbers depend on the machine and its load).
#
#   bench/mpi_scaling.sh            (from the repository root, after building build/snakesim)
#   SNAKESIM=build/snakesim OUT=out/bench/mpi_scaling CASES=8 DURATION=8 REPEATS=3 bench/mpi_scaling.sh
set -eu
BIN=${SNAKESIM:-build/snakesim}
OUT=${OUT:-out/bench/mpi_scaling}
CASES=${CASES:-8}
DURATION=${DURATION:-8}
REPEATS=${REPEATS:-3}
SCENARIO=${SCENARIO:-experiments/paper002_coulomb.yaml}
MPIRUN="mpirun --oversubscribe"
[ "$(id -u)" = 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
command -v mpirun >/dev/null || { echo "mpirun not found (Debian openmpi-bin)"; exit 2; }

# CASES values of the winding angle from 0.4 rad in steps of 0.025 rad
last=$(awk -v n="$CASES" 'BEGIN { printf "%.6g", 0.4 + 0.025 * (n - 1) }')
ARGS="sweep $SCENARIO --grid gait.alpha=0.4:$last:0.025 --set run.duration=$DURATION --jobs 1"
mkdir -p "$OUT"
echo "sweep: $CASES cases of $SCENARIO at $DURATION s simulated, --jobs 1 per rank, $REPEATS repeats"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); cores: $(nproc)"

times1="" times2=""
i=1
while [ "$i" -le "$REPEATS" ]; do
  for np in 1 2; do
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U %S" -o "$OUT/np$np.time" $MPIRUN -np "$np" "$BIN" $ARGS --out "$OUT/np$np" --force \
      > "$OUT/np$np.log" 2>&1 || { echo "np $np failed (see $OUT/np$np.log)"; exit 1; }
    t=$(awk '{ printf "%.3f", $1 }' "$OUT/np$np.time")
    echo "repeat $i, $np rank(s): $t s wall, $(awk '{ printf "%.2f", $2 + $3 }' "$OUT/np$np.time") s CPU"
    if [ "$np" = 1 ]; then times1="$times1 $t"; else times2="$times2 $t"; fi
  done
  i=$((i + 1))
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

median() { echo "$@" | tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
m1=$(median $times1)
m2=$(median $times2)
awk -v a="$m1" -v b="$m2" 'BEGIN { printf "median: 1 rank %.3f s, 2 ranks %.3f s; speed-up %.2f, efficiency %.0f %%\n", a, b, a / b, 50 * a / b }'
if cmp -s "$OUT/np1/results.csv" "$OUT/np2/results.csv"; then
  echo "results.csv: the same bytes on 1 and 2 ranks"
else
  echo "results.csv differs between 1 and 2 ranks"; exit 1
fi

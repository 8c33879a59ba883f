#!/usr/bin/env bash
# Instructions per snakesim.aba(model, data) call from Python on the demo's
# 16-link model, counted by callgrind (repeatable on a loaded machine, unlike
# wall time), for one or more builds of the Python module:
#   bench/python_call_instructions.sh build/python [OTHER_BUILD/python ...]
# For each: a Python loop of aba calls, the same number of calls in the
# module's C++ loop (_time_aba) and an empty Python loop; each count is the
# difference of runs with 20000 and 0 calls, per call. The Python call's own
# cost is py - cpp - loop.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/calls.py" <<PY
import sys, snakesim
n, mode = int(sys.argv[1]), sys.argv[2]
s = snakesim.System(snakesim.load("$here/experiments/demo_serpentine_002.yaml"))
m, d = s.model, s.initial_data()
snakesim.forward_kinematics(m, d)
aba = snakesim.aba
if mode == "py":
    for _ in range(n):
        aba(m, d)
elif mode == "cpp":
    snakesim._snakesim._time_aba(m, d, n)
else:
    for _ in range(n):
        pass
PY
N=20000
for pp in "$@"; do
  declare -A per
  for mode in py cpp loop; do
    counts=()
    for n in 0 $N; do
      PYTHONHASHSEED=0 PYTHONPATH="$pp" valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" \
        /usr/bin/python3 "$tmp/calls.py" $n $mode >/dev/null 2>"$tmp/err"
      counts+=("$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/err")")
    done
    per[$mode]=$(( (counts[1] - counts[0]) / N ))
  done
  echo "$pp: aba from Python ${per[py]}, in the C++ loop ${per[cpp]}, empty Python loop ${per[loop]} instructions per call;" \
       "the Python call adds $(( per[py] - per[cpp] - per[loop] ))"
done

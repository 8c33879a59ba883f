#!/usr/bin/env bash
# The reproduction ledger in one command: runs every paper experiment (in
# parallel, with progress), writes out/reproduction/ledger.csv and
# out/reproduction/reproduction.md (experiments/ledger.py), and, unless
# --quick, copies them to docs/reproduction_ledger.csv and docs/reproduction.md.
# Usage: experiments/reproduce.sh [--quick] [--reuse] [--jobs N] [BUILD_DIR]
#   --quick: coarse grids and short runs (tests the script; changes no docs)
#   --reuse: keep the runs already under out/reproduction/runs (rebuild the
#            ledger after a change to experiments/ledger.py only)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/.."
quick="" reuse="" jobs=2 build="$root/build"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick="--quick" ;;
    --reuse) reuse="--reuse" ;;
    --jobs) jobs="$2"; shift ;;
    -*) echo "$1: unknown option (use --quick, --reuse, --jobs N, BUILD_DIR)" >&2; exit 2 ;;
    *) build="$1" ;;
  esac
  shift
done
out="$root/out/reproduction${quick:+-quick}"
start=$(date +%s)
if [ ! -x "$build/snakesim" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" -j"$jobs" --target snakesim hydrodynamics_test >/dev/null
/usr/bin/python3 "$here/ledger.py" run "$build/snakesim" "$out" --jobs "$jobs" --test-bin "$build/tests" $quick $reuse
if [ -z "$quick" ]; then
  cp "$out/ledger.csv" "$root/docs/reproduction_ledger.csv"
  /usr/bin/python3 "$here/ledger.py" markdown "$root/docs/reproduction_ledger.csv" "$root/docs/reproduction.md"
  echo "docs/reproduction.md and docs/reproduction_ledger.csv updated"
fi
echo "reproduce: done in $(( $(date +%s) - start )) s"

#!/usr/bin/env bash
# README command 1: set up, build, and run the demo scenario
# (16-link serpentine snake of paper 002 on flat ground).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j"$(nproc)"
"$here/build/snakesim" run "$here/experiments/demo_serpentine_002.yaml" --out "$here/out/demo" "$@"

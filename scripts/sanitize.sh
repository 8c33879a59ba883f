#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer: builds
# build-asan (-DSNAKESIM_SANITIZE=address,undefined, RelWithDebInfo, no
# benchmarks) and runs every ctest entry except the browser tests (label
# report: Chromium under an ASan-built snakesim is slow and adds nothing the
# C++ tests do not cover) and the fuzz run (label fuzz: its own ASan build,
# scripts/fuzz.sh). Any report (a leak included) fails the test it
# came from. Extra arguments go to ctest (e.g. -R scenario).
# Not run by .ci/run (its time budget); run it by hand or in a nightly job.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SNAKESIM_ASAN_BUILD:-$here/build-asan}"
"$here/scripts/setup.sh"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSNAKESIM_SANITIZE=address,undefined \
  -DSNAKESIM_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
# Open MPI's own allocations at MPI_Init are never freed: suppressed by library name
export LSAN_OPTIONS="suppressions=$here/scripts/lsan_suppressions.txt${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
start=$(date +%s)
status=0
(cd "$build" && ctest --output-on-failure -j"$(nproc)" -LE "report|fuzz" --timeout 1800 "$@") || status=$?
echo "sanitize: ctest under address,undefined took $(( $(date +%s) - start )) s (exit $status)"
exit "$status"

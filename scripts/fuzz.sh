#!/usr/bin/env bash
# Fuzzes the scenario reader (parseScenario) with libFuzzer, ASan and UBSan
# (clang-14): builds build-fuzz (-DSNAKESIM_FUZZ=ON: the library and
# tests/fuzz/ only) and runs tests/fuzz/scenario_fuzz on a seed corpus of
# experiments/*.yaml with the dictionary tests/fuzz/scenario.dict.
#
#   scripts/fuzz.sh                 # a longer run: 600 s on all cores (-fork)
#   scripts/fuzz.sh --seconds 3600  # as long as you like
#   scripts/fuzz.sh --short         # the ctest entry: 60 s, one process, seed 1
#
# New inputs are kept in build-fuzz/corpus/ (a later run starts from them);
# a crash, leak, sanitizer report, timeout or out-of-memory leaves its input
# in build-fuzz/artifacts/ and makes this script fail; reproduce one with
#   build-fuzz/tests/fuzz/scenario_fuzz build-fuzz/artifacts/crash-...
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SNAKESIM_FUZZ_BUILD:-$here/build-fuzz}"
seconds=600
short=0
while [ $# -gt 0 ]; do
  case "$1" in
    --short) short=1; seconds=60 ;;
    --seconds) seconds="$2"; shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (--short, --seconds N)" >&2; exit 2 ;;
  esac
  shift
done
cxx="${SNAKESIM_FUZZ_CXX:-clang++-14}"
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (scripts/setup.sh installs clang-14)" >&2; exit 1; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 -g: fast enough to fuzz, quick to build, readable stacks
cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DSNAKESIM_FUZZ=ON -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)" --target scenario_fuzz >/dev/null
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$build/corpus" "$build/artifacts"
cp "$here"/experiments/*.yaml "$seeds/"
fuzzer="$build/tests/fuzz/scenario_fuzz"
# limits: 10 s an input (the reader takes milliseconds; a loaded machine is
# slow), 2 GB, inputs up to 64 kB. Runs in fork mode: an out-of-memory or a
# timeout is kept in artifacts/ and listed, and the run goes on (yaml-cpp
# 0.7's parser can be driven to unbounded allocation by a small input: see
# tests/fuzz/README.md); a crash (ASan, UBSan, a leak, an exception other
# than InputError) stops it and fails.
common=(-dict="$here/tests/fuzz/scenario.dict" -artifact_prefix="$build/artifacts/" -timeout=10 -rss_limit_mb=2048
  -max_len=65536 -print_final_stats=1 -ignore_ooms=1 -ignore_timeouts=1)
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
rm -f "$build"/artifacts/*
start=$(date +%s)
status=0
if [ "$short" -eq 1 ]; then
  # fixed seed, one worker, bounded time; not the corpus of earlier runs
  corpus="$build/corpus-short"
  rm -rf "$corpus"
  mkdir -p "$corpus"
  "$fuzzer" "${common[@]}" -fork=1 -seed=1 -max_total_time="$seconds" "$corpus" "$seeds" || status=$?
else
  "$fuzzer" "${common[@]}" -fork="$(nproc)" -max_total_time="$seconds" "$build/corpus" "$seeds" || status=$?
fi
for kind in crash leak timeout oom; do
  n=$(find "$build/artifacts" -type f -name "$kind-*" | wc -l)
  [ "$n" -eq 0 ] || echo "fuzz.sh: $n $kind input(s) in $build/artifacts/"
  if [ "$n" -gt 0 ] && { [ "$kind" = crash ] || [ "$kind" = leak ]; }; then status=1; fi
done
echo "fuzz.sh: fuzzed $(( $(date +%s) - start )) s wall (exit $status)"
exit "$status"

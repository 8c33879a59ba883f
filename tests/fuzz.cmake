# A short libFuzzer run over the scenario reader (scripts/fuzz.sh --short:
# fixed seed, 60 s, one process), in its own clang build (build-fuzz; the
# library instrumented with ASan/UBSan). Needs clang-14 and libFuzzer
# (Debian clang-14, libclang-rt-14-dev; scripts/setup.sh installs them).
# The longer run is `scripts/fuzz.sh` (600 s on every core).
find_program(SNAKESIM_CLANG14 clang++-14)
if(NOT SNAKESIM_CLANG14)
  message(WARNING "clang++-14 not found: the fuzz test is not registered (run scripts/setup.sh)")
  return()
endif()
add_test(NAME fuzz_scenario_short COMMAND ${CMAKE_SOURCE_DIR}/scripts/fuzz.sh --short)
set_tests_properties(fuzz_scenario_short PROPERTIES TIMEOUT 900 LABELS fuzz
  ENVIRONMENT "SNAKESIM_FUZZ_BUILD=${CMAKE_BINARY_DIR}/fuzz")

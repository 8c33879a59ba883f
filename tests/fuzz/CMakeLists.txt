# The libFuzzer target (only with -DSNAKESIM_FUZZ=ON; scripts/fuzz.sh).
add_executable(scenario_fuzz scenario_fuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE snakesim::snakesim)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)

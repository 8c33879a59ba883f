#pragma once
// Shared helper for tests that run a scenario given as YAML text.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim::testutil {

/// Parses `yaml` (named `file` in messages), builds its System and runs it;
/// a run that stops early fails the calling test (the result is returned still).
inline RunResult runYaml(const std::string& yaml, const std::string& file, const std::vector<Override>& ov = {}) {
  const Scenario sc = parseScenario(yaml, file, ov);
  const auto sys = buildSystem(sc);
  Data d = initialData(sc, *sys);
  RunResult r = runScenario(sc, *sys, d);
  EXPECT_TRUE(r.completed) << r.failure;
  return r;
}

}  // namespace snakesim::testutil

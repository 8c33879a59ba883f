// Paper 001's Propositions 2 and 3 (and Proposition 4's near-linear
// dependence on omega) as checks on a small grid, run through the
// experiment files themselves (experiments/paper001_*.yaml) with shorter
// runs. docs/water.md lists what the full 30 s sweeps show.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "snakesim/sim/run_scenario.hpp"
#include "snakesim/scenario/scenario.hpp"

namespace snakesim {
namespace {

constexpr double kDuration = 12.0;         // s: four gait cycles at 120 deg/s
constexpr double kLinearityTol = 0.15;     // relative deviation of v(omega) from a line through 0
constexpr double kDeg = M_PI / 180.0;

struct Point { double velocity, power; };

Point runCase(const std::string& file, const std::vector<std::string>& sets) {
  std::vector<Override> ov = {parseOverride(fmt::format("run.duration={}", kDuration))};
  for (const auto& s : sets) ov.push_back(parseOverride(s));
  const Scenario sc = loadScenario(std::string(SNAKESIM_SOURCE_DIR) + "/experiments/" + file, ov);
  const auto sys = buildSystem(sc);
  Data d = initialData(sc, *sys);
  const RunResult r = runScenario(sc, *sys, d);
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_TRUE(r.metrics.average_power_cycles_W.has_value());
  // paper 001 eq 24 and eq 28 over whole gait cycles
  return {r.metrics.average_speed_m_per_s, r.metrics.average_power_cycles_W.value_or(0.0)};
}

std::vector<Point> sweep(const std::string& file, const std::string& pattern, const std::string& key,
                         const std::vector<double>& values) {
  std::vector<Point> out;
  for (double v : values) out.push_back(runCase(file, {"gait.pattern=" + pattern, fmt::format("{}={}", key, v)}));
  return out;
}

struct Case { const char* file; const char* pattern; };
const Case kCases[] = {{"paper001_complex.yaml", "lateral_undulation"}, {"paper001_complex.yaml", "eel_like"},
                       {"paper001_control_oriented.yaml", "lateral_undulation"},
                       {"paper001_control_oriented.yaml", "eel_like"}};

// Prop 2.1 / Prop 4: velocity rises (almost linearly) with omega; Prop 3.1:
// so does power.
TEST(Proposition001, VelocityAndPowerRiseWithOmega) {
  const std::vector<double> omega = {60 * kDeg, 120 * kDeg, 180 * kDeg};
  for (const Case& c : kCases) {
    const auto p = sweep(c.file, c.pattern, "gait.omega", omega);
    for (size_t i = 1; i < p.size(); ++i) {
      EXPECT_GT(p[i].velocity, p[i - 1].velocity) << c.file << " " << c.pattern << " omega " << omega[i];
      EXPECT_GT(p[i].power, p[i - 1].power) << c.file << " " << c.pattern << " omega " << omega[i];
    }
    // near-linear: v / omega within kLinearityTol of its mean
    const double r0 = p[0].velocity / omega[0], r2 = p[2].velocity / omega[2];
    EXPECT_NEAR(r2 / r0, 1.0, kLinearityTol) << c.file << " " << c.pattern;
  }
}

// Prop 2.2 (small alpha, Remark 2's range) and Prop 3.2: velocity and power
// rise with alpha.
TEST(Proposition001, VelocityAndPowerRiseWithAlphaAtSmallAlpha) {
  const std::vector<double> alpha = {10 * kDeg, 20 * kDeg, 30 * kDeg};
  for (const Case& c : kCases) {
    const auto p = sweep(c.file, c.pattern, "gait.alpha", alpha);
    for (size_t i = 1; i < p.size(); ++i) {
      EXPECT_GT(p[i].velocity, p[i - 1].velocity) << c.file << " " << c.pattern << " alpha " << alpha[i];
      EXPECT_GT(p[i].power, p[i - 1].power) << c.file << " " << c.pattern << " alpha " << alpha[i];
    }
  }
}

// Prop 2.4: an interior delta_max; Prop 3.1-3.2: power falls with delta.
// The complex model (the model Prop 2 is stated for), and the
// control-oriented model's eel-like gait; the control-oriented lateral
// undulation of N = 10 is fastest at the smallest delta (docs/water.md).
TEST(Proposition001, VelocityHasAnInteriorMaximumInDeltaAndPowerFallsWithDelta) {
  const std::vector<double> delta = {5 * kDeg, 20 * kDeg, 40 * kDeg, 60 * kDeg, 90 * kDeg};
  for (const Case& c : kCases) {
    const auto p = sweep(c.file, c.pattern, "gait.delta", delta);
    for (size_t i = 1; i < p.size(); ++i)
      EXPECT_LT(p[i].power, p[i - 1].power) << c.file << " " << c.pattern << " delta " << delta[i];
    const bool co_lateral = std::string(c.file).find("control") != std::string::npos &&
                            std::string(c.pattern) == "lateral_undulation";
    if (co_lateral) continue;
    size_t best = 0;
    for (size_t i = 1; i < p.size(); ++i)
      if (p[i].velocity > p[best].velocity) best = i;
    EXPECT_GT(best, 0u) << c.file << " " << c.pattern;
    EXPECT_LT(best, p.size() - 1) << c.file << " " << c.pattern;
  }
}

}  // namespace
}  // namespace snakesim

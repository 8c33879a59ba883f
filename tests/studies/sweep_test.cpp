// Sweeps: grid parsing and expansion, validation of every grid value before any
// runs, and small real sweeps through runSweep (results.csv, sweep.json,
// kept cases, a divergent case).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/studies/study_table.hpp"
#include "snakesim/studies/sweep.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "sweep_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) rows.push_back(splitCsvLine(line));
  return rows;
}

int columnOf(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

// A short, cheap scenario: 3 links, 0.05 s of serpenoid crawling.
const char* kTiny = R"(name: tiny
robot: {links: 3, link_length: 0.1, link_mass: 0.1}
environment: {ground: {model: coulomb, mu_t: 0.01, mu_n: 0.55}}
gait: {type: serpenoid, alpha: 0.3, speed: 0.2}
integrator: {method: rk4, dt: 1.0e-4}
run: {duration: 0.05}
output: {rate: 100}
)";

fs::path writeScenario(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "scenario.yaml";
  std::ofstream(p) << text;
  return p;
}

// ---- grids -------------------------------------------------------------------

TEST(SweepGrid, RangeIncludesStopDespiteRoundOff) {
  const GridAxis a = parseGrid("gait.alpha=0.4:0.7:0.1");
  EXPECT_EQ(a.key, "gait.alpha");
  EXPECT_EQ(a.values, (std::vector<std::string>{"0.4", "0.5", "0.6", "0.7"}));
  EXPECT_EQ(parseGrid("x.y=0.1:0.3:0.1").values, (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(parseGrid("x.y=0:1:0.25").values.size(), 5u);
  EXPECT_EQ(parseGrid("x.y=1:0:-0.5").values, (std::vector<std::string>{"1", "0.5", "0"}));
  // a stop that is not on the grid is not reached
  EXPECT_EQ(parseGrid("x.y=0:1:0.3").values, (std::vector<std::string>{"0", "0.3", "0.6", "0.9"}));
  EXPECT_EQ(parseGrid("x.y=2:2:1").values, (std::vector<std::string>{"2"}));
}

TEST(SweepGrid, ListsTakeAnyYamlValues) {
  EXPECT_EQ(parseGrid("robot.links=[4, 6, 8]").values, (std::vector<std::string>{"4", "6", "8"}));
  EXPECT_EQ(parseGrid("gait.pattern=[lateral_undulation, eel_like]").values,
            (std::vector<std::string>{"lateral_undulation", "eel_like"}));
  EXPECT_EQ(parseGrid("gait.alpha=[0.40, 1e-1]").values, (std::vector<std::string>{"0.4", "0.1"}));
}

TEST(SweepGrid, MalformedGridsAreInputErrors) {
  for (const char* bad : {"gait.alpha", "gait.alpha=0.4:0.7", "gait.alpha=0.4:0.7:0", "gait.alpha=0.7:0.4:0.1",
                          "gait.alpha=a:b:c", "gait.alpha=[]", "gait.alpha=[1, 2", "gait.alpha=0.5", "=1:2:1"}) {
    try {
      parseGrid(bad);
      ADD_FAILURE() << bad << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--grid") << bad;
      EXPECT_EQ(std::string(e.what()).rfind("--grid: ", 0), 0u) << e.what();
    }
  }
}

TEST(SweepGrid, ExpandIsTheCartesianProductLastAxisFastest) {
  const auto cases = expandGrid({parseGrid("a.x=[1, 2]"), parseGrid("b.y=[p, q, r]")});
  ASSERT_EQ(cases.size(), 6u);
  const std::vector<std::pair<std::string, std::string>> expected = {{"1", "p"}, {"1", "q"}, {"1", "r"},
                                                                      {"2", "p"}, {"2", "q"}, {"2", "r"}};
  for (size_t i = 0; i < cases.size(); ++i) {
    ASSERT_EQ(cases[i].size(), 2u);
    EXPECT_EQ(cases[i][0].key, "a.x");
    EXPECT_EQ(cases[i][1].key, "b.y");
    EXPECT_EQ(cases[i][0].value, expected[i].first);
    EXPECT_EQ(cases[i][1].value, expected[i].second);
    EXPECT_EQ(cases[i][0].source, "--grid");
  }
  EXPECT_TRUE(expandGrid({}).empty());
}

// ---- validation before running -------------------------------------------------

TEST(SweepValidation, ABadCaseStopsTheSweepBeforeAnyRuns) {
  const fs::path dir = scratch("validate_first");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  // the last case (links = 1) is bad
  opt.grid = {parseGrid("gait.alpha=[0.2, 0.3]"), parseGrid("robot.links=[3, 1]")};
  opt.out_dir = (dir / "out").string();
  try {
    runSweep(file.string(), opt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--grid: robot.links: ", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "results.csv"));
  EXPECT_FALSE(fs::exists(dir / "out" / "sweep.json"));
}

// Values are checked one axis at a time (the others at their first value);
// a combination that validate() refuses is found when its case runs: that
// case fails with the message, the others run.
TEST(SweepValidation, ACombinationThatDoesNotValidateIsAFailedCase) {
  const fs::path dir = scratch("lazy_combination");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  // checked up front: (0.05, 1e-4), (0.0001, 1e-4), (0.05, 2e-4); the
  // fourth case has dt = 2e-4 s longer than the 1e-4 s run (durations are
  // whole numbers of steps: a fixed step is never cut)
  opt.grid = {parseGrid("run.duration=[0.05, 0.0001]"), parseGrid("integrator.dt=[1.0e-4, 2.0e-4]")};
  opt.out_dir = (dir / "out").string();
  const SweepResult res = runSweep(file.string(), opt);
  ASSERT_EQ(res.cases.size(), 4u);
  EXPECT_TRUE(res.cases[0].completed) << res.cases[0].failure;
  EXPECT_TRUE(res.cases[1].completed) << res.cases[1].failure;
  EXPECT_TRUE(res.cases[2].completed) << res.cases[2].failure;
  EXPECT_FALSE(res.cases[3].completed);
  EXPECT_NE(res.cases[3].failure.find("integrator.dt"), std::string::npos) << res.cases[3].failure;
  EXPECT_EQ(res.failed(), 1);
  const auto rows = readCsv(dir / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[4][columnOf(rows[0], "completed")], "0");
}

// The grid is not held as scenarios: a sweep's memory per case is its
// results (about 3 kB), not a Scenario each (about 60 kB when every case was
// loaded before the first ran).
TEST(SweepValidation, MemoryPerCaseIsTheResultsNotTheScenarios) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's quarantine keeps freed memory resident (632 kB a case measured): RSS says nothing here
  GTEST_SKIP() << "peak RSS is not the program's memory under AddressSanitizer";
#endif
  constexpr int kCases = 500;
  constexpr double kMaxBytesPerCase = 16e3;
  const fs::path dir = scratch("lazy_memory");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  opt.grid = {parseGrid(fmt::format("gait.alpha=0.2:{}:0.0001", 0.2 + 0.0001 * (kCases - 1)))};
  opt.overrides = {parseOverride("run.duration=0.0002", "--set")};
  opt.out_dir = (dir / "out").string();
  opt.jobs = 1;
  rusage before{}, after{};
  getrusage(RUSAGE_SELF, &before);
  const SweepResult res = runSweep(file.string(), opt);
  getrusage(RUSAGE_SELF, &after);
  ASSERT_EQ(res.completed, kCases);
  const double grown = 1024.0 * static_cast<double>(after.ru_maxrss - before.ru_maxrss);  // ru_maxrss in kB
  EXPECT_LT(grown / kCases, kMaxBytesPerCase) << grown / kCases << " bytes per case";
}

TEST(SweepValidation, AGridBeyondTheMachinesMemoryIsRefused) {
  // 1e12 cases need 4 PB: no machine running this has half of that free
  try {
    studyMemoryCheck(static_cast<size_t>(1e12), "--grid");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--grid: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("available"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(studyMemoryCheck(1000, "--grid"));
}

TEST(SweepValidation, UnknownGridKeyNamesTheGrid) {
  const fs::path dir = scratch("unknown_key");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  opt.grid = {parseGrid("gait.alpah=[0.2, 0.3]")};
  try {
    runSweep(file.string(), opt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("--grid: gait.alpah: unknown key", 0), 0u) << msg;
    EXPECT_NE(msg.find("did you mean 'alpha'?"), std::string::npos) << msg;
  }
}

TEST(SweepValidation, KeySweptTwiceOrAlsoSetIsAnError) {
  const fs::path dir = scratch("twice");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  opt.grid = {parseGrid("gait.alpha=[0.2]"), parseGrid("gait.alpha=[0.3]")};
  EXPECT_THROW(runSweep(file.string(), opt), InputError);
  opt.grid = {parseGrid("gait.alpha=[0.2]")};
  opt.overrides = {parseOverride("gait.alpha=0.1")};
  EXPECT_THROW(runSweep(file.string(), opt), InputError);
  opt.overrides.clear();
  opt.grid.clear();
  EXPECT_THROW(runSweep(file.string(), opt), InputError);
}

TEST(SweepValidation, MissingScenarioFile) {
  SweepOptions opt;
  opt.grid = {parseGrid("gait.alpha=[0.2]")};
  EXPECT_THROW(runSweep((scratch("missing") / "nope.yaml").string(), opt), InputError);
}

// ---- real sweeps ----------------------------------------------------------------

TEST(SweepRun, FourCasesWriteResultsAndKeptCases) {
  const fs::path dir = scratch("four");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  opt.grid = {parseGrid("gait.alpha=0.2:0.4:0.2"), parseGrid("robot.links=[3, 4]")};
  opt.overrides = {parseOverride("gait.speed=0.25")};
  opt.out_dir = (dir / "out").string();
  opt.jobs = 2;
  opt.keep_cases = true;
  const SweepResult res = runSweep(file.string(), opt);
  ASSERT_EQ(res.cases.size(), 4u);
  EXPECT_EQ(res.completed, 4);
  EXPECT_EQ(res.failed(), 0);

  // results.csv: case, swept keys, completed, every numeric metric, failure (no wall time)
  const auto rows = readCsv(dir / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 5u);
  const auto& header = rows[0];
  EXPECT_EQ(header, resultsColumns(opt.grid));
  EXPECT_EQ(header[0], "case");
  EXPECT_EQ(header[1], "gait.alpha");
  EXPECT_EQ(header[2], "robot.links");
  EXPECT_EQ(header[3], "completed");
  EXPECT_EQ(header.back(), "failure");
  EXPECT_EQ(columnOf(header, "wall_time_s"), -1);
  // the wall times are in timings.csv, one per case
  const auto timings = readCsv(dir / "out" / "timings.csv");
  ASSERT_EQ(timings.size(), 5u);
  EXPECT_EQ(timings[0], (std::vector<std::string>{"case_index", "wall_time_s"}));
  for (const auto& [name, value] : numericMetrics(Metrics{})) EXPECT_GE(columnOf(header, name), 0) << name;
  const std::vector<std::pair<std::string, std::string>> expected = {{"0.2", "3"}, {"0.2", "4"}, {"0.4", "3"},
                                                                      {"0.4", "4"}};
  const int fwd = columnOf(header, "forward_velocity_m_per_s");
  for (size_t i = 0; i < 4; ++i) {
    const auto& r = rows[i + 1];
    ASSERT_EQ(r.size(), header.size());
    EXPECT_EQ(r[0], std::to_string(i));
    EXPECT_EQ(r[1], expected[i].first);
    EXPECT_EQ(r[2], expected[i].second);
    EXPECT_EQ(r[3], "1");
    // the row's metric is the case's own, at full precision
    EXPECT_EQ(std::strtod(r[fwd].c_str(), nullptr), res.cases[i].metrics.forward_velocity_m_per_s);
    EXPECT_TRUE(std::isfinite(std::strtod(r[fwd].c_str(), nullptr)));
  }
  // different cases differ
  EXPECT_NE(rows[1][fwd], rows[3][fwd]);

  // sweep.json
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "sweep.json"));
  EXPECT_EQ(j["scenario_file"], file.string());
  EXPECT_EQ(j["cases"], 4);
  EXPECT_EQ(j["completed"], 4);
  EXPECT_EQ(j["kept_cases"], true);
  ASSERT_EQ(j["grid"].size(), 2u);
  EXPECT_EQ(j["grid"][0]["key"], "gait.alpha");
  EXPECT_EQ(j["grid"][0]["values"], nlohmann::json::array({0.2, 0.4}));
  EXPECT_EQ(j["grid"][1]["values"], nlohmann::json::array({3, 4}));
  EXPECT_EQ(j["metrics"].size(), numericMetrics(Metrics{}).size());

  // kept cases: the same files as a run, with the case's values resolved
  for (int i = 0; i < 4; ++i) {
    const fs::path c = dir / "out" / "cases" / fmt::format("case_{:04d}", i);
    ASSERT_TRUE(fs::exists(c / "trajectory.csv")) << c;
    const auto s = nlohmann::json::parse(slurp(c / "summary.json"));
    EXPECT_EQ(s["completed"], true);
    EXPECT_EQ(s["scenario"]["gait"]["speed"].get<double>(), 0.25);
    EXPECT_EQ(s["scenario"]["robot"]["links"].get<int>(), std::stoi(expected[i].second));
    EXPECT_EQ(s["metrics"]["forward_velocity_m_per_s"].get<double>(), res.cases[i].metrics.forward_velocity_m_per_s);
    // 0.05 s at 100 Hz: rows at t = 0, 0.01, ..., 0.05
    EXPECT_EQ(readCsv(c / "trajectory.csv").size(), 1u + 6u);
  }
}

TEST(SweepRun, MatchesASingleRunOfTheSameScenario) {
  const fs::path dir = scratch("single");
  const fs::path file = writeScenario(dir, kTiny);
  SweepOptions opt;
  opt.grid = {parseGrid("gait.alpha=[0.35]")};
  const SweepResult res = runSweep(file.string(), opt);
  ASSERT_EQ(res.cases.size(), 1u);
  // the same scenario run directly gives bit-identical metrics
  const Scenario sc = loadScenario(file.string(), {parseOverride("gait.alpha=0.35")});
  const auto sys = buildSystem(sc);
  Data data = initialData(sc, *sys);
  const RunResult rr = simulate(*sys, data, sc.integrator, sc.run);
  EXPECT_EQ(res.cases[0].metrics.forward_velocity_m_per_s, rr.metrics.forward_velocity_m_per_s);
  EXPECT_EQ(res.cases[0].metrics.energy_abs_J, rr.metrics.energy_abs_J);
  EXPECT_EQ(res.cases[0].steps, rr.steps);
  // nothing is written without an output folder
  EXPECT_FALSE(fs::exists(dir / "results.csv"));
}

TEST(SweepRun, ADivergentCaseFailsAloneAndIsCounted) {
  const fs::path dir = scratch("divergent");
  // viscous friction of 1e5 1/s with a 1 ms RK4 step is far outside the stability region
  const fs::path file = writeScenario(dir,
                                      "name: tiny\nrobot: {links: 3}\nenvironment: {ground: {model: viscous}}\n"
                                      "gait: {type: serpenoid, alpha: 0.3, speed: 0.2}\n"
                                      "integrator: {dt: 1.0e-3}\nrun: {duration: 0.3}\n");
  SweepOptions opt;
  opt.grid = {parseGrid("environment.ground.c_n=[5.5, 1.0e5]")};
  opt.out_dir = (dir / "out").string();
  const SweepResult res = runSweep(file.string(), opt);
  ASSERT_EQ(res.cases.size(), 2u);
  EXPECT_TRUE(res.cases[0].completed) << res.cases[0].failure;
  EXPECT_FALSE(res.cases[1].completed);
  EXPECT_NE(res.cases[1].failure.find("diverged"), std::string::npos) << res.cases[1].failure;
  EXPECT_EQ(res.completed, 1);
  EXPECT_EQ(res.failed(), 1);
  const auto rows = readCsv(dir / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  const int completed = columnOf(rows[0], "completed");
  const int fwd = columnOf(rows[0], "forward_velocity_m_per_s");
  EXPECT_EQ(rows[1][completed], "1");
  EXPECT_EQ(rows[2][completed], "0");
  EXPECT_EQ(rows[2][fwd], "nan");  // a failed case reports no metrics
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "sweep.json"));
  EXPECT_EQ(j["completed"], 1);
  EXPECT_EQ(j["failed"], 1);
  ASSERT_EQ(j["failures"].size(), 1u);
  EXPECT_EQ(j["failures"][0]["case"], 1);
}

TEST(SweepRun, RunCasesKeepsOrderWithMoreJobsThanCases) {
  std::vector<Scenario> scs;
  for (const char* a : {"0.1", "0.2", "0.3"})
    scs.push_back(parseScenario(kTiny, "tiny.yaml", {parseOverride(std::string("gait.alpha=") + a)}));
  const auto res = runCases(scs, 8);
  ASSERT_EQ(res.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(res[i].index, i);
    EXPECT_TRUE(res[i].completed);
  }
  // a larger amplitude moves the snake further (speed grows with amplitude)
  EXPECT_LT(std::abs(res[0].metrics.com_displacement_m), std::abs(res[2].metrics.com_displacement_m));
}

// issue 18 item 9: the progress callback (Python's) ends with exactly 1.0
// once every case has finished, increasing; one that throws stops new cases
// and its exception comes out once the running ones are done.
TEST(SweepRun, TheProgressCallbackEndsWithExactlyOne) {
  std::vector<Scenario> scs;
  for (const char* a : {"0.1", "0.2", "0.3", "0.4"})
    scs.push_back(parseScenario(kTiny, "tiny.yaml", {parseOverride(std::string("gait.alpha=") + a),
                                                      parseOverride("run.duration=0.5")}));
  RunCasesOptions opt;
  opt.jobs = 1;
  std::vector<double> seen;
  opt.progress.fraction = [&seen](double f) { seen.push_back(f); };
  const auto res = runCases(scs, opt);
  for (const auto& r : res) EXPECT_TRUE(r.completed);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1.0), 1);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GE(seen.front(), 0.0);
  // a throwing callback: rethrown, and not every case ran after it
  int calls = 0;
  opt.progress.fraction = [&calls](double) {
    ++calls;
    throw std::runtime_error("stop");
  };
  EXPECT_THROW(runCases(scs, opt), std::runtime_error);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace snakesim

// Result files: trajectory.csv and summary.json as docs/output_formats.md
// describes them, full precision, atomic writes.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/io/writers.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "writers_test" / name;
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

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> f;
  std::istringstream in(line);
  for (std::string x; std::getline(in, x, ',');) f.push_back(x);
  return f;
}

// doubles whose shortest text is long, tiny, huge or negative
const std::vector<double> kHardNumbers = {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, -2.5e17, 123456789.123456789,
                                          std::nextafter(1.0, 2.0), 5e-324, 0.0};

TEST(Writers, FormatNumberRoundTrips) {
  for (double v : kHardNumbers) EXPECT_EQ(std::strtod(formatNumber(v).c_str(), nullptr), v) << formatNumber(v);
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(Writers, CsvFieldQuotesOnlyWhenNeeded) {
  EXPECT_EQ(csvField("gait.alpha"), "gait.alpha");
  EXPECT_EQ(csvField("[0.1, 0.2]"), "\"[0.1, 0.2]\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
}

TEST(Writers, TrajectoryCsvHeaderRowsAndFullPrecision) {
  const fs::path dir = scratch("csv");
  Table t;
  t.columns = {"time_s", "x_m"};
  for (size_t i = 0; i < kHardNumbers.size(); ++i) {
    t.values.push_back(static_cast<double>(i));
    t.values.push_back(kHardNumbers[i]);
  }
  t.values.push_back(99.0);
  t.values.push_back(std::nan(""));
  const fs::path path = dir / "trajectory.csv";
  writeTrajectoryCsv(path.string(), t);
  const auto lines = splitLines(slurp(path));
  ASSERT_EQ(lines.size(), kHardNumbers.size() + 2);
  EXPECT_EQ(lines[0], "time_s,x_m");
  for (size_t i = 0; i < kHardNumbers.size(); ++i) {
    const auto f = splitFields(lines[i + 1]);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(std::strtod(f[0].c_str(), nullptr), static_cast<double>(i));
    // bit-exact round trip
    EXPECT_EQ(std::strtod(f[1].c_str(), nullptr), kHardNumbers[i]) << f[1];
  }
  EXPECT_EQ(lines.back(), "99,nan");
}

TEST(Writers, TrajectoryCsvRejectsARaggedTable) {
  Table t;
  t.columns = {"a", "b"};
  t.values = {1.0, 2.0, 3.0};
  EXPECT_THROW(writeTrajectoryCsv((scratch("ragged") / "t.csv").string(), t), std::invalid_argument);
}

TEST(Writers, AtomicWriteCreatesFoldersAndLeavesNoTemporaryFiles) {
  const fs::path dir = scratch("atomic");
  const fs::path path = dir / "a" / "b" / "file.txt";
  writeFileAtomic(path.string(), "first");
  writeFileAtomic(path.string(), "second, longer");
  EXPECT_EQ(slurp(path), "second, longer");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(path.parent_path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "file.txt");
  }
  EXPECT_EQ(entries, 1);
}

TEST(Writers, AtomicWriteFailureLeavesTheOldFileAndNamesThePath) {
  const fs::path dir = scratch("atomic_fail");
  // a folder where the file should go: rename fails, nothing is clobbered
  const fs::path blocked = dir / "summary.json";
  fs::create_directories(blocked / "inside");
  try {
    writeFileAtomic(blocked.string(), "x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(blocked / "inside"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
}

// A scenario, its system and a made-up result, for summary.json.
struct Fixture {
  Scenario scenario;
  std::unique_ptr<System> system;
  RunResult result;
};

Fixture makeFixture(bool completed) {
  Fixture f;
  f.scenario = parseScenario(
      "name: \"123\"\nrobot: {links: 3, link_length: [0.1, 0.2, 0.3], link_mass: 0.2}\n"
      "integrator: {method: dormand_prince, dt: 1.0e-3}\nrun: {duration: 2}\n",
      "w.yaml");
  f.system = buildSystem(f.scenario);
  RunResult& r = f.result;
  r.completed = completed;
  r.failure = completed ? "" : "run diverged at t = 1.5 s: q of link1 = nan";
  r.failure_time = 1.5;
  r.steps = 1234;
  r.evaluations = 7000;
  r.rejected = 12;
  r.wall_time_s = 0.25;
  r.trajectory.columns = {"time_s"};
  r.trajectory.values = {0.0, 1.0};
  Metrics& m = r.metrics;
  m.duration_s = 2.0;
  m.com_start_m = Vec2(0.1, 0.2);
  m.com_end_m = Vec2(0.4, 0.6);
  m.com_displacement_m = 0.5;
  m.forward_direction = Vec2(0.6, 0.8);
  m.forward_distance_m = 0.5;
  m.average_speed_m_per_s = 0.25;
  m.forward_velocity_m_per_s = 0.25;
  m.energy_abs_J = 1.0 / 3.0;
  m.energy_net_J = 0.2;
  m.average_power_W = 1.0 / 6.0;
  m.gait_cycles = 0;
  m.energy_per_distance_J_per_m = std::numeric_limits<double>::infinity();
  m.cost_of_transport = 0.1;
  m.mean_square_torque_N2m2 = 0.01;
  m.mean_normal_slip_m_per_s = 0.02;
  m.normal_slip_distance_m = 0.04;
  m.locomotive_efficiency = 12.5;
  return f;
}

TEST(Writers, SummaryJsonHasTheDocumentedFields) {
  const Fixture f = makeFixture(true);
  const fs::path path = scratch("summary") / "summary.json";
  writeSummaryJson(path.string(), f.scenario, *f.system, f.result);
  const auto j = nlohmann::json::parse(slurp(path));
  for (const char* key : {"snakesim_version", "scenario_name", "scenario_file", "completed", "failure", "failure_time_s",
                          "metrics", "model", "integrator", "wall_time_s", "scenario", "scenario_yaml"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["scenario_name"], "123");
  EXPECT_EQ(j["scenario_file"], "w.yaml");
  EXPECT_EQ(j["completed"], true);
  EXPECT_EQ(j["failure"], "");
  EXPECT_TRUE(j["failure_time_s"].is_null());
  // metrics, full precision; a non-finite one and an absent optional are null
  const auto& m = j["metrics"];
  EXPECT_EQ(m["energy_abs_J"].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(m["average_power_W"].get<double>(), 1.0 / 6.0);
  EXPECT_EQ(m["com_end_m"], nlohmann::json::array({0.4, 0.6}));
  EXPECT_EQ(m["forward_direction"], nlohmann::json::array({0.6, 0.8}));
  EXPECT_TRUE(m["energy_per_distance_J_per_m"].is_null());
  EXPECT_TRUE(m["average_power_cycles_W"].is_null());
  EXPECT_TRUE(m["power_last_cycle_W"].is_null());
  EXPECT_EQ(m["locomotive_efficiency"].get<double>(), 12.5);
  for (const auto& [name, value] : numericMetrics(f.result.metrics)) EXPECT_TRUE(m.contains(name)) << name;
  // the model as built
  const auto& model = j["model"];
  EXPECT_EQ(model["plane"], "horizontal");
  EXPECT_EQ(model["links"], 3);
  EXPECT_EQ(model["link_length_m"], nlohmann::json::array({0.1, 0.2, 0.3}));
  EXPECT_EQ(model["link_mass_kg"], nlohmann::json::array({0.2, 0.2, 0.2}));
  EXPECT_NEAR(model["total_mass_kg"].get<double>(), 0.6, 1e-15);
  EXPECT_NEAR(model["total_length_m"].get<double>(), 0.6, 1e-15);
  EXPECT_EQ(j["integrator"]["method"], "dormand_prince");
  EXPECT_EQ(j["integrator"]["dt_s"].get<double>(), 1e-3);
  EXPECT_EQ(j["integrator"]["steps"], 1234);
  EXPECT_EQ(j["integrator"]["evaluations"], 7000);
  EXPECT_EQ(j["integrator"]["rejected"], 12);
  EXPECT_EQ(j["wall_time_s"].get<double>(), 0.25);
  // the resolved scenario: numbers as numbers, names as text
  EXPECT_EQ(j["scenario"]["name"], "123");
  EXPECT_EQ(j["scenario"]["robot"]["links"], 3);
  EXPECT_EQ(j["scenario"]["robot"]["link_length"], nlohmann::json::array({0.1, 0.2, 0.3}));
  EXPECT_EQ(j["scenario"]["robot"]["link_inertia"], "rod");
  EXPECT_EQ(j["scenario"]["integrator"]["dt"].get<double>(), 1e-3);
  EXPECT_EQ(j["scenario_yaml"], resolvedYaml(f.scenario));
  // the YAML text loads back to the same scenario
  EXPECT_EQ(resolvedYaml(parseScenario(j["scenario_yaml"].get<std::string>(), "again.yaml")), resolvedYaml(f.scenario));
}

TEST(Writers, SummaryJsonOfAnIncompleteRun) {
  const Fixture f = makeFixture(false);
  const auto j = nlohmann::json::parse(summaryJson(f.scenario, *f.system, f.result).dump());
  EXPECT_EQ(j["completed"], false);
  EXPECT_EQ(j["failure"], "run diverged at t = 1.5 s: q of link1 = nan");
  EXPECT_EQ(j["failure_time_s"].get<double>(), 1.5);
}

TEST(Writers, NumericMetricsMatchTheJsonValues) {
  const Fixture f = makeFixture(true);
  const auto j = metricsJson(f.result.metrics);
  const auto nm = numericMetrics(f.result.metrics);
  EXPECT_EQ(nm.size(), 27u);  // the metric list of docs/output_formats.md
  for (const auto& [name, value] : nm) {
    ASSERT_TRUE(j.contains(name)) << name;
    if (j[name].is_null()) EXPECT_FALSE(std::isfinite(value)) << name;
    else EXPECT_EQ(j[name].get<double>(), value) << name;
  }
}

}  // namespace
}  // namespace snakesim

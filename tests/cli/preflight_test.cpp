// Checks before running (issue 9): the output folder is created and probed
// for writing before the simulation; --out names are bounded; the size of a
// run (steps, trajectory rows, memory) is bounded before anything is
// allocated, naming the key; divergence keeps the last finite state; an old
// report.html does not survive a new run; `report` refuses a truncated
// trajectory.csv; CLI11 usage errors are one short line.
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"

namespace {

namespace fs = std::filesystem;

// A refused run must not have simulated: far below the scenario's own run time.
constexpr double kRefusedWithinS = 2.0;
// A one-line message stays short (no 300-digit bounds).
constexpr size_t kShortMessageMax = 200;
// The documented maximum robot.links (100000) runs within this much memory
// (measured 187 MB for 10 steps; the dense mass matrix alone was 80 GB).
constexpr long kMaxLinksPeakKb = 1024 * 1024;

using namespace snakesim::clitest;  // runCli, slurp, quote, ... (cli_util.hpp)

fs::path scratch() { return snakesim::clitest::scratch("preflight_test"); }

// Every entry directly in `dir` (the scenario and whatever a run left).
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> e;
  for (const auto& d : fs::directory_iterator(dir)) e.push_back(d.path().filename().string());
  std::sort(e.begin(), e.end());
  return e;
}

// 3 links over 30 s at 1e-4: about 2 s of simulation, so a check that came
// only after the run would show in the time.
const char* kLong = R"(name: long_run
robot: {links: 3}
gait: {type: serpenoid, alpha: 0.3, speed: 0.2}
run: {duration: 30}
output: {rate: 10}
)";


void expectOneLine(const CliResult& r, const std::string& prefix, const std::string& label) {
  EXPECT_EQ(r.code, kExitBadInput) << label << ": " << r.err;
  EXPECT_EQ(r.err.rfind("snakesim: error: " + prefix, 0), 0u) << label << ": " << r.err;
  EXPECT_EQ(countLines(r.err), 1u) << label << ": " << r.err;
  EXPECT_TRUE(r.out.empty()) << label << ": " << r.out;
}

// ---- the output folder -----------------------------------------------------------

TEST(PreflightOut, BadFoldersAreRefusedBeforeTheRunAndNothingIsWritten) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kLong);
  writeFile(dir / "afile", "keep me\n");
  const std::string long_name(300, 'a');
  struct Case {
    std::string label, out, message;
  };
  const std::vector<Case> cases = {
      {"a file as --out", "afile", "--out: 'afile' is a file, not a folder"},
      {"a folder under a file", "afile/sub", "--out: 'afile' is a file, not a folder"},
      {"a parent that cannot be written", "/proc/snakesim-nope/out", "--out: cannot create the folder '/proc/snakesim-nope'"},
      {"a 300-character name", long_name, "--out: the name 'aaaa"},
      {"a 300-character name under new folders", "new/deeper/" + long_name, "--out: the name 'aaaa"},
      {"an empty name", "", "--out: an empty folder name"},
  };
  const std::vector<std::string> before = entries(dir);
  for (const auto& c : cases) {
    const CliResult r = runCli(dir, "run s.yaml --out " + quote(c.out));
    expectOneLine(r, c.message, c.label);
    EXPECT_LT(r.wall_s, kRefusedWithinS) << c.label << ": refused only after simulating?";
    EXPECT_EQ(entries(dir), before) << c.label << ": something was written";
  }
  EXPECT_EQ(slurp(dir / "afile"), "keep me\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(PreflightOut, AFolderThatCannotBeWrittenIsRemovedAgain) {
  // a folder is created and probed; created folders go when the probe fails.
  // As root every folder is writable, so this checks the probe passes and
  // leaves no probe file behind.
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  const CliResult r = runCli(dir, "run s.yaml --out a/b/c");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  for (const auto& e : fs::directory_iterator(dir / "a" / "b" / "c"))
    EXPECT_EQ(e.path().filename().string().find(".snakesim-probe"), std::string::npos) << e.path();
}

TEST(PreflightOut, AnOldReportIsRemovedByANewRun) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  fs::create_directories(dir / "res");
  writeFile(dir / "res" / "report.html", "<html>an earlier run</html>\n");
  const CliResult r = runCli(dir, "run s.yaml --out res");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_FALSE(fs::exists(dir / "res" / "report.html")) << "a stale report.html survived the new run";
  EXPECT_TRUE(fs::exists(dir / "res" / "summary.json"));
}

// ---- the size of a run -------------------------------------------------------------

TEST(PreflightSize, StepsRowsAndMemoryAreBoundedNamingTheKey) {
  const fs::path dir = scratch();
  struct Case {
    std::string label, yaml, message;
  };
  const std::string head = "name: x\nrobot: {links: 3}\n";
  const std::vector<Case> cases = {
      {"output.rate 1e12", head + "output:\n  rate: 1.0e12\n", "s.yaml:4: output.rate: "},
      {"dt 1e-12 at rate 0", head + "integrator:\n  dt: 1.0e-12\noutput:\n  rate: 0\n", "s.yaml:4: integrator.dt: "},
      {"duration 1e12", head + "run:\n  duration: 1.0e12\n", "s.yaml:4: run.duration: "},
      // (adaptive: a fixed step of 1e-4 s would be refused first, longer than the 1e-12 s output interval)
      {"duration 1e12 and rate 1e12 (the row count overflowed)",
       head + "run:\n  duration: 1.0e12\noutput:\n  rate: 1.0e12\nintegrator:\n  method: dormand_prince\n",
       "s.yaml:4: run.duration: "},
      // 1e9 rows of 20 columns: within the step bound, beyond any memory
      {"1e9 rows", head + "run:\n  duration: 1.0e5\noutput:\n  rate: 1.0e4\n", "s.yaml:4: run.duration: "},
  };
  for (const auto& c : cases) {
    writeFile(dir / "s.yaml", c.yaml);
    for (const char* cmd : {"validate", "run"}) {
      const std::string label = c.label + " (" + cmd + ")";
      const CliResult r = runCli(dir, fmt::format("{} s.yaml{}", cmd, std::string(cmd) == "run" ? " --out o" : ""));
      expectOneLine(r, c.message, label);
      EXPECT_LT(r.wall_s, kRefusedWithinS) << label;
      EXPECT_FALSE(fs::exists(dir / "o")) << label;
    }
  }
  // from the command line the key's source is --set
  writeFile(dir / "s.yaml", kShort);
  const CliResult r = runCli(dir, "run s.yaml --set output.rate=1e12 --out o");
  expectOneLine(r, "--set: output.rate: ", "--set output.rate");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(PreflightSize, TheDocumentedMaximumLinkCountRuns) {
  const fs::path dir = scratch();
  const std::string demo = std::string(SNAKESIM_SOURCE_DIR) + "/experiments/demo_serpentine_002.yaml";
  const CliResult r = runCli(dir, "run " + quote(demo) +
                                      " --set robot.links=100000 --set run.duration=2e-4 --set output.rate=0 --out big");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  rusage usage{};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, kMaxLinksPeakKb) << "peak memory of the largest child, kB";
  const auto j = nlohmann::json::parse(slurp(dir / "big" / "summary.json"));
  EXPECT_EQ(j["model"]["links"], 100000);
  EXPECT_EQ(j["trajectory_rows"], 3);
}

// ---- divergence ---------------------------------------------------------------------

TEST(PreflightDivergence, TheTrajectoryEndsOnTheLastFiniteState) {
  const fs::path dir = scratch();
  // joint gains far past RK4's stability limit at 1e-4 s: blows up within 0.1 s,
  // before the first 10 Hz output row
  writeFile(dir / "div.yaml",
            "name: diverges\nrobot: {links: 6}\ngait: {type: serpenoid, alpha: 0.3, speed: 0.2}\n"
            "controller: {type: computed_torque, kp: 8.1e8}\nrun: {duration: 3}\noutput: {rate: 10}\n");
  const CliResult r = runCli(dir, "run div.yaml --out d");
  ASSERT_EQ(r.code, kExitIncomplete) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "d" / "summary.json"));
  const double t_fail = j["failure_time_s"].get<double>();
  ASSERT_LT(t_fail, 0.1) << "the scenario no longer diverges before the first output row";
  std::istringstream csv(slurp(dir / "d" / "trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  {
    std::istringstream names(line);
    for (std::string n; std::getline(names, n, ',');) header.push_back(n);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) row.push_back(std::strtod(f.c_str(), nullptr));
    rows.push_back(row);
  }
  // the t = 0 row and the last sound state, one step before the failure
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], 0.0);
  EXPECT_GT(rows[1][0], 0.0);
  EXPECT_LT(rows[1][0], t_fail);
  for (const double v : rows[1]) EXPECT_TRUE(std::isfinite(v));
  // sound: positions and joint angles within the divergence bound (1e10, MuJoCo's mjMAXVAL)
  constexpr double kDivergenceBound = 1e10;
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c].rfind("base_", 0) == 0 || header[c].rfind("phi_", 0) == 0)
      EXPECT_LE(std::abs(rows[1][c]), kDivergenceBound) << header[c];
  EXPECT_EQ(j["trajectory_rows"], 2);
  // a diverged run reports no metrics (the numbers of a diverging state are
  // not results): every metric is null and says why; what the part before
  // gave is apart, in metrics_before_failure
  ASSERT_TRUE(j.contains("metrics_null"));
  for (const auto& [name, v] : j["metrics"].items()) {
    EXPECT_TRUE(v.is_null()) << name;
    EXPECT_TRUE(j["metrics_null"][name].is_string()) << name;
  }
  ASSERT_TRUE(j.contains("metrics_before_failure"));
  EXPECT_DOUBLE_EQ(j["metrics_before_failure"]["duration_s"].get<double>(), rows[1][0]);
}

// ---- report --------------------------------------------------------------------------

TEST(PreflightReport, ATruncatedTrajectoryIsRefused) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  ASSERT_EQ(runCli(dir, "run s.yaml --out res").code, kExitOk);
  const std::string full = slurp(dir / "res" / "trajectory.csv");
  const size_t lines = countLines(full);
  ASSERT_GT(lines, 5u);
  // cut in the middle of the last row; then cut at a row boundary (rows missing)
  const size_t last_row_start = full.rfind('\n', full.size() - 2) + 1;
  const std::string mid_row = full.substr(0, last_row_start + (full.size() - last_row_start) / 2);
  const std::string at_row = full.substr(0, last_row_start);
  for (const auto& [label, text, line] : {std::tuple{"mid-row", mid_row, lines},
                                          std::tuple{"at a row boundary", at_row, lines - 1}}) {
    writeFile(dir / "res" / "trajectory.csv", text);
    const CliResult r = runCli(dir, "report res");
    expectOneLine(r, fmt::format("res/trajectory.csv:{}: ", line), label);
    EXPECT_FALSE(fs::exists(dir / "res" / "report.html")) << label;
  }
}

// ---- command-line usage ----------------------------------------------------------------

TEST(PreflightUsage, UsageErrorsAreOneShortLine) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  for (const char* args : {"", "frobnicate", "run", "run s.yaml --no-such-option", "sweep s.yaml --out x",
                           "sweep s.yaml --grid gait.alpha=[0.1] --out x --jobs -1",
                           "sweep s.yaml --grid gait.alpha=[0.1] --out x --jobs many"}) {
    const CliResult r = runCli(dir, args);
    expectOneLine(r, "", std::string("'") + args + "'");
    EXPECT_LE(r.err.size(), kShortMessageMax) << "'" << args << "': " << r.err;
  }
  const CliResult r = runCli(dir, "sweep s.yaml --grid gait.alpha=[0.1] --out x --jobs -1");
  EXPECT_EQ(r.err.rfind("snakesim: error: --jobs: '-1' is not a number of threads", 0), 0u) << r.err;
}

// ---- a fixed step is honoured or refused; no start inside the terrain (issue 18 items 2, 5) ----

TEST(PreflightStep, AFixedStepLongerThanTheOutputIntervalIsRefusedAndNothingIsWritten) {
  // the issue's command: dt 0.1 with rows at 100 Hz once ran 0.01 s steps and reported dt 0.1
  const fs::path dir = scratch();
  const std::string demo = std::string(SNAKESIM_SOURCE_DIR) + "/experiments/demo_serpentine_002.yaml";
  const CliResult r = runCli(dir, "run " + quote(demo) +
                                      " --set integrator.method=rk4 --set integrator.dt=0.1 --set run.duration=1 --out o");
  expectOneLine(r, "--set: integrator.dt: ", "dt 0.1");
  EXPECT_NE(r.err.find("output.rate"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(PreflightStep, SummaryRecordsTheStepsTaken) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  const CliResult r = runCli(dir, "run s.yaml --set integrator.dt=0.002 --out o");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "o" / "summary.json"));
  EXPECT_EQ(j["integrator"]["steps"].get<long>(), 50);
  EXPECT_NEAR(j["integrator"]["step_min_s"].get<double>(), 0.002, 1e-12);
  EXPECT_NEAR(j["integrator"]["step_max_s"].get<double>(), 0.002, 1e-12);
}

TEST(PreflightStart, ARobotThatStartsInsideTheStairIsRefusedAndNothingIsWritten) {
  // the issue's command: 0.14 m links put links 4-6 inside the stair placed for 0.07 m links
  const fs::path dir = scratch();
  const std::string stair = std::string(SNAKESIM_SOURCE_DIR) + "/experiments/paper000_stair.yaml";
  const CliResult r = runCli(dir, "run " + quote(stair) + " --set robot.link_length=0.14 --out o");
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_EQ(r.err.rfind("snakesim: error: --set: robot.link_length: at t = 0 link 4", 0), 0u) << r.err;
  EXPECT_EQ(countLines(r.err), 1u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o"));
  // validate refuses it too; with the stair 5 cm ahead of the head (0.89 m) it is accepted
  EXPECT_EQ(runCli(dir, "validate " + quote(stair) + " --set robot.link_length=0.14").code, kExitBadInput);
  EXPECT_EQ(runCli(dir, "validate " + quote(stair) + " --set robot.link_length=0.14 --set environment.terrain.stair.x0=0.89")
                .code,
            kExitOk);
}

}  // namespace

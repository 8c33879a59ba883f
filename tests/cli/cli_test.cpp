// The snakesim program itself (SNAKESIM_BINARY): exit codes, the one-line
// bad-input messages on stderr, validate, a short real run, a sweep, and a
// divergent run (exit 3, completed: false).
#include <sys/wait.h>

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


using namespace snakesim::clitest;  // runCli, slurp, quote, ... (cli_util.hpp)

fs::path scratch() { return snakesim::clitest::scratch("cli_test"); }


// ---- bad input: exit 2 and one message "snakesim: error: FILE:LINE: KEY: ..." ----

struct BadCli {
  const char* label;
  const char* yaml;     // the scenario file (bad.yaml)
  const char* extra;    // extra arguments
  const char* message;  // stderr must start with "snakesim: error: " + this
};

const std::vector<BadCli> kBad = {
    {"unknown key", "name: x\nrobot:\n  lnks: 3\n", "", "bad.yaml:3: robot.lnks: unknown key"},
    {"wrong type", "name: x\nrobot:\n  links: many\n", "", "bad.yaml:3: robot.links: expected an integer"},
    {"zero mass", "name: x\nrobot:\n  link_mass: 0\n", "", "bad.yaml:3: robot.link_mass: must be > 0"},
    {"negative length", "name: x\nrobot:\n  link_length: -0.1\n", "", "bad.yaml:3: robot.link_length: must be > 0"},
    {"N < 2", "name: x\nrobot:\n  links: 1\n", "", "bad.yaml:3: robot.links: must be an integer from 2"},
    {"dt <= 0", "name: x\nintegrator:\n  dt: 0\n", "", "bad.yaml:3: integrator.dt: must be > 0"},
    {"negative friction", "name: x\nenvironment:\n  ground:\n    mu_n: -1\n", "",
     "bad.yaml:4: environment.ground.mu_n: must be >= 0"},
    {"duration <= 0", "name: x\nrun:\n  duration: 0\n", "", "bad.yaml:3: run.duration: must be > 0"},
    {"rate < 0", "name: x\noutput:\n  rate: -5\n", "", "bad.yaml:3: output.rate: must be >= 0"},
    {"unknown enum", "name: x\nintegrator:\n  method: euler\n", "", "bad.yaml:3: integrator.method: unknown value"},
    {"list length", "name: x\nrobot:\n  links: 3\n  link_mass: [1, 2]\n", "",
     "bad.yaml:4: robot.link_mass: expected 3 values"},
    {"YAML syntax", "name: x\nrobot: {links: 3\n", "", "bad.yaml:3: YAML syntax error"},
    {"vertical plane friction", "name: x\nrobot:\n  plane: vertical\n", "", "bad.yaml:3: robot.plane: ground friction"},
    {"--set unknown key", "name: x\n", "--set robot.lnks=3", "--set: robot.lnks: unknown key"},
    {"--set bad value", "name: x\n", "--set run.duration=-1", "--set: run.duration: must be > 0"},
    {"--set malformed", "name: x\n", "--set run.duration", "--set: run.duration: expected key.path=value"},
};

TEST(CliBadInput, ValidateAndRunExitTwoWithOneMessage) {
  const fs::path dir = scratch();
  for (const auto& c : kBad) {
    writeFile(dir / "bad.yaml", c.yaml);
    for (const char* cmd : {"validate", "run"}) {
      const std::string out = std::string(cmd) == "run" ? fmt::format("--out out_{}", cmd) : "";
      const CliResult r = runCli(dir, fmt::format("{} bad.yaml {} {}", cmd, c.extra, out));
      EXPECT_EQ(r.code, kExitBadInput) << c.label << " (" << cmd << "): " << r.err;
      EXPECT_EQ(r.err.rfind(std::string("snakesim: error: ") + c.message, 0), 0u)
          << c.label << " (" << cmd << "): " << r.err;
      EXPECT_EQ(countLines(r.err), 1u) << c.label << ": exactly one message: " << r.err;
      EXPECT_TRUE(r.out.empty()) << c.label << ": " << r.out;
      // nothing ran, nothing was written
      EXPECT_FALSE(fs::exists(dir / fmt::format("out_{}", cmd))) << c.label;
    }
  }
}

TEST(CliBadInput, MissingFile) {
  const fs::path dir = scratch();
  const CliResult r = runCli(dir, "run nope.yaml");
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "snakesim: error: nope.yaml: cannot open the scenario file: no such file\n");
}

TEST(CliBadInput, BadCommandLinesAreBadInput) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  for (const char* args : {"", "frobnicate", "run", "run ok.yaml --no-such-option", "sweep ok.yaml --out x",
                           "sweep ok.yaml --grid gait.alpha=[0.1] --out x --jobs -1"}) {
    const CliResult r = runCli(dir, args);
    EXPECT_EQ(r.code, kExitBadInput) << "'" << args << "': " << r.err;
    EXPECT_EQ(r.err.rfind("snakesim: error: ", 0), 0u) << "'" << args << "': " << r.err;
  }
}

TEST(CliBadInput, BadGridIsBadInputBeforeAnyCaseRuns) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  CliResult r = runCli(dir, "sweep ok.yaml --grid gait.alpha=0.1:0.3:0 --out sw");
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_EQ(r.err.rfind("snakesim: error: --grid: gait.alpha: step must not be 0", 0), 0u) << r.err;
  // one bad case among good ones: nothing runs
  r = runCli(dir, "sweep ok.yaml --grid 'robot.links=[3, 1]' --out sw");
  EXPECT_EQ(r.code, kExitBadInput) << r.err;
  EXPECT_EQ(r.err.rfind("snakesim: error: --grid: robot.links: must be an integer from 2", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "sw" / "results.csv"));
}

// ---- validate ----------------------------------------------------------------------

TEST(CliValidate, PrintsOkAndExitsZero) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  const CliResult r = runCli(dir, "validate ok.yaml --set robot.links=5");
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out.rfind("ok: short_run (5 links, ", 0), 0u) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));  // nothing ran
}

TEST(CliValidate, EveryExperimentFileIsValid) {
  const fs::path dir = scratch();
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SNAKESIM_SOURCE_DIR) / "experiments")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const CliResult r = runCli(dir, "validate " + quote(e.path().string()));
    EXPECT_EQ(r.code, kExitOk) << e.path() << ": " << r.err;
    EXPECT_EQ(r.out.rfind("ok: " + e.path().stem().string() + " (", 0), 0u) << r.out;
  }
  EXPECT_GE(files, 6);
}

// ---- run ---------------------------------------------------------------------------

TEST(CliRun, WritesTrajectoryAndSummary) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  const CliResult r = runCli(dir, "run ok.yaml --out result --set gait.alpha=0.4");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("forward velocity"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("energy per distance"), std::string::npos) << r.out;
  // 0.1 s at 100 Hz: a header and rows at t = 0, 0.01, ..., 0.1
  const std::string csv = slurp(dir / "result" / "trajectory.csv");
  EXPECT_EQ(countLines(csv), 1u + 11u);
  EXPECT_EQ(csv.rfind("time_s,base_x_m,base_y_m,base_heading_rad,", 0), 0u);
  const auto j = nlohmann::json::parse(slurp(dir / "result" / "summary.json"));
  EXPECT_EQ(j["completed"], true);
  EXPECT_EQ(j["scenario_name"], "short_run");
  EXPECT_EQ(j["scenario_file"], "ok.yaml");
  EXPECT_EQ(j["scenario"]["gait"]["alpha"].get<double>(), 0.4);
  EXPECT_EQ(j["model"]["links"], 3);
  EXPECT_NEAR(j["metrics"]["duration_s"].get<double>(), 0.1, 1e-9);
  EXPECT_GT(j["integrator"]["steps"].get<long>(), 0);
  // no temporary files left behind
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "result")) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST(CliRun, DefaultOutputFolderIsOutSlashName) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  const CliResult r = runCli(dir, "run ok.yaml");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "short_run" / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "short_run" / "summary.json"));
}

TEST(CliRun, DivergenceExitsThreeAndMarksTheSummary) {
  const fs::path dir = scratch();
  // viscous friction of 1e5 1/s with a 1 ms RK4 step: unstable, blows up in a few steps
  writeFile(dir / "div.yaml",
            "name: diverges\nrobot: {links: 3}\nenvironment: {ground: {model: viscous, c_t: 1.0e5, c_n: 1.0e5}}\n"
            "gait: {type: serpenoid, alpha: 0.3, speed: 0.2}\nintegrator: {dt: 1.0e-3}\nrun: {duration: 1}\n");
  const CliResult r = runCli(dir, "run div.yaml --out d");
  EXPECT_EQ(r.code, kExitIncomplete) << r.err;
  EXPECT_NE(r.err.find("snakesim: error: the run did not complete: run diverged at t = "), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "d" / "summary.json"));
  EXPECT_EQ(j["completed"], false);
  EXPECT_NE(j["failure"].get<std::string>().find("diverged"), std::string::npos);
  ASSERT_TRUE(j["failure_time_s"].is_number());
  EXPECT_LT(j["failure_time_s"].get<double>(), 1.0);
  // what it had is written: the header and at least the first row
  EXPECT_GE(countLines(slurp(dir / "d" / "trajectory.csv")), 2u);
}

// ---- sweep, report, version -----------------------------------------------------------

TEST(CliSweep, RunsTheGridAndWritesResults) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  const CliResult r = runCli(dir, "sweep ok.yaml --grid gait.alpha=0.2:0.3:0.1 --grid 'robot.links=[3]' --set run.duration=0.05 "
                            "--out sw --jobs 2 --keep-cases");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("sweep: 2 cases, 2 completed, 0 failed"), std::string::npos) << r.out;
  const std::string csv = slurp(dir / "sw" / "results.csv");
  EXPECT_EQ(countLines(csv), 3u);
  EXPECT_EQ(csv.rfind("case,gait.alpha,robot.links,completed,", 0), 0u) << csv;
  EXPECT_TRUE(fs::exists(dir / "sw" / "sweep.json"));
  EXPECT_TRUE(fs::exists(dir / "sw" / "cases" / "case_0001" / "summary.json"));
}

TEST(CliReport, WritesTheReportOrSaysWhy) {
  const fs::path dir = scratch();
  writeFile(dir / "ok.yaml", kShort);
  ASSERT_EQ(runCli(dir, "run ok.yaml --out res").code, kExitOk);
  const CliResult r = runCli(dir, "report res");
  if (r.code == kExitOk) {
    EXPECT_TRUE(fs::exists(dir / "res" / "report.html"));
  } else {
    EXPECT_EQ(r.code, kExitError);
    EXPECT_EQ(r.err.rfind("snakesim: error: ", 0), 0u) << r.err;
  }
  const CliResult missing = runCli(dir, "report no_such_dir");
  EXPECT_EQ(missing.code, kExitError) << missing.err;
  EXPECT_EQ(missing.err.rfind("snakesim: error: ", 0), 0u) << missing.err;
}

TEST(Cli, VersionAndHelpExitZero) {
  const fs::path dir = scratch();
  CliResult r = runCli(dir, "--version");
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("0."), std::string::npos) << r.out;
  r = runCli(dir, "--help");
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("sweep"), std::string::npos) << r.out;
}

}  // namespace

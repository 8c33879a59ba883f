// snakesim: the command-line program. Parse the command line, hand the work
// to io/ (scenarios, files) and studies/ (sweeps), report. No physics here.
//
// Exit codes: 0 ok; 1 other errors; 2 bad input (one message
// "snakesim: error: FILE:LINE: KEY: what is wrong"); 3 a run did not complete
// (its files are written, summary.json says completed: false).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "snakesim/io/output_folder.hpp"
#include "snakesim/io/scenario.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/sim/run_size.hpp"
#include "snakesim/studies/sweep.hpp"

#if __has_include("snakesim/io/report.hpp")
#include "snakesim/io/report.hpp"
#define SNAKESIM_HAS_REPORT 1
#else
#define SNAKESIM_HAS_REPORT 0
#endif

namespace {

using namespace snakesim;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitIncomplete = 3;

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::vector<Override> parseOverrides(const std::vector<std::string>& texts) {
  std::vector<Override> ovs;
  for (const auto& t : texts) ovs.push_back(parseOverride(t));
  return ovs;
}

// Where KEY (a.b.c) was given, for a message: "--set" when an override set
// it (or a section above it), else the scenario file and the key's line there
// (0 when the key is absent: its default applies).
InputError keyError(const Scenario& sc, const std::vector<Override>& ovs, const std::string& key,
                    const std::string& what) {
  for (auto it = ovs.rbegin(); it != ovs.rend(); ++it)
    if (it->key == key || key.rfind(it->key + ".", 0) == 0) return InputError(it->source, 0, key, what);
  int line = 0;
  try {
    YAML::Node n = YAML::LoadFile(sc.file);
    size_t start = 0;
    while (n && n.IsMap()) {
      const size_t dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
      for (auto kv = n.begin(); kv != n.end(); ++kv)
        if (kv->first.IsScalar() && kv->first.Scalar() == part) {
          line = kv->first.Mark().line + 1;
          n.reset(kv->second);
          break;
        }
      if (dot == std::string::npos || line == 0) break;
      start = dot + 1;
      if (!n.IsMap()) line = 0;
    }
  } catch (const std::exception&) {
    line = 0;  // the loader read it already; a second read that fails only loses the line
  }
  return InputError(sc.file, line, key, what);
}

// The run's size (steps, trajectory rows, memory) within bounds, before
// anything is allocated: InputError naming the key to change.
void checkSize(const Scenario& sc, const System& system, const std::vector<Override>& ovs) {
  if (const auto problem = checkRunSize(sc.run, sc.integrator, trajectoryColumns(system).size()))
    throw keyError(sc, ovs, problem->key, problem->what);
}

// DIR/report.html, when the report writer is built in.
void report(const std::string& dir) {
#if SNAKESIM_HAS_REPORT
  writeReport(dir);
  fmt::print("report: {}\n", (std::filesystem::path(dir) / "report.html").string());
#else
  (void)dir;
  throw std::runtime_error("this snakesim was built without the report writer (snakesim/io/report.hpp)");
#endif
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "n/a"; }

// The short summary of a run for people.
void printRunSummary(const Scenario& sc, const RunResult& rr, const std::string& dir) {
  const Metrics& m = rr.metrics;
  fmt::print("{}\n", describeScenario(sc));
  fmt::print("  {} {:.4g} s of {:.4g} s simulated in {:.3g} s ({} steps)\n",
             rr.completed ? "completed:" : "STOPPED:", m.duration_s, sc.run.duration, rr.wall_time_s, rr.steps);
  fmt::print("  forward velocity       {} m/s along [{}, {}]\n", number(m.forward_velocity_m_per_s),
             number(m.forward_direction.x()), number(m.forward_direction.y()));
  fmt::print("  average speed          {} m/s (CoM displacement {} m)\n", number(m.average_speed_m_per_s),
             number(m.com_displacement_m));
  fmt::print("  average power          {} W (absolute joint power)\n", number(m.average_power_W));
  fmt::print("  energy per distance    {} J/m (cost of transport {})\n", number(m.energy_per_distance_J_per_m),
             number(m.cost_of_transport));
  fmt::print("  locomotive efficiency  {} (normal slip {} m/s, mean square torque {} N^2 m^2)\n",
             number(m.locomotive_efficiency), number(m.mean_normal_slip_m_per_s), number(m.mean_square_torque_N2m2));
  fmt::print("  files: {}, {}\n", (std::filesystem::path(dir) / "trajectory.csv").string(),
             (std::filesystem::path(dir) / "summary.json").string());
}

int cmdRun(const std::string& file, const std::vector<std::string>& sets, std::string out, bool out_given,
           bool with_report) {
  // everything is checked before anything runs: the scenario, the run's size,
  // the output folder (created and probed for writing)
  if (out_given && out.empty())
    throw InputError("--out", 0, "", "an empty folder name (leave --out out for out/<scenario name>)");
  const auto ovs = parseOverrides(sets);
  const Scenario sc = loadScenario(file, ovs);
  if (out.empty()) out = (std::filesystem::path("out") / sc.name).string();
  const auto system = buildSystem(sc);
  checkSize(sc, *system, ovs);
  Data data = initialData(sc, *system);
  prepareOutputFolder(out, "--out");
  // a report of an earlier run in this folder would no longer match its files
  std::error_code ec;
  std::filesystem::remove(std::filesystem::path(out) / "report.html", ec);
  std::function<void(double)> progress;
  if (stderrIsTerminal())
    progress = [](double f) {
      std::fprintf(stderr, "\rrun: %3.0f%%", 100.0 * f);
      std::fflush(stderr);
    };
  const RunResult rr = runScenario(sc, *system, data, progress);  // io/scenario_water.hpp: full or control-oriented model
  if (progress) std::fprintf(stderr, "\r          \r");
  const std::filesystem::path dir(out);
  writeTrajectoryCsv((dir / "trajectory.csv").string(), rr.trajectory);
  writeSummaryJson((dir / "summary.json").string(), sc, *system, rr);
  printRunSummary(sc, rr, out);
  if (with_report) report(out);
  if (!rr.completed) {
    fmt::print(stderr, "snakesim: error: the run did not complete: {}; {} holds what it had (completed: false)\n",
               rr.failure, (dir / "summary.json").string());
    return kExitIncomplete;
  }
  return kExitOk;
}

int cmdValidate(const std::string& file, const std::vector<std::string>& sets) {
  const auto ovs = parseOverrides(sets);
  const Scenario sc = loadScenario(file, ovs);
  // building the system checks the model as well; nothing runs
  const auto system = buildSystem(sc);
  checkSize(sc, *system, ovs);
  fmt::print("ok: {}\n", describeScenario(sc));
  return kExitOk;
}

int cmdSweep(const std::string& file, const std::vector<std::string>& grids, const std::vector<std::string>& sets,
             const std::string& out, int jobs, bool keep_cases, bool with_report) {
  SweepOptions opt;
  opt.overrides = parseOverrides(sets);
  for (const auto& g : grids) opt.grid.push_back(parseGrid(g));
  opt.out_dir = out;
  opt.jobs = jobs;
  opt.keep_cases = keep_cases;
  opt.progress = stderrIsTerminal();
  const SweepResult res = runSweep(file, opt);
  const std::filesystem::path dir(out);
  fmt::print("sweep: {} cases, {} completed, {} failed, {:.3g} s; wrote {} and {}\n", res.cases.size(), res.completed,
             res.failed(), res.wall_time_s, (dir / "results.csv").string(), (dir / "sweep.json").string());
  for (size_t i = 0; i < res.cases.size(); ++i) {
    if (res.cases[i].completed) continue;
    std::string values;
    for (const auto& ov : res.case_values[i]) values += fmt::format("{}{}={}", values.empty() ? "" : " ", ov.key, ov.value);
    fmt::print(stderr, "snakesim: case {} ({}) did not complete: {}\n", i, values, res.cases[i].failure);
  }
  if (with_report) report(out);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"snakesim: simulator for planar snake robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", snakesimVersion());
  app.footer("Exit codes: 0 ok, 1 error, 2 bad input, 3 run did not complete. Keys: docs/scenario_format.md\n");

  std::string file, out;
  std::vector<std::string> sets, grids;
  bool with_report = false, keep_cases = false;
  int jobs = 0;
  auto add_sets = [&](CLI::App* cmd) {
    cmd->add_option("--set", sets, "override a scenario key: key.path=value (value as YAML); repeatable")
        ->type_name("KEY=VALUE")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };

  CLI::App* run = app.add_subcommand("run", "run a scenario: writes DIR/trajectory.csv and DIR/summary.json");
  run->add_option("scenario", file, "scenario file (YAML)")->required();
  add_sets(run);
  run->add_option("--out", out, "output folder (default: out/<scenario name>)");
  run->add_flag("--report", with_report, "also write DIR/report.html");

  CLI::App* sweep = app.add_subcommand("sweep", "run the cartesian product of grids in parallel");
  sweep->add_option("scenario", file, "scenario file (YAML)")->required();
  sweep->add_option("--grid", grids, "key.path=start:stop:step (stop included) or key.path=[v1,v2,...]; repeatable")
      ->type_name("KEY=GRID")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required();
  add_sets(sweep);
  sweep->add_option("--out", out, "output folder: results.csv, sweep.json")->required();
  sweep->add_option("--jobs", jobs, "threads (default: all cores)")
      ->check(CLI::Validator(
          [](std::string& v) {
            // a short message instead of CLI11's range up to the largest double
            try {
              size_t used = 0;
              const long n = std::stol(v, &used);
              if (used == v.size() && n >= 0) return std::string();
            } catch (const std::exception&) {
            }
            return "'" + v + "' is not a number of threads (0 = all cores, or 1, 2, ...)";
          },
          "N>=0"));
  sweep->add_flag("--keep-cases", keep_cases, "keep each case's files under DIR/cases/case_NNNN/");
  sweep->add_flag("--report", with_report, "also write DIR/report.html");

  CLI::App* validate = app.add_subcommand("validate", "check a scenario without running it");
  validate->add_option("scenario", file, "scenario file (YAML)")->required();
  add_sets(validate);

  std::string report_dir;
  CLI::App* report_cmd = app.add_subcommand("report", "write DIR/report.html for a run or sweep folder");
  report_cmd->add_option("dir", report_dir, "a run or sweep output folder")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // one line: CLI11's text (its own line breaks folded) and where usage is
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n' || c == '\r') c = ' ';
    while (!what.empty() && what.back() == ' ') what.pop_back();
    fmt::print(stderr, "snakesim: error: {} (see snakesim --help)\n", what);
    return kExitBadInput;
  }

  try {
    if (run->parsed()) return cmdRun(file, sets, out, run->get_option("--out")->count() > 0, with_report);
    if (sweep->parsed()) return cmdSweep(file, grids, sets, out, jobs, keep_cases, with_report);
    if (validate->parsed()) return cmdValidate(file, sets);
    if (report_cmd->parsed()) {
      report(report_dir);
      return kExitOk;
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitBadInput;
  }
#if SNAKESIM_HAS_REPORT
  catch (const TruncatedFile& e) {
    fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitBadInput;
  }
#endif
  catch (const std::exception& e) {
    fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitError;
  }
  return kExitError;
}

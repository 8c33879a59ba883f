// snakesim: the command-line program. Parse the command line, hand the work
// to io/ (scenarios, files) and studies/ (sweeps), report. No physics here.
//
// Exit codes: 0 ok; 1 other errors; 2 bad input (one message
// "snakesim: error: FILE:LINE: KEY: what is wrong"); 3 a run did not complete
// (its files are written, summary.json says completed: false).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "convergence_cmd.hpp"
#include "snakesim/actuators/muscle_fit.hpp"
#include "snakesim/io/mjcf.hpp"
#include "snakesim/io/output_folder.hpp"
#include "snakesim/io/progress.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"
#include "snakesim/sim/run_size.hpp"
#include "snakesim/studies/distributed.hpp"
#include "snakesim/studies/interrupt.hpp"
#include "snakesim/studies/search.hpp"
#include "snakesim/studies/sweep.hpp"
#include "snakesim/studies/taguchi_study.hpp"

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

// --progress and --progress-interval of every command that runs cases
// (CLI11 checks both; the checks here keep output() sound on its own)
struct ProgressArgs {
  std::string mode = "auto";
  double interval_s = kDefaultProgressIntervalS;
  ProgressOutput output() const {
    const auto m = progressModeByName(mode);
    if (!m) throw InputError("--progress", 0, mode, "unknown mode; one of auto, always, never");
    if (!(interval_s > 0.0) || !std::isfinite(interval_s))
      throw InputError("--progress-interval", 0, "",
                       fmt::format("{} s: the interval must be a number of seconds above 0", interval_s));
    return progressOutput(*m, interval_s, stderrIsTerminal());
  }
};
ProgressArgs g_progress;  // set by the command line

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
  if (!rr.completed) {
    // the numbers of a diverging state are not results (summary.json keeps them apart)
    fmt::print("  no metrics: the run stopped early (summary.json: metrics_before_failure)\n");
    fmt::print("  files: {}, {}\n", (std::filesystem::path(dir) / "trajectory.csv").string(),
               (std::filesystem::path(dir) / "summary.json").string());
    return;
  }
  fmt::print("  forward velocity       {} m/s along [{}, {}]\n", number(m.forward_velocity_m_per_s),
             number(m.forward_direction.x()), number(m.forward_direction.y()));
  fmt::print("  average speed          {} m/s (CoM displacement {} m)\n", number(m.average_speed_m_per_s),
             number(m.com_displacement_m));
  fmt::print("  average power          {} W (absolute joint power)\n", number(m.average_power_W));
  fmt::print("  energy per distance    {} J/m (cost of transport {})\n", number(m.energy_per_distance_J_per_m),
             number(m.cost_of_transport));
  fmt::print("  locomotive efficiency  {} (normal slip {} m/s, mean square torque {} N^2 m^2)\n",
             number(m.locomotive_efficiency), number(m.mean_normal_slip_m_per_s), number(m.mean_square_torque_N2m2));
  // only when they happened (docs/joint_limits.md)
  if (m.joint_limit_energy_J != 0.0) fmt::print("  joint stops took       {} J\n", number(m.joint_limit_energy_J));
  if (m.self_intersection_events.value_or(0) > 0)
    fmt::print("  SELF-INTERSECTION      {} times, {} s crossed (two non-adjacent links)\n", *m.self_intersection_events,
               number(m.self_intersection_time_s.value_or(0.0)));
  // a stair run (paper 000 sec. 4.2): climbed or where it got stuck
  if (!std::isnan(m.climbed))
    fmt::print("  stair                  {}\n",
               m.climbed == 1.0 ? fmt::format("climbed (tail past the far edge at t = {} s)", number(m.climb_time_s))
               : std::isnan(m.stuck_time_s) ? std::string("not climbed (still moving at the end)")
                                            : fmt::format("not climbed: stuck from t = {} s", number(m.stuck_time_s)));
  fmt::print("  files: {}, {}\n", (std::filesystem::path(dir) / "trajectory.csv").string(),
             (std::filesystem::path(dir) / "summary.json").string());
}

int cmdRun(const std::string& file, const std::vector<std::string>& sets, std::string out, bool out_given,
           bool with_report) {
  const ProgressOutput progress_output = g_progress.output();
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
  // the share simulated: redrawn on a terminal, a line per interval in a file (--progress)
  ProgressPrinter printer(progress_output);
  const auto wall0 = std::chrono::steady_clock::now();
  auto progress_line = [&](double f) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return fmt::format("run: {:3.0f}% ({:.4g} of {:.4g} s simulated, {} elapsed)", 100.0 * f, f * sc.run.duration,
                       sc.run.duration, clockText(elapsed));
  };
  double last_fraction = 0.0;
  std::function<void(double)> progress;
  if (progress_output.enabled())
    progress = [&](double f) {
      last_fraction = f;
      if (f < 1.0) printer.update(progress_line(f));  // the end is finish's line
    };
  const RunResult rr = runScenario(sc, *system, data, progress);  // sim/run_scenario.hpp: full or control-oriented model
  printer.finish(progress_line(last_fraction), /*clear=*/true);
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

// Fits paper 003 eqs 34-37 to a lab's measurements (actuators/muscle_fit.hpp).
int cmdFitMuscle(const std::string& csv, const std::string& out) {
  MuscleFitResult fit;
  try {
    fit = fitMuscleFile(csv, out);
  } catch (const MuscleFitError& e) {
    fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitBadInput;
  }
  fmt::print("fit-muscle: {} rows, {} force levels (paper 003 eqs 34-37, L in mm, P in kPa)\n", fit.rows,
             fit.levels.size());
  for (const auto& [name, e] : {std::pair{"two-stage", &fit.two_stage}, std::pair{"nonlinear", &fit.nonlinear}})
    fmt::print("  {:<10} a {:.5g} +- {:.2g}  b {:.5g} +- {:.2g}  c {:.5g} +- {:.2g}  d {:.5g} +- {:.2g}  "
               "RMSE {:.4g} N  NRMSE {:.2f} %\n",
               name, e->model.a, e->se_a, e->model.b, e->se_b, e->model.c, e->se_c, e->model.d, e->se_d, e->rmse_N,
               100.0 * e->nrmse);
  fmt::print("  files: {}, {}\n", (std::filesystem::path(out) / "muscle_fit.json").string(),
             (std::filesystem::path(out) / "muscle_fit.csv").string());
  return kExitOk;
}

int cmdValidate(const std::string& file, const std::vector<std::string>& sets, bool columns) {
  const auto ovs = parseOverrides(sets);
  const Scenario sc = loadScenario(file, ovs);
  // building the system checks the model and the initial state as well; nothing runs
  const auto system = buildSystem(sc);
  (void)initialData(sc, *system);
  checkSize(sc, *system, ovs);
  if (!columns) {
    fmt::print("ok: {}\n", describeScenario(sc));
    return kExitOk;
  }
  // the trajectory.csv header a run of it writes, one column a line (docs/output_formats.md is checked against it)
  const std::vector<std::string> names =
      sc.water.control_oriented ? controlOrientedSystem(sc).trajectoryColumns() : system->trajectoryColumns();
  for (const auto& n : names) fmt::print("{}\n", n);
  return kExitOk;
}

int cmdSweep(const std::string& file, const std::vector<std::string>& grids, const std::vector<std::string>& sets,
             const std::string& out, int jobs, bool keep_cases, bool with_report, FolderMode mode) {
  installStudyInterruptHandlers();
  SweepOptions opt;
  opt.folder_mode = mode;
  opt.overrides = parseOverrides(sets);
  for (const auto& g : grids) opt.grid.push_back(parseGrid(g));
  opt.out_dir = out;
  opt.jobs = jobs;
  opt.keep_cases = keep_cases;
  opt.progress = g_progress.output();
  const SweepResult res = runSweep(file, opt);
  const std::filesystem::path dir(out);
  fmt::print("sweep: {} cases, {} completed, {} failed{}, {:.3g} s; wrote {} and {}\n", res.cases.size(), res.completed,
             res.failed(), res.resumed ? fmt::format(" ({} read back by --resume)", res.resumed) : "", res.wall_time_s,
             (dir / "results.csv").string(), (dir / "sweep.json").string());
  for (size_t i = 0; i < res.cases.size(); ++i) {
    if (res.cases[i].completed) continue;
    std::string values;
    for (const auto& ov : res.case_values[i]) values += fmt::format("{}{}={}", values.empty() ? "" : " ", ov.key, ov.value);
    fmt::print(stderr, "snakesim: case {} ({}) did not complete: {}\n", i, values, res.cases[i].failure);
  }
  if (with_report) report(out);
  if (res.failed() > 0) {
    fmt::print(stderr, "snakesim: error: {} of {} cases did not complete (the failure column of {})\n",
               res.failed(), res.cases.size(), (dir / "results.csv").string());
    return kExitIncomplete;
  }
  return kExitOk;
}

// The robot as MuJoCo MJCF (io/mjcf.hpp); what MuJoCo cannot express goes to
// stderr as well as into the file's top comment.
int cmdExportMjcf(const std::string& file, const std::vector<std::string>& sets, const std::string& out) {
  const Scenario sc = loadScenario(file, parseOverrides(sets));
  const MjcfExport ex = exportMjcf(sc);
  try {
    saveMjcf(ex, out);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "snakesim: error: -o: {}\n", e.what());
    return kExitBadInput;
  }
  for (const auto& u : ex.unsupported) fmt::print(stderr, "snakesim: not in the MJCF: {}\n", u);
  fmt::print("wrote {} (MuJoCo MJCF of {}; {} features MuJoCo cannot express are listed at its top)\n", out, sc.name,
             ex.unsupported.size());
  return kExitOk;
}

struct TaguchiArgs {
  std::vector<std::string> factors;
  std::string response, goal = "smaller", array, pool;
  std::optional<double> target;
};

// The F or p cell of an ANOVA line that has none.
std::string fNone(const AnovaRow& r) {
  if (r.source == "error" || r.source == "total") return "";
  return r.pooled ? "pooled" : "n/a";
}

int cmdTaguchi(const std::string& file, const TaguchiArgs& a, const std::vector<std::string>& sets,
               const std::string& out, int jobs, FolderMode mode, bool with_report) {
  installStudyInterruptHandlers();
  TaguchiOptions opt;
  opt.overrides = parseOverrides(sets);
  for (const auto& f : a.factors) opt.factors.push_back(parseFactor(f));
  opt.response = a.response;
  opt.goal = a.goal == "larger" ? SnGoal::Larger : a.goal == "nominal" ? SnGoal::Nominal : SnGoal::Smaller;
  opt.target = a.target;
  opt.array = a.array;
  // --pool K1,K2: factor keys, comma separated
  if (!a.pool.empty()) {
    std::stringstream ss(a.pool);
    for (std::string k; std::getline(ss, k, ',');) {
      const size_t b = k.find_first_not_of(" \t"), e = k.find_last_not_of(" \t");
      if (b == std::string::npos) throw InputError("--pool", 0, a.pool, "an empty factor key; give K1,K2,...");
      opt.pool.push_back(k.substr(b, e - b + 1));
    }
  }
  opt.out_dir = out;
  opt.jobs = jobs;
  opt.progress = g_progress.output();
  opt.folder_mode = mode;
  const TaguchiResult res = runTaguchi(file, opt);
  const std::filesystem::path dir(out);
  fmt::print("taguchi: {} runs of {}, {} distinct case(s) simulated ({} completed, {} failed{}); wrote {}\n",
             res.array.runs(), res.array.name, res.design.cases(), res.run.completed, res.run.failed,
             res.run.resumed ? fmt::format(", {} read back by --resume", res.run.resumed) : "", (dir / "runs.csv").string());
  if (with_report) report(out);
  if (!res.analysed) {
    fmt::print(stderr, "snakesim: error: {}\n", res.analysis_note);
    return kExitIncomplete;
  }
  fmt::print("ANOVA of the S/N ratio (dB), {}-the-better on {}; {}\n", snGoalName(opt.goal), opt.response,
             res.anova_sn.pooled_note);
  fmt::print("  {:<24} {:>3} {:>12} {:>12} {:>12} {:>10} {:>8}\n", "source", "DF", "SS", "MS", "F", "p", "%");
  for (const auto& r : res.anova_sn.rows)
    fmt::print("  {:<24} {:>3} {:>12.6g} {:>12.6g} {:>12} {:>10} {:>8.4g}\n", r.source, r.df, r.ss, r.ms,
               r.f ? fmt::format("{:.6g}", *r.f) : fNone(r), r.p ? fmt::format("{:.3g}", *r.p) : fNone(r),
               r.contribution_percent);
  fmt::print("main effects (mean S/N per level, dB):\n");
  for (const auto& e : res.effects) {
    std::string levels;
    for (size_t l = 0; l < e.values.size(); ++l) levels += fmt::format("  {}: {:.4f}", e.values[l], e.mean_sn[l]);
    fmt::print("  {:<24}{}   (delta {:.4g}, rank {})\n", e.factor, levels, e.delta_sn, e.rank);
  }
  std::string best;
  for (size_t f = 0; f < opt.factors.size(); ++f)
    best += fmt::format("{}{}={}", best.empty() ? "" : " ", opt.factors[f].key, opt.factors[f].values[res.prediction.levels[f]]);
  fmt::print("optimum: {}\n  predicted S/N {:.4f} dB{}; confirmation run: {} {}, S/N {:.4f} dB (run 1: {}, {:.4f} dB)\n", best,
             res.prediction.predicted_sn,
             res.prediction.predicted_response_from_sn ? fmt::format(" ({} {:.6g})", opt.response, *res.prediction.predicted_response_from_sn) : "",
             opt.response, number(res.confirmed_response), res.confirmed_sn, number(res.response[0]), res.sn[0]);
  fmt::print("files: design.csv, runs.csv, anova.csv, main_effects.csv, optimum.json in {}\n", out);
  if (!res.confirmation.completed) {
    fmt::print(stderr, "snakesim: error: the confirmation run did not complete: {}\n", res.confirmation.failure);
    return kExitIncomplete;
  }
  return kExitOk;
}

struct SearchArgs {
  std::string key, bracket, maximise, minimise, method = "bobyqa";
  double tol = 1e-3;
  std::vector<std::string> keys, constraints;
  int budget = 100;
  unsigned long seed = 1;
};

// The common part of search and optimise: metric and direction, folder, --set.
SearchOptions searchOptions(const SearchArgs& a, const std::vector<std::string>& sets, const std::string& out,
                            FolderMode mode) {
  if (a.maximise.empty() == a.minimise.empty())
    throw InputError("--maximise", 0, "", "give one of --maximise METRIC or --minimise METRIC");
  SearchOptions o;
  o.overrides = parseOverrides(sets);
  o.maximise = !a.maximise.empty();
  o.metric = o.maximise ? a.maximise : a.minimise;
  o.out_dir = out;
  o.folder_mode = mode;
  o.progress = g_progress.output();
  return o;
}

void printBest(const SearchResult& res, const std::vector<std::string>& keys, const SearchOptions& o,
               const std::string& out, const std::string& summary) {
  const int m = metricIndex(o.metric, "--maximise");
  fmt::print("{} evaluations ({} read back by --resume, {} failed): {}\n", res.cases.size(), res.resumed, res.failed,
             res.stop_reason);
  // a best among failures is not a best of the whole box: say how many failed
  if (res.failed > 0)
    fmt::print(stderr, "snakesim: warning: {} of {} evaluations did not complete (the failure column of {}){}\n",
               res.failed, res.cases.size(), (std::filesystem::path(out) / "runs.csv").string(),
               res.best >= 0 ? fmt::format("; the best is the best of the {} that did", res.cases.size() - res.failed)
                             : std::string());
  if (res.best < 0) {
    fmt::print("no evaluation completed{}\n", o.constraints.empty() ? "" : " within the constraints");
    return;
  }
  std::string at;
  for (size_t i = 0; i < keys.size(); ++i) at += fmt::format("{}{}={}", at.empty() ? "" : " ", keys[i], formatNumber(res.points[res.best][i]));
  fmt::print("best: {} gives {} = {} (evaluation {})\n", at, o.metric, formatNumber(res.cases[res.best].metric_values[m]),
             res.best + 1);
  const std::filesystem::path dir(out);
  fmt::print("files: {}, {}, {}\n", (dir / "runs.csv").string(), (dir / summary).string(), (dir / "best.yaml").string());
}

int cmdSearch(const std::string& file, const SearchArgs& a, const std::vector<std::string>& sets, const std::string& out,
              FolderMode mode, bool with_report) {
  installStudyInterruptHandlers();
  SearchOptions o = searchOptions(a, sets, out, mode);
  o.key = parseOverride(a.key + "=0", "--key").key;
  const size_t comma = a.bracket.find(',');
  char* end = nullptr;
  bool ok = comma != std::string::npos;
  if (ok) {
    const std::string lo = a.bracket.substr(0, comma), hi = a.bracket.substr(comma + 1);
    o.bracket_lo = std::strtod(lo.c_str(), &end);
    ok = !lo.empty() && *end == '\0' && std::isfinite(o.bracket_lo);
    o.bracket_hi = std::strtod(hi.c_str(), &end);
    ok = ok && !hi.empty() && *end == '\0' && std::isfinite(o.bracket_hi);
  }
  if (!ok) throw InputError("--bracket", 0, "", fmt::format("expected a,b (two numbers); got '{}'", a.bracket));
  o.tol = a.tol;
  const SearchResult res = runGoldenSectionSearch(file, o);
  fmt::print("search: golden-section on {} in [{}, {}], tol {}\n", o.key, formatNumber(o.bracket_lo),
             formatNumber(o.bracket_hi), formatNumber(o.tol));
  printBest(res, {o.key}, o, out, "search.json");
  if (with_report) report(out);
  if (!res.bracketed) {
    fmt::print(stderr,
               "snakesim: error: --bracket: {},{} does not bracket an interior {} of {}: neither interior point beats "
               "both ends (the 4 evaluations are in {}); widen or move the bracket\n",
               formatNumber(o.bracket_lo), formatNumber(o.bracket_hi), o.maximise ? "maximum" : "minimum", o.metric,
               (std::filesystem::path(out) / "runs.csv").string());
    return kExitBadInput;
  }
  return res.best < 0 ? kExitIncomplete : kExitOk;
}

int cmdOptimise(const std::string& file, const SearchArgs& a, const std::vector<std::string>& sets,
                const std::string& out, FolderMode mode, bool with_report) {
  installStudyInterruptHandlers();
  SearchOptions o = searchOptions(a, sets, out, mode);
  const auto method = optimiseMethodByName(a.method);
  if (!method)
    throw InputError("--method", 0, a.method, "unknown method; one of bobyqa, neldermead, cobyla, crs2, isres");
  o.method = *method;
  for (const auto& k : a.keys) o.keys.push_back(parseKeyBounds(k));
  for (const auto& c : a.constraints) o.constraints.push_back(parseConstraint(c));
  o.budget = a.budget;
  o.seed = a.seed;
  const SearchResult res = runOptimisation(file, o);
  std::vector<std::string> keys;
  for (const auto& k : o.keys) keys.push_back(k.key);
  fmt::print("optimise: {} over {} key(s), budget {}, seed {}\n", optimiseMethodName(o.method), keys.size(), o.budget, o.seed);
  printBest(res, keys, o, out, "optimise.json");
  if (with_report) report(out);
  return res.best < 0 ? kExitIncomplete : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // under mpirun/srun: one rank 0 that writes and reports, the others run cases quietly
  initDistributed(&argc, &argv);
  struct Finalize {
    ~Finalize() { finalizeDistributed(); }
  } finalize;
  // (their errors still reach the terminal through a copy of stderr)
  const int worker_stderr = distributedRank() != 0 ? ::dup(STDERR_FILENO) : -1;
  if (distributedRank() != 0 && (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)))
    return kExitError;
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
  bool resume = false, force = false;
  auto add_folder_flags = [&](CLI::App* cmd) {
    auto* r = cmd->add_flag("--resume", resume, "continue the same study in a used DIR (finished cases are kept)");
    cmd->add_flag("--force", force, "remove the study files in a used DIR and start over")->excludes(r);
  };
  add_folder_flags(sweep);

  TaguchiArgs tg;
  CLI::App* taguchi = app.add_subcommand("taguchi", "Taguchi design: orthogonal array, S/N, ANOVA, optimum and its confirmation run");
  taguchi->add_option("scenario", file, "scenario file (YAML)")->required();
  taguchi->add_option("--factor", tg.factors, "key.path=v1,v2,... (2-4 levels); repeatable, in column order")
      ->type_name("KEY=LEVELS")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required();
  taguchi->add_option("--response", tg.response, "the metric analysed (a summary.json metric name)")->required();
  taguchi->add_option("--goal", tg.goal, "smaller | larger | nominal (the-better / the-best)")
      ->check(CLI::IsMember({"smaller", "larger", "nominal"}));
  taguchi->add_option("--target", tg.target, "the nominal response (with --goal nominal)");
  taguchi->add_option("--array", tg.array,
                      "force an array: L4 L8 'L8(4^1 2^4)' L9 L16 'L16(4^5)' 'L16(4^k 2^m)' L18 L27 L32");
  taguchi->add_option("--pool", tg.pool, "factor keys pooled into the ANOVA error, as K1,K2 (Taguchi pooling)");
  add_sets(taguchi);
  taguchi->add_option("--out", out, "output folder")->required();
  taguchi->add_option("--jobs", jobs, "threads (default: all cores)")->check(CLI::NonNegativeNumber);
  add_folder_flags(taguchi);
  taguchi->add_flag("--report", with_report, "also write DIR/report.html (main effects, ANOVA, optimum)");

  SearchArgs sa;
  auto add_direction = [&](CLI::App* cmd) {
    auto* mx = cmd->add_option("--maximise", sa.maximise, "the metric to maximise");
    cmd->add_option("--minimise", sa.minimise, "the metric to minimise")->excludes(mx);
  };
  CLI::App* search = app.add_subcommand("search", "golden-section search on one scalar key");
  search->add_option("scenario", file, "scenario file (YAML)")->required();
  search->add_option("--key", sa.key, "the scenario key searched")->required();
  search->add_option("--bracket", sa.bracket, "a,b: the interval searched")->required();
  add_direction(search);
  search->add_option("--tol", sa.tol, "stop when the bracket is narrower than this (default 1e-3)");
  add_sets(search);
  search->add_option("--out", out, "output folder: runs.csv, search.json, best.yaml")->required();
  add_folder_flags(search);
  search->add_flag("--report", with_report, "also write DIR/report.html");

  CLI::App* optimise_cmd = app.add_subcommand("optimise", "NLopt derivative-free optimisation over scenario keys");
  optimise_cmd->add_option("scenario", file, "scenario file (YAML)")->required();
  optimise_cmd->add_option("--method", sa.method, "bobyqa (default), neldermead, cobyla, crs2, isres");
  optimise_cmd->add_option("--key", sa.keys, "key.path=lower:upper; repeatable")
      ->type_name("KEY=LO:HI")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required();
  add_direction(optimise_cmd);
  optimise_cmd->add_option("--constraint", sa.constraints, "metric<=value or metric>=value (cobyla, isres); repeatable")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  optimise_cmd->add_option("--budget", sa.budget, "evaluations at most (default 100)");
  optimise_cmd->add_option("--seed", sa.seed, "seed of the stochastic methods (crs2, isres; default 1)");
  add_sets(optimise_cmd);
  optimise_cmd->add_option("--out", out, "output folder: runs.csv, optimise.json, best.yaml")->required();
  add_folder_flags(optimise_cmd);
  optimise_cmd->add_flag("--report", with_report, "also write DIR/report.html");

  // how each command that runs cases shows progress on stderr (io/progress.hpp)
  auto add_progress = [](CLI::App* cmd) {
    cmd->add_option("--progress", g_progress.mode,
                    "auto (default: redrawn on a terminal, a line every interval otherwise), always (lines, with the "
                    "start and the end), never")
        ->type_name("MODE")
        ->check(CLI::IsMember({"auto", "always", "never"}));
    cmd->add_option("--progress-interval", g_progress.interval_s,
                    "seconds between progress lines when they are lines (default 10)")
        ->type_name("S")
        ->check(CLI::PositiveNumber);
  };
  for (CLI::App* cmd : {run, sweep, taguchi, search, optimise_cmd}) add_progress(cmd);

  CLI::App* validate = app.add_subcommand("validate", "check a scenario without running it");
  validate->add_option("scenario", file, "scenario file (YAML)")->required();
  add_sets(validate);
  bool columns = false;
  validate->add_flag("--columns", columns, "print the trajectory.csv columns a run would write, one a line");

  bool markdown = false;
  CLI::App* keys = app.add_subcommand("keys", "list every scenario key from the schema (type, unit, default, meaning, source)");
  keys->add_flag("--markdown", markdown, "as the Markdown tables of docs/scenario_format.md");
  CLI::App* export_cmd = app.add_subcommand("export", "write the scenario's robot in another simulator's format");
  export_cmd->require_subcommand(1);
  CLI::App* export_mjcf = export_cmd->add_subcommand(
      "mjcf", "MuJoCo MJCF (docs/mjcf.md); what MuJoCo cannot express is listed on stderr and in the file");
  export_mjcf->add_option("scenario", file, "scenario file (YAML)")->required();
  export_mjcf->add_option("-o,--out", out, "output file, e.g. robot.xml")->required();
  add_sets(export_mjcf);

  std::string fit_csv;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit-muscle", "fit paper 003's muscle model (eqs 34-37) to force_N, pressure_Pa, length_m measurements");
  fit_cmd->add_option("data", fit_csv, "CSV with the columns force_N, pressure_Pa, length_m")->required();
  fit_cmd->add_option("--out", out, "output folder: muscle_fit.json, muscle_fit.csv")->required();

  cli::ConvergenceArgs conv;
  CLI::App* convergence_cmd = cli::addConvergenceCommand(app, conv);
  add_progress(convergence_cmd);

  std::string report_dir;
  CLI::App* report_cmd = app.add_subcommand("report", "write DIR/report.html for a run, sweep, taguchi, search or optimise folder");
  report_cmd->add_option("dir", report_dir, "a run or study output folder")->required();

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

  const FolderMode folder_mode = resume ? FolderMode::Resume : force ? FolderMode::Force : FolderMode::Fresh;
  const bool rank_0 = distributedRank() == 0;
  try {
    if (!rank_0) {
      // the other ranks run their share of the cases; rank 0 reports and sets the exit code
      if (sweep->parsed()) cmdSweep(file, grids, sets, out, jobs, keep_cases, false, folder_mode);
      if (taguchi->parsed()) cmdTaguchi(file, tg, sets, out, jobs, folder_mode, false);
      if (search->parsed()) cmdSearch(file, sa, sets, out, folder_mode, false);
      if (optimise_cmd->parsed()) cmdOptimise(file, sa, sets, out, folder_mode, false);
      return kExitOk;
    }
    if (run->parsed()) return cmdRun(file, sets, out, run->get_option("--out")->count() > 0, with_report);
    if (sweep->parsed()) return cmdSweep(file, grids, sets, out, jobs, keep_cases, with_report, folder_mode);
    if (validate->parsed()) return cmdValidate(file, sets, columns);
    if (keys->parsed()) {
      fmt::print("{}", scenarioKeysText(markdown));
      return kExitOk;
    }
    if (export_mjcf->parsed()) return cmdExportMjcf(file, sets, out);
    if (fit_cmd->parsed()) return cmdFitMuscle(fit_csv, out);
    if (taguchi->parsed()) return cmdTaguchi(file, tg, sets, out, jobs, folder_mode, with_report);
    if (search->parsed()) return cmdSearch(file, sa, sets, out, folder_mode, with_report);
    if (optimise_cmd->parsed()) return cmdOptimise(file, sa, sets, out, folder_mode, with_report);
    if (convergence_cmd->parsed()) return cli::runConvergenceCommand(conv, g_progress.output(), report);
    if (report_cmd->parsed()) {
      report(report_dir);
      return kExitOk;
    }
  } catch (const StudyRefusedOnRank0&) {
    return kExitBadInput;  // rank 0 says why
  } catch (const InputError& e) {
    if (rank_0) fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const StudyInterrupted& e) {
    fmt::print(stderr, "\nsnakesim: {}\n", e.what());
    return 128 + e.signalNumber();
  }
#if SNAKESIM_HAS_REPORT
  catch (const TruncatedFile& e) {
    fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitBadInput;
  }
#endif
  catch (const std::exception& e) {
    if (!rank_0) {
      const std::string line = fmt::format("snakesim (rank {}): error: {}\n", distributedRank(), e.what());
      if (::write(worker_stderr, line.data(), line.size()) < 0) return kExitError;
      return kExitError;
    }
    fmt::print(stderr, "snakesim: error: {}\n", e.what());
    return kExitError;
  }
  return kExitError;
}

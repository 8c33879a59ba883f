#include "snakesim/studies/convergence.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "snakesim/integrators/integrator.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/studies/distributed.hpp"
#include "snakesim/studies/interrupt.hpp"
#include "snakesim/studies/sweep.hpp"

namespace snakesim {

namespace {

using ojson = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMinRungs = 3;  // an observed order needs three rungs
constexpr int kMaxRungs = 10;

// CPU time of the calling thread (s)
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// the CPU clock at the start of the case this worker thread runs
thread_local double t_case_cpu_start = 0.0;

// a setting rounded to 12 significant digits (1e-4 / 10 is 1e-5, not 1.0000000000000001e-05)
double rounded(double v) { return std::strtod(fmt::format("{:.12g}", v).c_str(), nullptr); }

ojson numberOrNull(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }
double numberOf(const ojson& j) { return j.is_number() ? j.get<double>() : kNaN; }

// |a - b| where both are finite, else NaN
double absDiff(double a, double b) { return std::isfinite(a) && std::isfinite(b) ? std::abs(a - b) : kNaN; }

}  // namespace

std::string ladderName(LadderKind kind) { return kind == LadderKind::kStep ? "dt" : "rtol"; }

const std::vector<std::string>& defaultConvergenceMetrics() {
  static const std::vector<std::string> names = {"forward_velocity_m_per_s", "energy_per_distance_J_per_m",
                                                 "average_power_W", "mean_square_torque_N2m2"};
  return names;
}

std::vector<std::string> parseMetricList(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) {
    // trimmed, checked against the metric columns, each once
    const size_t a = part.find_first_not_of(" \t"), b = part.find_last_not_of(" \t");
    const std::string name = a == std::string::npos ? "" : part.substr(a, b - a + 1);
    if (name.empty()) throw InputError("--metrics", 0, "", fmt::format("an empty metric name in '{}'", text));
    metricIndex(name, "--metrics");
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw InputError("--metrics", 0, name, "is given twice");
    names.push_back(name);
  }
  if (names.empty()) throw InputError("--metrics", 0, "", "expected M1,M2,... (metric names); got nothing");
  return names;
}

LadderAnalysis analyseLadder(const std::vector<std::string>& metric_names,
                             const std::vector<std::vector<double>>& values, double ratio, double tol, double floor,
                             const std::optional<std::vector<double>>& reference) {
  const size_t n = values.size(), n_m = metric_names.size();
  if (n == 0) throw std::invalid_argument("analyseLadder: no rungs");
  for (const auto& row : values)
    if (row.size() != n_m) throw std::invalid_argument("analyseLadder: a rung has another number of metrics");
  if (reference && reference->size() != n_m) throw std::invalid_argument("analyseLadder: reference size");
  if (!(ratio > 1.0)) throw std::invalid_argument("analyseLadder: ratio must be > 1");
  LadderAnalysis a;
  a.max_relative.assign(n, 0.0);
  a.passes.assign(n, false);
  a.checked.assign(n, true);
  // without a given reference the finest rung is it, and it cannot check itself
  if (!reference) a.checked[n - 1] = false;
  for (size_t m = 0; m < n_m; ++m) {
    MetricConvergence mc;
    mc.name = metric_names[m];
    const double ref = reference ? (*reference)[m] : values[n - 1][m];
    const double scale = std::max(std::abs(ref), floor);
    for (size_t k = 0; k < n; ++k) {
      const double v = values[k][m];
      mc.values.push_back(v);
      const bool both = std::isfinite(v) && std::isfinite(ref);
      mc.difference.push_back(both ? v - ref : kNaN);
      mc.relative.push_back(both ? std::abs(v - ref) / scale : kNaN);
    }
    // observed order from successive differences: p = log(|e_k| / |e_k+1|) / log(ratio)
    mc.order.assign(n, kNaN);
    for (size_t k = 0; k + 2 < n; ++k) {
      const double e0 = absDiff(values[k][m], values[k + 1][m]), e1 = absDiff(values[k + 1][m], values[k + 2][m]);
      if (e0 > 0.0 && e1 > 0.0) mc.order[k] = std::log(e0 / e1) / std::log(ratio);
    }
    mc.observed_order = n >= 3 ? mc.order[n - 3] : kNaN;
    // Richardson: the finest rung's error is about its last difference / (ratio^p - 1)
    const double p = mc.observed_order, last = n >= 2 ? absDiff(values[n - 2][m], values[n - 1][m]) : kNaN;
    mc.finest_error_estimate = std::isfinite(p) && p > 0.0 && std::isfinite(last)
                                   ? last / (std::pow(ratio, p) - 1.0) / std::max(std::abs(values[n - 1][m]), floor)
                                   : kNaN;
    a.metrics.push_back(std::move(mc));
  }
  // a rung passes when it is checked and every metric is within tol (NaN fails)
  for (size_t k = 0; k < n; ++k) {
    double worst = 0.0;
    bool ok = true;
    for (const auto& mc : a.metrics) {
      const double r = mc.relative[k];
      if (!std::isfinite(r)) {
        ok = false;
        worst = kNaN;
      } else if (std::isfinite(worst)) {
        worst = std::max(worst, r);
        ok = ok && r <= tol;
      }
    }
    a.max_relative[k] = worst;
    a.passes[k] = a.checked[k] && ok && !a.metrics.empty();
  }
  // the cheapest: the coarsest rung from which on every checked rung passes
  int last_checked = -1;
  for (size_t k = 0; k < n; ++k)
    if (a.checked[k]) last_checked = static_cast<int>(k);
  for (int k = last_checked; k >= 0 && a.passes[k]; --k) a.cheapest = k;
  return a;
}

namespace {

// The reference values of another convergence folder: its finest rung's
// metrics and that rung's error estimate. InputError(--reference) when absent.
struct OuterReference {
  std::vector<double> values, error_estimate;
  std::string describe;
};

OuterReference readReference(const std::string& dir, const std::vector<std::string>& metrics) {
  const std::string path = (std::filesystem::path(dir) / "convergence.json").string();
  std::ifstream in(path);
  if (!in) throw InputError("--reference", 0, dir, fmt::format("cannot read {} (a convergence output folder)", path));
  ojson j;
  try {
    j = ojson::parse(in);
  } catch (const std::exception& e) {
    throw InputError("--reference", 0, dir, fmt::format("{} is not JSON: {}", path, e.what()));
  }
  if (!j.contains("rungs") || !j["rungs"].is_array() || j["rungs"].empty())
    throw InputError("--reference", 0, dir, fmt::format("{} has no rungs", path));
  const ojson& finest = j["rungs"].back();
  OuterReference r;
  for (const auto& name : metrics) {
    // a metric that study left out as undefined has no reference value (no rung here can pass on it)
    const ojson& undefined = j.contains("metrics_undefined") ? j["metrics_undefined"] : ojson::array();
    if (std::find(undefined.begin(), undefined.end(), ojson(name)) != undefined.end()) {
      r.values.push_back(kNaN);
      r.error_estimate.push_back(kNaN);
      continue;
    }
    if (!finest.contains("metrics") || !finest["metrics"].contains(name))
      throw InputError("--reference", 0, dir,
                       fmt::format("{} does not hold the metric {}; run it with --metrics including it", path, name));
    r.values.push_back(numberOf(finest["metrics"][name]["value"]));
    const ojson& est = j["reference"]["error_estimate"];
    r.error_estimate.push_back(est.contains(name) ? numberOf(est[name]) : kNaN);
  }
  if (!finest.value("completed", false))
    throw InputError("--reference", 0, dir, fmt::format("the finest rung of {} did not complete: no reference", path));
  r.describe = fmt::format("{} ({} {} = {})", dir, j.value("method", std::string("?")), j.value("ladder", std::string("?")),
                           formatNumber(numberOf(finest["setting"])));
  return r;
}

ConvergenceResult convergenceOf(const std::string& file, const std::string* given_text, const ConvergenceOptions& o) {
  // ---- everything is checked before anything runs or is written
  if (o.out_dir.empty()) throw InputError("--out", 0, "", "a convergence study needs --out DIR");
  if (distributedActive())
    throw InputError("convergence", 0, "", "runs in one process (CPU times per rung); not under mpirun/srun");
  if (!(o.tol > 0.0 && o.tol < 1.0))
    throw InputError("--tol", 0, "", fmt::format("must be a relative tolerance in (0, 1); got {}", formatNumber(o.tol)));
  if (!(o.floor > 0.0 && std::isfinite(o.floor)))
    throw InputError("--floor", 0, "", fmt::format("must be a positive number; got {}", formatNumber(o.floor)));
  if (o.rungs < kMinRungs || o.rungs > kMaxRungs)
    throw InputError("--rungs", 0, "",
                     fmt::format("must be {} to {} (an observed order needs three rungs); got {}", kMinRungs, kMaxRungs,
                                 o.rungs));
  if (o.jobs < 0) throw InputError("--jobs", 0, "", fmt::format("must be 0 (all cores) or more; got {}", o.jobs));
  const bool default_metrics = o.metrics.empty();
  std::vector<std::string> metrics = default_metrics ? defaultConvergenceMetrics() : o.metrics;
  std::vector<int> metric_index;
  for (const auto& m : metrics) metric_index.push_back(metricIndex(m, "--metrics"));

  // the scenario with --set, and its method
  const std::string text = given_text ? *given_text : readFileText(file);
  const Scenario base = given_text ? parseScenario(text, file, o.overrides) : loadScenario(file, o.overrides);
  ConvergenceResult res;
  res.method = integratorName(base.integrator.type);
  const bool fixed = isFixedStep(base.integrator.type);
  res.ladder = o.ladder.value_or(fixed ? LadderKind::kStep : LadderKind::kTolerance);
  if (res.ladder == LadderKind::kTolerance && fixed)
    throw InputError(o.ladder_option, 0, "rtol",
                     fmt::format("integrator.method {} is a fixed-step method without error control: use --ladder dt, "
                                 "or --set integrator.method=dormand_prince for a tolerance ladder",
                                 res.method));
  if (res.ladder == LadderKind::kStep && !fixed)
    throw InputError(o.ladder_option, 0, "dt",
                     fmt::format("integrator.method {} is adaptive: integrator.dt is only its first step; use --ladder "
                                 "rtol, or --set integrator.method=rk4 for a step ladder",
                                 res.method));
  const std::string key = res.ladder == LadderKind::kStep ? "integrator.dt" : "integrator.rtol";
  const std::string start_option = res.ladder == LadderKind::kStep ? "--dt" : "--rtol";
  for (const auto& ov : o.overrides)
    if (ov.key == key || ov.key == "integrator")
      throw InputError("--set", 0, ov.key,
                       fmt::format("sets the ladder's key {}; give the coarsest rung with {}", key, start_option));
  res.ratio = res.ladder == LadderKind::kStep ? 2.0 : 10.0;
  const double start = o.start.value_or(res.ladder == LadderKind::kStep ? base.integrator.dt : base.integrator.rtol);
  if (!(start > 0.0 && std::isfinite(start)))
    throw InputError(start_option, 0, "", fmt::format("must be a positive number; got {}", formatNumber(start)));
  // atol keeps its ratio to rtol down a tolerance ladder
  const double atol_per_rtol = base.integrator.atol / base.integrator.rtol;

  // the rungs: each one's overrides, every one loaded and validated now
  std::vector<std::vector<Override>> rung_overrides;
  std::vector<std::vector<std::string>> params;
  std::vector<std::string> ids, param_keys = {key};
  if (res.ladder == LadderKind::kTolerance) param_keys.push_back("integrator.atol");
  for (int k = 0; k < o.rungs; ++k) {
    ConvergenceRung rung;
    rung.setting = rounded(start / std::pow(res.ratio, k));
    std::vector<Override> ovs = o.overrides;
    ovs.push_back(Override{key, formatNumber(rung.setting), start_option});
    std::vector<std::string> p = {formatNumber(rung.setting)};
    if (res.ladder == LadderKind::kTolerance) {
      rung.atol = rounded(atol_per_rtol * rung.setting);
      ovs.push_back(Override{"integrator.atol", formatNumber(rung.atol), start_option});
      p.push_back(formatNumber(rung.atol));
    }
    // a rung that validate() refuses (a dt that does not tile the output) stops the study here
    parseScenario(text, file, ovs);
    rung_overrides.push_back(ovs);
    params.push_back(p);
    ids.push_back(std::to_string(k));
    res.rungs.push_back(rung);
  }

  // the reference of another folder, read before anything is written
  std::optional<OuterReference> outer;
  if (!o.reference_dir.empty()) outer = readReference(o.reference_dir, metrics);

  // what the study is, for --resume (metrics and tol do not change the runs)
  ojson sets = ojson::array();
  for (const auto& ov : o.overrides) sets.push_back({{"key", ov.key}, {"value", ov.value}});
  ojson settings = ojson::array();
  for (const auto& p : params) settings.push_back(p);
  const StudyIdentity identity{"convergence", file, text,
                               ojson{{"overrides", sets}, {"ladder", ladderName(res.ladder)}, {"rungs", settings}}};
  std::unique_ptr<StudyTable> table = std::make_unique<StudyTable>(
      o.out_dir, "runs.csv", studyColumns("rung", param_keys), identity, o.folder_mode,
      std::vector<std::string>{"convergence.csv", "convergence.json", "report.html"});
  const std::filesystem::path dir(o.out_dir);
  auto rung_file = [&](int k) { return (dir / "cases" / fmt::format("rung_{}.json", k)).string(); };

  // ---- the runs: CPU time from the start of the case in the thread that runs it
  const CaseSource source{rung_overrides.size(), [&](size_t i) {
                            t_case_cpu_start = threadCpuSeconds();
                            return parseScenario(text, file, rung_overrides[i]);
                          }};
  RunCasesOptions run_opt;
  run_opt.jobs = o.jobs;
  run_opt.progress = o.progress;
  run_opt.after_case = [&](int i, const Scenario&, const System&, const RunResult& rr) {
    const double cpu = threadCpuSeconds() - t_case_cpu_start;
    const ojson j{{"rung", i},           {"completed", rr.completed}, {"steps", rr.steps},
                  {"evaluations", rr.evaluations}, {"rejected", rr.rejected},   {"cpu_time_s", cpu},
                  {"wall_time_s", rr.wall_time_s}};
    writeFileAtomic(rung_file(i), j.dump(2) + "\n");
  };
  StudyRun run = runStudyCases(source, ids, params, table.get(), run_opt);
  res.resumed = run.resumed;
  const ojson counts{{"rungs", o.rungs}, {"completed", run.completed}, {"failed", run.failed}};
  if (run.interrupted) {
    table->writeTable("interrupted", counts);
    throw StudyInterrupted(studyInterruptSignal(), run.completed + run.failed, o.rungs, table->path("runs.csv"));
  }
  table->writeTable("finished", counts);

  // each rung's outcome, and its cost from its file (absent: it failed before running)
  std::vector<std::vector<double>> values;
  for (int k = 0; k < o.rungs; ++k) {
    ConvergenceRung& rung = res.rungs[k];
    const CaseResult& cr = run.cases[k];
    rung.completed = cr.completed;
    rung.failure = cr.failure;
    std::ifstream in(rung_file(k));
    if (in) {
      const ojson j = ojson::parse(in, nullptr, false);
      if (!j.is_discarded()) {
        rung.steps = j.value("steps", -1L);
        rung.evaluations = j.value("evaluations", -1L);
        rung.cpu_time_s = j.value("cpu_time_s", -1.0);
        rung.wall_time_s = j.value("wall_time_s", -1.0);
      }
    }
    std::vector<double> v;
    for (int idx : metric_index) v.push_back(cr.completed ? cr.metric_values[idx] : kNaN);
    values.push_back(v);
  }

  // default metrics that no completed rung defines (a stair metric on flat ground) are left out, and said
  if (default_metrics) {
    std::vector<std::string> kept;
    std::vector<int> kept_index;
    for (size_t m = 0; m < metrics.size(); ++m) {
      bool any_completed = false, defined = false;
      for (int k = 0; k < o.rungs; ++k) {
        any_completed = any_completed || res.rungs[k].completed;
        defined = defined || (res.rungs[k].completed && std::isfinite(values[k][m]));
      }
      if (any_completed && !defined) {
        res.metrics_undefined.push_back(metrics[m]);
      } else {
        kept.push_back(metrics[m]);
        kept_index.push_back(static_cast<int>(m));
      }
    }
    for (auto& row : values) {
      std::vector<double> r;
      for (int m : kept_index) r.push_back(row[m]);
      row = r;
    }
    if (outer) {
      OuterReference kept_outer;
      for (int m : kept_index) {
        kept_outer.values.push_back(outer->values[m]);
        kept_outer.error_estimate.push_back(outer->error_estimate[m]);
      }
      kept_outer.describe = outer->describe;
      outer = kept_outer;
    }
    metrics = kept;
  }

  // ---- the analysis
  res.analysis = analyseLadder(metrics, values, res.ratio, o.tol, o.floor,
                               outer ? std::optional<std::vector<double>>(outer->values) : std::nullopt);
  res.reference_source = outer ? outer->describe : "finest rung";
  for (size_t m = 0; m < metrics.size(); ++m) {
    res.reference_values.push_back(outer ? outer->values[m] : values.back()[m]);
    res.reference_error_estimate.push_back(outer ? outer->error_estimate[m]
                                                 : res.analysis.metrics[m].finest_error_estimate);
  }
  const bool reference_ok = std::all_of(res.reference_values.begin(), res.reference_values.end(),
                                        [](double v) { return std::isfinite(v); });
  double worst_estimate = 0.0;
  bool all_estimated = !res.reference_error_estimate.empty();
  for (double e : res.reference_error_estimate) {
    if (std::isfinite(e)) worst_estimate = std::max(worst_estimate, e);
    else all_estimated = false;
  }
  // what the result means: relative to an unchecked reference
  const std::string ref_name = outer ? "the --reference folder's finest rung" : "the finest rung";
  if (metrics.empty())
    res.note = "no metric is defined on any completed rung: nothing to check";
  else if (!reference_ok)
    res.note = fmt::format("{} did not complete or leaves a metric undefined: no rung can be checked", ref_name);
  else if (res.analysis.cheapest < 0)
    res.note = fmt::format("no checked rung has every metric within {} of {}", formatNumber(o.tol), ref_name);
  else
    res.note = fmt::format("rung {} ({} = {}) and every finer checked rung are within {} of {}", res.analysis.cheapest,
                           ladderName(res.ladder), formatNumber(res.rungs[res.analysis.cheapest].setting),
                           formatNumber(o.tol), ref_name);
  if (reference_ok && !metrics.empty())
    res.note += all_estimated
                    ? fmt::format("; the reference itself is not checked: its error is estimated (Richardson) at {} "
                                  "relative at most{}",
                                  fmt::format("{:.3g}", worst_estimate), worst_estimate > o.tol ? ", MORE than tol" : "")
                    : "; the reference itself is not checked and its error could not be estimated for every metric "
                      "(no positive observed order)";

  // ---- convergence.csv: one row per rung and metric
  std::string csv = fmt::format(
      "rung,{},atol,completed,steps,evaluations,cpu_time_s,wall_time_s,metric,value,difference,relative_difference,"
      "observed_order,checked,within_tol,failure\n",
      ladderName(res.ladder));
  auto num = [](double v) { return std::isfinite(v) ? formatNumber(v) : std::string("nan"); };
  auto cost = [](double v) { return v >= 0.0 ? formatNumber(v) : std::string(""); };
  auto count = [](long v) { return v >= 0 ? std::to_string(v) : std::string(""); };
  for (int k = 0; k < o.rungs; ++k) {
    const ConvergenceRung& r = res.rungs[k];
    for (const auto& mc : res.analysis.metrics) {
      const bool within = res.analysis.checked[k] && std::isfinite(mc.relative[k]) && mc.relative[k] <= o.tol;
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", k, formatNumber(r.setting),
                         r.atol > 0.0 ? formatNumber(r.atol) : "", r.completed ? 1 : 0, count(r.steps),
                         count(r.evaluations), cost(r.cpu_time_s), cost(r.wall_time_s), mc.name, num(mc.values[k]),
                         num(mc.difference[k]), num(mc.relative[k]), num(mc.order[k]),
                         res.analysis.checked[k] ? 1 : 0, within ? 1 : 0, csvField(r.failure));
    }
  }
  writeFileAtomic((dir / "convergence.csv").string(), csv);

  // ---- convergence.json
  ojson j = ojson::object();
  j["snakesim_version"] = snakesimVersion();
  j["scenario_file"] = file;
  j["scenario_name"] = base.name;
  j["duration_s"] = base.run.duration;
  j["method"] = res.method;
  j["ladder"] = ladderName(res.ladder);
  j["key"] = key;
  j["ratio"] = res.ratio;
  j["tol"] = o.tol;
  j["floor"] = o.floor;
  j["overrides"] = sets;
  j["metrics"] = metrics;
  j["metrics_undefined"] = res.metrics_undefined;
  ojson ref_values = ojson::object(), ref_est = ojson::object(), orders = ojson::object();
  for (size_t m = 0; m < metrics.size(); ++m) {
    ref_values[metrics[m]] = numberOrNull(res.reference_values[m]);
    ref_est[metrics[m]] = numberOrNull(res.reference_error_estimate[m]);
    orders[metrics[m]] = numberOrNull(res.analysis.metrics[m].observed_order);
  }
  j["reference"] = {{"source", res.reference_source}, {"checked", false}, {"values", ref_values},
                    {"error_estimate", ref_est}};
  j["observed_order"] = orders;
  ojson rungs = ojson::array();
  for (int k = 0; k < o.rungs; ++k) {
    const ConvergenceRung& r = res.rungs[k];
    ojson mj = ojson::object();
    for (const auto& mc : res.analysis.metrics)
      mj[mc.name] = {{"value", numberOrNull(mc.values[k])}, {"difference", numberOrNull(mc.difference[k])},
                     {"relative_difference", numberOrNull(mc.relative[k])}, {"order", numberOrNull(mc.order[k])}};
    rungs.push_back({{"rung", k},
                     {"setting", r.setting},
                     {"atol", r.atol > 0.0 ? ojson(r.atol) : ojson(nullptr)},
                     {"completed", r.completed},
                     {"failure", r.failure},
                     {"steps", r.steps >= 0 ? ojson(r.steps) : ojson(nullptr)},
                     {"evaluations", r.evaluations >= 0 ? ojson(r.evaluations) : ojson(nullptr)},
                     {"cpu_time_s", r.cpu_time_s >= 0.0 ? ojson(r.cpu_time_s) : ojson(nullptr)},
                     {"wall_time_s", r.wall_time_s >= 0.0 ? ojson(r.wall_time_s) : ojson(nullptr)},
                     {"checked", static_cast<bool>(res.analysis.checked[k])},
                     {"passes", static_cast<bool>(res.analysis.passes[k])},
                     {"max_relative_difference", numberOrNull(res.analysis.max_relative[k])},
                     {"metrics", mj}});
  }
  j["rungs"] = rungs;
  if (res.analysis.cheapest >= 0) {
    const ConvergenceRung& c = res.rungs[res.analysis.cheapest];
    const ConvergenceRung& f = res.rungs.back();
    j["cheapest"] = {{"rung", res.analysis.cheapest},
                     {"setting", c.setting},
                     {"max_relative_difference", numberOrNull(res.analysis.max_relative[res.analysis.cheapest])},
                     {"cpu_speedup_over_finest", c.cpu_time_s > 0.0 && f.cpu_time_s > 0.0
                                                     ? ojson(f.cpu_time_s / c.cpu_time_s)
                                                     : ojson(nullptr)}};
  } else {
    j["cheapest"] = nullptr;
  }
  j["resumed"] = res.resumed;
  j["note"] = res.note;
  writeFileAtomic((dir / "convergence.json").string(), j.dump(2) + "\n");
  return res;
}

}  // namespace

ConvergenceResult runConvergence(const std::string& scenario_file, const ConvergenceOptions& options) {
  return convergenceOf(scenario_file, nullptr, options);
}

ConvergenceResult runConvergenceText(const std::string& yaml_text, const std::string& file,
                                     const ConvergenceOptions& options) {
  return convergenceOf(file, &yaml_text, options);
}

}  // namespace snakesim

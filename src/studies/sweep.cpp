#include "snakesim/sim/run_scenario.hpp"
#include "snakesim/studies/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "snakesim/io/writers.hpp"
#include "snakesim/studies/distributed.hpp"
#include "snakesim/studies/interrupt.hpp"

namespace snakesim {

namespace {

using ojson = nlohmann::ordered_json;

// a stop within this many steps of a grid point counts as on the grid
constexpr double kStopTolerance = 1e-9;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

bool parseDouble(const std::string& s, double& v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

// A copy of n with every plain number in shortest form, at any depth (so
// that [1.0, 2] and [1, 2.0] are one value, as in a resumed study's journal).
YAML::Node shortestNumbers(const YAML::Node& n) {
  double v = 0.0;
  if (n.IsScalar() && n.Tag() != "!" && parseDouble(n.Scalar(), v)) return YAML::Node(formatNumber(v));
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& e : n) out.push_back(shortestNumbers(e));
    return out;
  }
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (auto it = n.begin(); it != n.end(); ++it) out[YAML::Clone(it->first)] = shortestNumbers(it->second);
    return out;
  }
  return YAML::Clone(n);
}

// A value for the results: numbers in shortest form (in lists and maps too), other text as given.
std::string valueText(const YAML::Node& n) {
  if (n.IsScalar()) {
    double v = 0.0;
    if (n.Tag() != "!" && parseDouble(n.Scalar(), v)) return formatNumber(v);
    return n.Scalar();
  }
  YAML::Emitter e;
  e << YAML::Flow << shortestNumbers(n);
  return e.c_str();
}

ojson valueJson(const std::string& text) {
  double v = 0.0;
  if (parseDouble(text, v)) return v;
  return text;
}

// Thrown from the progress callback to cancel a running case.
struct CaseCancelled {};

// One line of text for a table field: line breaks become spaces.
std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

const std::vector<std::string>& metricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, value] : numericMetrics(Metrics{})) n.push_back(name);
    return n;
  }();
  return names;
}

int metricIndex(const std::string& name, const std::string& option) {
  const auto& names = metricNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw InputError(option, 0, name, fmt::format("unknown metric; one of {}", fmt::join(names, ", ")));
}

GridAxis parseGrid(const std::string& text) {
  // the key is checked as a --set key is
  const Override ov = parseOverride(text, "--grid");
  GridAxis axis;
  axis.key = ov.key;
  const std::string rhs = trim(ov.value);
  const std::string usage = "expected key=start:stop:step or key=[v1, v2, ...]";
  if (!rhs.empty() && rhs.front() == '[') {
    // a list of values, each any YAML value
    YAML::Node list;
    try {
      list = YAML::Load(rhs);
    } catch (const YAML::Exception& e) {
      throw InputError("--grid", 0, axis.key, fmt::format("cannot read the list '{}': {}", rhs, e.msg));
    }
    if (!list.IsSequence() || list.size() == 0)
      throw InputError("--grid", 0, axis.key, fmt::format("{}; got '{}'", usage, rhs));
    for (const auto& e : list) axis.values.push_back(valueText(e));
    return axis;
  }
  // a range start:stop:step, stop included
  std::vector<std::string> parts;
  std::stringstream ss(rhs);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  double start = 0.0, stop = 0.0, step = 0.0;
  if (parts.size() != 3 || !parseDouble(parts[0], start) || !parseDouble(parts[1], stop) ||
      !parseDouble(parts[2], step))
    throw InputError("--grid", 0, axis.key,
                     fmt::format("{} with numbers; got '{}' (for one value use --set)", usage, rhs));
  if (step == 0.0) throw InputError("--grid", 0, axis.key, fmt::format("step must not be 0 in '{}'", rhs));
  const double span = (stop - start) / step;
  if (span < -kStopTolerance)
    throw InputError("--grid", 0, axis.key,
                     fmt::format("step {} goes away from stop {} (start {}) in '{}'", parts[2], parts[1], parts[0], rhs));
  const double count = std::floor(span + kStopTolerance) + 1.0;
  if (count > static_cast<double>(kMaxCases))
    throw InputError("--grid", 0, axis.key, fmt::format("'{}' gives {} values, more than {}", rhs, count, kMaxCases));
  for (long i = 0; i < static_cast<long>(count); ++i) {
    // start + i step, rounded to 12 significant digits to drop round-off
    const double v = std::strtod(fmt::format("{:.12g}", start + static_cast<double>(i) * step).c_str(), nullptr);
    axis.values.push_back(formatNumber(v));
  }
  return axis;
}

std::vector<std::vector<Override>> expandGrid(const std::vector<GridAxis>& grid) {
  size_t total = 1;
  for (const auto& a : grid) {
    if (a.values.empty()) throw InputError("--grid", 0, a.key, "has no values");
    total *= a.values.size();
    if (total > kMaxCases)
      throw InputError("--grid", 0, a.key, fmt::format("the grids give more than {} cases", kMaxCases));
  }
  std::vector<std::vector<Override>> cases;
  if (grid.empty()) return cases;
  cases.reserve(total);
  // nested loops, the last axis fastest: digit k of the case index in mixed radix
  for (size_t c = 0; c < total; ++c) {
    std::vector<Override> ovs(grid.size());
    size_t rest = c;
    for (size_t k = grid.size(); k-- > 0;) {
      const size_t n = grid[k].values.size();
      ovs[k] = Override{grid[k].key, grid[k].values[rest % n], "--grid"};
      rest /= n;
    }
    cases.push_back(std::move(ovs));
  }
  return cases;
}

std::vector<CaseResult> runCases(const std::vector<Scenario>& scenarios, int jobs, bool progress,
                                 const CaseCallback& after_case) {
  RunCasesOptions opt;
  opt.jobs = jobs;
  if (progress) opt.progress.style = ProgressOutput::Style::Terminal;
  opt.after_case = after_case;
  return runCases(scenarios, opt);
}

CaseSource CaseSource::of(const std::vector<Scenario>& scenarios) {
  return CaseSource{scenarios.size(), [&scenarios](size_t i) { return scenarios[i]; }};
}

void studyMemoryCheck(size_t cases, const std::string& option) {
  std::ifstream meminfo("/proc/meminfo");
  double available_kb = -1.0;
  for (std::string key; meminfo >> key;) {
    double value = 0.0;
    meminfo >> value;
    if (key == "MemAvailable:") {
      available_kb = value;
      break;
    }
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  if (available_kb <= 0.0) return;
  const double need = static_cast<double>(cases) * kStudyBytesPerCase;
  const double allowed = 0.5 * available_kb * 1024.0;
  if (need > allowed)
    throw InputError(option, 0, "",
                     fmt::format("{} cases need about {:.3g} GB for their results, more than half the {:.3g} GB "
                                 "this machine has available; split the study",
                                 cases, need / 1e9, available_kb * 1024.0 / 1e9));
}

std::vector<CaseResult> runCases(const std::vector<Scenario>& scenarios, const RunCasesOptions& options) {
  return runCases(CaseSource::of(scenarios), options);
}

std::vector<CaseResult> runCases(const CaseSource& source, const RunCasesOptions& options) {
  const CaseCallback& after_case = options.after_case;
  const bool progress = options.progress.enabled();
  const int n = static_cast<int>(source.count);
  std::vector<CaseResult> results(n);
  for (int i = 0; i < n; ++i) results[i].index = i;
  // the cases to run, in order
  std::vector<int> todo;
  for (int i = 0; i < n; ++i)
    if (options.skip.empty() || !options.skip[i]) todo.push_back(i);
  const int n_todo = static_cast<int>(todo.size());
  if (n_todo == 0) {
    if (options.progress.fraction) options.progress.fraction(1.0);  // nothing left to do: all done
    return results;
  }
  int threads = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, n_todo);

  std::atomic<int> next{0}, done{0}, failed{0}, running{threads};
  std::vector<std::atomic<double>> fraction(n_todo);
  std::vector<char> processed(n, 0);
  for (auto& f : fraction) f = 0.0;
  std::mutex mutex;
  std::condition_variable finished;
  std::exception_ptr callback_error;

  // each worker takes the next case: its own System and Data
  auto worker = [&]() {
    for (int k = next++; k < n_todo; k = next++) {
      if (studyInterruptSignal() != 0) break;
      const int i = todo[k];
      CaseResult& cr = results[i];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const Scenario scenario = source.make(static_cast<size_t>(i));
        const auto system = buildSystem(scenario);
        Data data = initialData(scenario, *system);
        std::atomic<double>& f = fraction[k];
        RunResult rr = runScenario(scenario, *system, data, [&f](double x) {
          f = x;
          if (studyInterruptSignal() != 0) throw CaseCancelled{};
        });
        cr.completed = rr.completed;
        cr.failure = rr.failure;
        cr.failure_time_s = rr.failure_time;
        cr.metrics = rr.metrics;
        cr.steps = rr.steps;
        if (after_case) {
          try {
            after_case(i, scenario, *system, rr);
          } catch (...) {
            // a failed write fails the sweep: stop taking cases
            std::lock_guard<std::mutex> lock(mutex);
            if (!callback_error) callback_error = std::current_exception();
            next = n_todo;
          }
        }
      } catch (const CaseCancelled&) {
        cr.cancelled = true;
      } catch (const std::exception& e) {
        cr.completed = false;
        cr.failure = fmt::format("error: {}", e.what());
      }
      cr.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (const auto& [name, value] : numericMetrics(cr.metrics))
        cr.metric_values.push_back(cr.completed ? value : std::numeric_limits<double>::quiet_NaN());
      fraction[k] = 1.0;
      if (!cr.cancelled && options.on_finished) {
        try {
          options.on_finished(cr);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!callback_error) callback_error = std::current_exception();
          next = n_todo;
        }
      }
      processed[i] = 1;
      if (!cr.completed && !cr.cancelled) ++failed;
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
      }
      finished.notify_all();
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      --running;
    }
    finished.notify_all();
  };
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  // progress line: cases done, share of the work, time left (redrawn, or a
  // plain line per interval: io/progress.hpp)
  const auto start = std::chrono::steady_clock::now();
  if (progress) {
    ProgressPrinter printer(options.progress);
    // looked at 4 times a second, or at each interval when that is shorter
    const auto poll = std::chrono::duration<double>(std::min(0.25, options.progress.interval_s));
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      const bool all = finished.wait_for(lock, poll, [&] { return running == 0; });
      double work = 0.0;
      for (const auto& f : fraction) work += f;
      work /= n_todo;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::string left =
          work > 0.02 && !all ? fmt::format(", about {} left", clockText(elapsed * (1.0 - work) / work)) : "";
      const std::string line = fmt::format("study: {}/{} cases done, {} failed, {:3.0f}% of the work, {} elapsed{}",
                                           done.load(), n_todo, failed.load(), 100.0 * work, clockText(elapsed), left);
      // the caller's callback, outside the lock: exactly 1 once every case has finished
      if (options.progress.fraction && !callback_error && (!all || studyInterruptSignal() == 0)) {
        const double f = all ? 1.0 : work;
        lock.unlock();
        std::exception_ptr error;
        try {
          options.progress.fraction(f);
        } catch (...) {
          error = std::current_exception();
        }
        lock.lock();
        if (error && !callback_error) {
          callback_error = error;
          next = n_todo;  // no case starts; the running ones finish
        }
      }
      if (all) {
        printer.finish(line);
        break;
      }
      printer.update(line);
    }
  }
  for (auto& t : pool) t.join();
  if (callback_error) std::rethrow_exception(callback_error);
  // cases that never started because a signal stopped the study
  for (int i : todo)
    if (!processed[i]) results[i].cancelled = true;
  return results;
}

std::vector<std::string> studyColumns(const std::string& id_column, const std::vector<std::string>& parameters) {
  std::vector<std::string> cols = {id_column};
  cols.insert(cols.end(), parameters.begin(), parameters.end());
  cols.push_back("completed");
  for (const auto& name : metricNames()) cols.push_back(name);
  cols.push_back("failure");
  return cols;
}

std::vector<std::string> studyRowFields(const std::string& id, const std::vector<std::string>& params,
                                        const CaseResult& cr) {
  std::vector<std::string> f = {id};
  f.insert(f.end(), params.begin(), params.end());
  f.push_back(cr.completed ? "1" : "0");
  for (double v : cr.metric_values) f.push_back(cr.completed ? formatNumber(v) : "nan");
  f.push_back(oneLine(cr.failure));
  return f;
}

CaseResult caseFromStudyRow(const std::vector<std::string>& row, size_t n_params) {
  CaseResult cr;
  const size_t c = 1 + n_params;
  cr.completed = row.at(c) == "1";
  for (size_t m = 0; m < metricNames().size(); ++m) cr.metric_values.push_back(std::strtod(row.at(c + 1 + m).c_str(), nullptr));
  cr.failure = row.back();
  return cr;
}

StudyRun runStudyCases(const std::vector<Scenario>& scenarios, const std::vector<std::string>& ids,
                       const std::vector<std::vector<std::string>>& params, StudyTable* table,
                       const RunCasesOptions& options) {
  return runStudyCases(CaseSource::of(scenarios), ids, params, table, options);
}

StudyRun runStudyCases(const CaseSource& source, const std::vector<std::string>& ids,
                       const std::vector<std::vector<std::string>>& params, StudyTable* table,
                       const RunCasesOptions& options) {
  const int n = static_cast<int>(source.count);
  const size_t n_metrics = metricNames().size();
  RunCasesOptions opt = options;
  opt.skip.assign(n, false);
  if (table)
    for (int i = 0; i < n; ++i) opt.skip[i] = table->has(i);
  // the row of a finished case, as the table holds it
  auto fields_of = [&](const CaseResult& cr) { return studyRowFields(ids[cr.index], params[cr.index], cr); };
  if (table) {
    const auto user = options.on_finished;
    opt.on_finished = [&, user](const CaseResult& cr) {
      table->append(cr.index, fields_of(cr), cr.wall_time_s);
      if (user) user(cr);
    };
  }
  StudyRun run;
  run.cases = distributedActive() ? runCasesDistributed(source, opt) : runCases(source, opt);
  if (distributedRank() != 0) return run;  // rank 0 holds the table and the results
  for (int i = 0; i < n; ++i) {
    CaseResult& cr = run.cases[i];
    if (opt.skip[i]) {
      // read back: completed, metrics and failure from the row
      const std::vector<std::string>& row = *table->row(i);
      const size_t c = 1 + params[i].size();
      if (row.size() != c + 1 + n_metrics + 1 || row[0] != ids[i] ||
          !std::equal(params[i].begin(), params[i].end(), row.begin() + 1))
        throw InputError("--resume", 0, table->dir(),
                         fmt::format("case {} in journal.csv has other values than this study's case {}", row[0], ids[i]));
      const CaseResult back = caseFromStudyRow(row, params[i].size());
      cr.completed = back.completed;
      cr.metric_values = back.metric_values;
      cr.failure = back.failure;
      ++run.resumed;
    }
    if (cr.cancelled)
      ++run.cancelled;
    else if (cr.completed)
      ++run.completed;
    else
      ++run.failed;
  }
  run.interrupted = run.cancelled > 0;
  return run;
}

std::vector<std::string> resultsColumns(const std::vector<GridAxis>& grid) {
  std::vector<std::string> keys;
  for (const auto& a : grid) keys.push_back(a.key);
  return studyColumns("case", keys);
}

namespace {

// runSweep and runSweepText: the scenario from its file (text null: read and
// checked as loadScenario does) or from the given text.
SweepResult sweepOf(const std::string& scenario_file, const std::string* given_text, const SweepOptions& options) {
  // the grid: at least one axis, each key once and not also in --set
  if (options.grid.empty()) throw InputError("--grid", 0, "", "a sweep needs at least one --grid key=values");
  std::set<std::string> keys;
  for (const auto& a : options.grid) {
    if (!keys.insert(a.key).second) throw InputError("--grid", 0, a.key, "is swept twice; give each key one --grid");
    for (const auto& ov : options.overrides)
      if (ov.key == a.key) throw InputError("--grid", 0, a.key, "is also given with --set; give it in one place");
  }
  SweepResult sweep;
  sweep.case_values = expandGrid(options.grid);
  studyMemoryCheck(sweep.case_values.size(), "--grid");

  // every value of every axis, with the other axes at their first value,
  // before running any case; the combinations are checked as they run
  auto overridesOf = [&](const std::vector<Override>& values) {
    std::vector<Override> ovs = options.overrides;
    ovs.insert(ovs.end(), values.begin(), values.end());
    return ovs;
  };
  if (!given_text) loadScenario(scenario_file, overridesOf(sweep.case_values.front()));
  const std::string text = given_text ? *given_text : readFileText(scenario_file);
  if (given_text) parseScenario(text, scenario_file, overridesOf(sweep.case_values.front()));
  for (size_t k = 0; k < options.grid.size(); ++k)
    for (size_t v = 1; v < options.grid[k].values.size(); ++v) {
      std::vector<Override> values = sweep.case_values.front();
      values[k].value = options.grid[k].values[v];
      parseScenario(text, scenario_file, overridesOf(values));
    }
  const CaseSource source{sweep.case_values.size(), [&](size_t i) {
                            return parseScenario(text, scenario_file, overridesOf(sweep.case_values[i]));
                          }};

  // what the study is, for --resume
  ojson grid = ojson::array();
  for (const auto& a : options.grid) {
    ojson values = ojson::array();
    for (const auto& v : a.values) values.push_back(valueJson(v));
    grid.push_back({{"key", a.key}, {"values", values}});
  }
  ojson sets = ojson::array();
  for (const auto& ov : options.overrides) sets.push_back({{"key", ov.key}, {"value", ov.value}});
  StudyIdentity identity{"sweep", scenario_file, text,
                         ojson{{"overrides", sets}, {"grid", grid}, {"keep_cases", options.keep_cases}}};

  // the folder is checked and the journal opened before any case runs
  std::unique_ptr<StudyTable> table;
  if (!options.out_dir.empty())
    table = openStudyTableOnRank0([&] {
      return std::make_unique<StudyTable>(options.out_dir, "results.csv", resultsColumns(options.grid), identity,
                                          options.folder_mode, std::vector<std::string>{"sweep.json", "report.html"});
    });

  // run, keeping each case's files if asked
  const std::filesystem::path dir(options.out_dir);
  RunCasesOptions run_opt;
  run_opt.jobs = options.jobs;
  run_opt.progress = distributedActive() ? ProgressOutput{} : options.progress;
  if (options.keep_cases && !options.out_dir.empty())
    run_opt.after_case = [&dir](int i, const Scenario& sc, const System& system, const RunResult& rr) {
      const std::filesystem::path case_dir = dir / "cases" / fmt::format("case_{:04d}", i);
      writeTrajectoryCsv((case_dir / "trajectory.csv").string(), rr.trajectory);
      writeSummaryJson((case_dir / "summary.json").string(), sc, system, rr);
    };
  std::vector<std::string> ids;
  std::vector<std::vector<std::string>> params;
  for (size_t i = 0; i < sweep.case_values.size(); ++i) {
    ids.push_back(std::to_string(i));
    std::vector<std::string> p;
    for (const auto& ov : sweep.case_values[i]) p.push_back(ov.value);
    params.push_back(p);
  }
  const auto t0 = std::chrono::steady_clock::now();
  StudyRun run = runStudyCases(source, ids, params, table.get(), run_opt);
  sweep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (distributedRank() != 0) return sweep;  // rank 0 writes the files
  sweep.cases = std::move(run.cases);
  sweep.completed = run.completed;
  sweep.resumed = run.resumed;
  if (!table) {
    if (run.interrupted) throw StudyInterrupted(studyInterruptSignal(), run.completed + run.failed,
                                                static_cast<int>(sweep.cases.size()), "(nowhere: no --out)");
    return sweep;
  }

  // results.csv and timings.csv from the journal, then sweep.json
  const std::string status = run.interrupted ? "interrupted" : "finished";
  table->writeTable(status, ojson{{"cases", sweep.cases.size()}, {"completed", run.completed}, {"failed", run.failed}});
  ojson j = ojson::object();
  j["snakesim_version"] = snakesimVersion();
  j["status"] = status;
  j["scenario_file"] = scenario_file;
  j["grid"] = grid;
  j["overrides"] = sets;
  j["cases"] = sweep.cases.size();
  j["finished"] = run.completed + run.failed;
  j["completed"] = run.completed;
  j["failed"] = run.failed;
  j["resumed"] = run.resumed;
  ojson metrics = ojson::array();
  for (const auto& name : metricNames()) metrics.push_back(name);
  j["metrics"] = metrics;
  j["kept_cases"] = options.keep_cases;
  ojson failures = ojson::array();
  for (const auto& cr : sweep.cases)
    if (!cr.completed && !cr.cancelled) failures.push_back({{"case", cr.index}, {"failure", cr.failure}});
  j["failures"] = failures;
  writeFileAtomic((dir / "sweep.json").string(), j.dump(2) + "\n");
  if (run.interrupted)
    throw StudyInterrupted(studyInterruptSignal(), run.completed + run.failed, static_cast<int>(sweep.cases.size()),
                           (dir / "results.csv").string());
  return sweep;
}

}  // namespace

SweepResult runSweep(const std::string& scenario_file, const SweepOptions& options) {
  return sweepOf(scenario_file, nullptr, options);
}

SweepResult runSweepText(const std::string& yaml_text, const std::string& file, const SweepOptions& options) {
  return sweepOf(file, &yaml_text, options);
}

}  // namespace snakesim

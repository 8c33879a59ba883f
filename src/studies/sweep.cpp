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
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "snakesim/io/writers.hpp"

namespace snakesim {

namespace {

using ojson = nlohmann::ordered_json;

constexpr size_t kMaxCases = 1000000;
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

// A value for the results: numbers in shortest form, other text as given.
std::string valueText(const YAML::Node& n) {
  if (n.IsScalar()) {
    double v = 0.0;
    if (n.Tag() != "!" && parseDouble(n.Scalar(), v)) return formatNumber(v);
    return n.Scalar();
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

ojson valueJson(const std::string& text) {
  double v = 0.0;
  if (parseDouble(text, v)) return v;
  return text;
}

std::string clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return s >= 3600 ? fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60)
                   : fmt::format("{}:{:02d}", s / 60, s % 60);
}

}  // namespace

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
  const int n = static_cast<int>(scenarios.size());
  std::vector<CaseResult> results(n);
  if (n == 0) return results;
  int threads = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, n);

  std::atomic<int> next{0}, done{0}, failed{0}, running{threads};
  std::vector<std::atomic<double>> fraction(n);
  for (auto& f : fraction) f = 0.0;
  std::mutex mutex;
  std::condition_variable finished;
  std::exception_ptr callback_error;

  // each worker takes the next case: its own System and Data
  auto worker = [&]() {
    for (int i = next++; i < n; i = next++) {
      CaseResult& cr = results[i];
      cr.index = i;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const auto system = buildSystem(scenarios[i]);
        Data data = initialData(scenarios[i], *system);
        std::atomic<double>& f = fraction[i];
        RunResult rr = runScenario(scenarios[i], *system, data, [&f](double x) { f = x; });
        cr.completed = rr.completed;
        cr.failure = rr.failure;
        cr.failure_time_s = rr.failure_time;
        cr.metrics = rr.metrics;
        cr.steps = rr.steps;
        if (after_case) {
          try {
            after_case(i, scenarios[i], *system, rr);
          } catch (...) {
            // a failed write fails the sweep: stop taking cases
            std::lock_guard<std::mutex> lock(mutex);
            if (!callback_error) callback_error = std::current_exception();
            next = n;
          }
        }
      } catch (const std::exception& e) {
        cr.completed = false;
        cr.failure = fmt::format("error: {}", e.what());
      }
      cr.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fraction[i] = 1.0;
      if (!cr.completed) ++failed;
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

  // progress line: cases done, share of the work, time left
  const auto start = std::chrono::steady_clock::now();
  if (progress) {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      const bool all = finished.wait_for(lock, std::chrono::milliseconds(250), [&] { return running == 0; });
      double work = 0.0;
      for (const auto& f : fraction) work += f;
      work /= n;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::string left =
          work > 0.02 && !all ? fmt::format(", about {} left", clock(elapsed * (1.0 - work) / work)) : "";
      std::fprintf(stderr, "\rsweep: %d/%d cases done, %d failed, %3.0f%% of the work, %s elapsed%s   ", done.load(),
                   n, failed.load(), 100.0 * work, clock(elapsed).c_str(), left.c_str());
      std::fflush(stderr);
      if (all) break;
    }
    std::fprintf(stderr, "\n");
  }
  for (auto& t : pool) t.join();
  if (callback_error) std::rethrow_exception(callback_error);
  return results;
}

std::vector<std::string> resultsColumns(const std::vector<GridAxis>& grid) {
  std::vector<std::string> cols = {"case"};
  for (const auto& a : grid) cols.push_back(a.key);
  cols.push_back("completed");
  for (const auto& [name, value] : numericMetrics(Metrics{})) cols.push_back(name);
  cols.push_back("wall_time_s");
  return cols;
}

SweepResult runSweep(const std::string& scenario_file, const SweepOptions& options) {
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

  // load and validate every case before running any
  std::vector<Scenario> scenarios;
  scenarios.reserve(sweep.case_values.size());
  std::string text;
  for (const auto& values : sweep.case_values) {
    std::vector<Override> ovs = options.overrides;
    ovs.insert(ovs.end(), values.begin(), values.end());
    if (scenarios.empty()) {
      scenarios.push_back(loadScenario(scenario_file, ovs));
      std::ifstream in(scenario_file, std::ios::binary);
      std::ostringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    } else {
      scenarios.push_back(parseScenario(text, scenario_file, ovs));
    }
  }

  // run, keeping each case's files if asked
  const std::filesystem::path dir(options.out_dir);
  CaseCallback keep;
  if (options.keep_cases && !options.out_dir.empty())
    keep = [&dir](int i, const Scenario& sc, const System& system, const RunResult& rr) {
      const std::filesystem::path case_dir = dir / "cases" / fmt::format("case_{:04d}", i);
      writeTrajectoryCsv((case_dir / "trajectory.csv").string(), rr.trajectory);
      writeSummaryJson((case_dir / "summary.json").string(), sc, system, rr);
    };
  const auto t0 = std::chrono::steady_clock::now();
  sweep.cases = runCases(scenarios, options.jobs, options.progress, keep);
  sweep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& c : sweep.cases) sweep.completed += c.completed ? 1 : 0;
  if (options.out_dir.empty()) return sweep;

  // results.csv: case, swept values, completed, metrics (nan where the case failed), wall time
  const std::vector<std::string> cols = resultsColumns(options.grid);
  std::string csv;
  auto field = [&csv](const std::string& text, bool first = false) {
    if (!first) csv.push_back(',');
    csv.append(text);
  };
  for (size_t c = 0; c < cols.size(); ++c) field(csvField(cols[c]), c == 0);
  csv.push_back('\n');
  for (size_t i = 0; i < sweep.cases.size(); ++i) {
    const CaseResult& cr = sweep.cases[i];
    field(std::to_string(i), true);
    for (const auto& ov : sweep.case_values[i]) field(csvField(ov.value));
    field(cr.completed ? "1" : "0");
    for (const auto& [name, value] : numericMetrics(cr.metrics)) field(cr.completed ? formatNumber(value) : "nan");
    field(formatNumber(cr.wall_time_s));
    csv.push_back('\n');
  }
  writeFileAtomic((dir / "results.csv").string(), csv);

  // sweep.json: what was swept and how it went
  ojson j = ojson::object();
  j["snakesim_version"] = snakesimVersion();
  j["scenario_file"] = scenario_file;
  ojson grid = ojson::array();
  for (const auto& a : options.grid) {
    ojson values = ojson::array();
    for (const auto& v : a.values) values.push_back(valueJson(v));
    grid.push_back({{"key", a.key}, {"values", values}});
  }
  j["grid"] = grid;
  ojson sets = ojson::array();
  for (const auto& ov : options.overrides) sets.push_back({{"key", ov.key}, {"value", ov.value}});
  j["overrides"] = sets;
  j["cases"] = sweep.cases.size();
  j["completed"] = sweep.completed;
  j["failed"] = sweep.failed();
  ojson metrics = ojson::array();
  for (const auto& [name, value] : numericMetrics(Metrics{})) metrics.push_back(name);
  j["metrics"] = metrics;
  j["kept_cases"] = options.keep_cases;
  ojson failures = ojson::array();
  for (const auto& cr : sweep.cases)
    if (!cr.completed)
      failures.push_back({{"case", cr.index}, {"failure", cr.failure}, {"failure_time_s", cr.failure_time_s}});
  j["failures"] = failures;
  j["wall_time_s"] = sweep.wall_time_s;
  writeFileAtomic((dir / "sweep.json").string(), j.dump(2) + "\n");
  return sweep;
}

}  // namespace snakesim

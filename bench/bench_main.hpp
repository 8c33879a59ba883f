#pragma once
/// Shared main() support for the benchmarks: a console reporter that keeps
/// the counters of every run, so that a benchmark's main can print a summary
/// of the targets (issue 2 item 11) after Google Benchmark's own table. The
/// JSON file (--benchmark_out=FILE --benchmark_out_format=json) is written by
/// Google Benchmark as usual and holds every counter.
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace snakesim::bench {

class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // one value per benchmark: the median when repetitions were asked for
    // (reported after the repetitions, so it overrides them), else the run
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median) continue;
      for (const auto& [name, counter] : r.counters) counters_[baseName(r.run_name.str())][name] = counter.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  /// Counter `name` of the benchmark run named `run` (the median over
  /// --benchmark_repetitions, else the last run; the name without Google
  /// Benchmark's "/manual_time" or "/real_time"),
  /// or a negative value if it did not run (filtered out or failed).
  double counter(const std::string& run, const std::string& name) const {
    const auto r = counters_.find(run);
    if (r == counters_.end()) return -1.0;
    const auto c = r->second.find(name);
    return c == r->second.end() ? -1.0 : c->second;
  }

 private:
  static std::string baseName(std::string name) {
    for (const std::string suffix : {"/manual_time", "/real_time"})
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        name.resize(name.size() - suffix.size());
    return name;
  }
  std::map<std::string, std::map<std::string, double>> counters_;
};

/// CPU time of the whole process (s): a study runs its cases on worker
/// threads; on a loaded machine this is less disturbed than wall time.
inline double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of the calling thread (s). Batches timed with it are less
/// disturbed by other processes on a loaded machine than wall time (the
/// thread's own cache and frequency effects remain).
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Removes "--NAME=VALUE" from argv (before benchmark::Initialize, which
/// rejects flags it does not know) and returns VALUE, or `fallback`.
inline std::string takeFlag(int& argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  std::string value = fallback;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(prefix, 0) == 0)
      value = a.substr(prefix.size());
    else
      argv[out++] = argv[i];
  }
  argc = out;
  return value;
}

}  // namespace snakesim::bench

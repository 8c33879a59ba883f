// Per-case overhead of a study (issue 12 item 7: under 5 % of a 1 s case):
// what a case costs besides its simulation, i.e. loading and checking its
// scenario, building its System and Data, appending it to the journal
// (write + fsync) and the tables at the end. No per-case trajectory is
// written (no --keep-cases), as in any study.
//
//  - BM_StudyOfShortCases: `snakesim sweep` in-process (runSweep) over 16
//    cases of paper 002's 16-link snake, each run for kShortSteps steps, into
//    a real folder (--force each time): per_case_ms is the study's wall time
//    per case, which is then almost all overhead.
//  - BM_SimulateShortCase: the simulation part of one such case alone (a
//    prebuilt Scenario and System; Data made, then runScenario), to subtract.
//  - BM_FullCase: one case of the full scenario (16 s simulated) in a
//    one-case study, for the size of a real case on this machine.
// After the table a summary line (stderr) gives the overhead per case in ms
// and as a percentage of 1 s and of the full case. It asserts nothing.
//
//   study_overhead_bench [--scenario=experiments/paper002_coulomb.yaml] [--dir=out/bench/study_overhead]
//   (run from the repository root)
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>

#include <benchmark/benchmark.h>

#include "bench_main.hpp"
#include "snakesim/sim/run_scenario.hpp"
#include "snakesim/studies/sweep.hpp"

namespace snakesim {
namespace {

/// Cases of the short study (a grid on gait.alpha).
constexpr int kShortCases = 16;
/// Steps each short case runs (at the scenario's dt).
constexpr int kShortSteps = 10;
/// Repetitions of the short study and of the full case.
constexpr int kStudyIterations = 5;
constexpr int kFullIterations = 3;

std::string g_scenario = "experiments/paper002_coulomb.yaml";
std::string g_dir = "out/bench/study_overhead";

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}


/// The short cases' duration: kShortSteps steps of the scenario's dt.
std::string shortDuration() {
  const Scenario sc = loadScenario(g_scenario);
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", kShortSteps * sc.integrator.dt);
  return text;
}

SweepOptions shortStudy(const std::string& dir) {
  SweepOptions o;
  o.overrides.push_back(Override{"run.duration", shortDuration(), "bench"});
  GridAxis axis{"gait.alpha", {}};
  for (int i = 0; i < kShortCases; ++i) axis.values.push_back(std::to_string(0.4 + 0.02 * i));
  o.grid.push_back(axis);
  o.out_dir = dir;
  o.jobs = 1;
  o.folder_mode = FolderMode::Force;
  return o;
}

// Wall and process-CPU seconds summed over the benchmark's iterations, each
// timed around body() (manual time: the iteration's wall time).
struct Timed {
  double wall = 0.0, cpu = 0.0;
  long n = 0;
};
template <class Body>
Timed timeIterations(benchmark::State& state, Body body) {
  Timed t;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = bench::processCpuSeconds();
    body();
    t.cpu += bench::processCpuSeconds() - c0;
    const double dt = seconds(t0);
    state.SetIterationTime(dt);
    t.wall += dt;
    ++t.n;
  }
  return t;
}

void BM_StudyOfShortCases(benchmark::State& state) {
  const SweepOptions o = shortStudy(g_dir + "/short");
  double case_sum = 0.0;
  const Timed t = timeIterations(state, [&] {
    const SweepResult res = runSweep(g_scenario, o);
    for (const auto& c : res.cases) case_sum += c.wall_time_s;
    if (res.completed != kShortCases) state.SkipWithError("a short case did not complete");
  });
  state.counters["per_case_ms"] = 1e3 * t.wall / (t.n * kShortCases);
  state.counters["per_case_cpu_ms"] = 1e3 * t.cpu / (t.n * kShortCases);
  // the cases' own wall times (timings.csv: System build and simulation)
  state.counters["case_timing_ms"] = 1e3 * case_sum / (t.n * kShortCases);
}
BENCHMARK(BM_StudyOfShortCases)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(kStudyIterations);

void BM_SimulateShortCase(benchmark::State& state) {
  const Scenario sc = loadScenario(g_scenario, {Override{"run.duration", shortDuration(), "bench"}});
  const auto system = buildSystem(sc);
  const Timed t = timeIterations(state, [&] {
    Data data = initialData(sc, *system);
    const RunResult r = runScenario(sc, *system, data);
    benchmark::DoNotOptimize(r);
  });
  state.counters["per_case_ms"] = 1e3 * t.wall / t.n;
  state.counters["per_case_cpu_ms"] = 1e3 * t.cpu / t.n;
}
BENCHMARK(BM_SimulateShortCase)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_FullCase(benchmark::State& state) {
  SweepOptions o;
  o.grid.push_back(GridAxis{"gait.alpha", {"0.4"}});
  o.out_dir = g_dir + "/full";
  o.jobs = 1;
  o.folder_mode = FolderMode::Force;
  const Timed t = timeIterations(state, [&] {
    const SweepResult res = runSweep(g_scenario, o);
    if (res.completed != 1) state.SkipWithError("the full case did not complete");
  });
  state.counters["case_s"] = t.wall / t.n;
  state.counters["case_cpu_s"] = t.cpu / t.n;
}
BENCHMARK(BM_FullCase)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(kFullIterations);

}  // namespace
}  // namespace snakesim

int main(int argc, char** argv) {
  using namespace snakesim;
  g_scenario = bench::takeFlag(argc, argv, "scenario", g_scenario);
  g_dir = bench::takeFlag(argc, argv, "dir", g_dir);
  std::filesystem::create_directories(g_dir);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  bench::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  // Google Benchmark names runs with a fixed iteration count NAME/iterations:N
  const std::string study_run = "BM_StudyOfShortCases/iterations:" + std::to_string(kStudyIterations);
  const std::string full_run = "BM_FullCase/iterations:" + std::to_string(kFullIterations);
  const double study = reporter.counter(study_run, "per_case_ms");
  const double sim = reporter.counter("BM_SimulateShortCase", "per_case_ms");
  const double full = reporter.counter(full_run, "case_s");
  const double study_cpu = reporter.counter(study_run, "per_case_cpu_ms");
  const double sim_cpu = reporter.counter("BM_SimulateShortCase", "per_case_cpu_ms");
  const double full_cpu = reporter.counter(full_run, "case_cpu_s");
  // one line per clock: wall (includes waiting for fsync) and process CPU
  for (const auto& [clock, s, m, f] : {std::tuple{"wall", study, sim, full}, std::tuple{"CPU", study_cpu, sim_cpu, full_cpu}}) {
    if (s < 0 || m < 0) continue;
    const double overhead_ms = s - m;
    std::fprintf(stderr, "study overhead per case (%s): %.2f ms (%.2f ms a short case in a study - %.2f ms its "
                 "simulation) = %.2f %% of a 1 s case (issue 12: under 5 %%)", clock, overhead_ms, s, m, overhead_ms / 10.0);
    if (f > 0) std::fprintf(stderr, "; %.2f %% of the full case (%.3f s)", 100.0 * overhead_ms / (1e3 * f), f);
    std::fprintf(stderr, "\n");
  }
  return 0;
}

// Paper 002's Taguchi study (experiments/paper002_taguchi.sh: L32, 32
// distinct cases of 16 s and the confirmation run, Coulomb ground) run as
// the experiment file sets it (Dormand-Prince 5(4), the setting
// docs/convergence.md shows converged) against the same study forced to
// RK4 at 1e-4 s, in the same process, alternating (issue 23 item 4: at
// least 2.5 times faster). Also the optimum levels of both, which must be
// the same (a faster study that picks another optimum is not the same
// study). After the table a summary line (stderr) gives the ratio of wall
// and of process CPU time. It asserts nothing.
//
//   taguchi_speed_bench [--scenario=experiments/paper002_coulomb.yaml] [--dir=out/bench/taguchi_speed]
//   [--jobs=0] (run from the repository root; each study takes 10-30 s on 2 cores)
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_main.hpp"
#include "snakesim/studies/taguchi_study.hpp"

namespace snakesim {
namespace {

std::string g_scenario = "experiments/paper002_coulomb.yaml";
std::string g_dir = "out/bench/taguchi_speed";
int g_jobs = 0;
// the optimum levels each setting chose, "K_n=... l=..." (checked equal in main)
std::string g_optimum[2];


// paper002_taguchi.sh's study; forced_rk4: --set integrator.method=rk4 (dt 1e-4 s)
TaguchiOptions study(bool forced_rk4) {
  TaguchiOptions o;
  if (forced_rk4) {
    o.overrides.push_back(Override{"integrator.method", "rk4", "bench"});
    o.overrides.push_back(Override{"integrator.dt", "1.0e-4", "bench"});
  }
  for (const auto& [key, levels] : {std::pair<const char*, const char*>{"gait.K_n", "1,2"},
                                    {"robot.link_length", "0.08,0.10,0.12,0.14"},
                                    {"robot.link_mass", "0.10,0.12,0.14,0.16"},
                                    {"gait.alpha", "0.4,0.5,0.6,0.7"}})
    o.factors.push_back(parseFactor(std::string(key) + "=" + levels));
  o.array = "L32";
  o.response = "energy_per_distance_J_per_m";
  o.goal = SnGoal::Smaller;
  o.out_dir = g_dir + (forced_rk4 ? "/rk4" : "/file");
  o.jobs = g_jobs;
  o.folder_mode = FolderMode::Force;
  return o;
}

// range(0): 0 = the file's integrator, 1 = forced to RK4 at 1e-4 s
void BM_Paper002Taguchi(benchmark::State& state) {
  const bool rk4 = state.range(0) == 1;
  const TaguchiOptions o = study(rk4);
  double wall = 0.0, cpu = 0.0;
  long n = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = bench::processCpuSeconds();
    const TaguchiResult r = runTaguchi(g_scenario, o);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += bench::processCpuSeconds() - c0;
    state.SetIterationTime(dt);
    wall += dt;
    ++n;
    if (!r.analysed) state.SkipWithError(("the study was not analysed: " + r.analysis_note).c_str());
    std::string levels;
    for (size_t f = 0; f < r.prediction.levels.size(); ++f)
      levels += (f ? " " : "") + o.factors[f].key + "=" + o.factors[f].values[r.prediction.levels[f]];
    g_optimum[rk4 ? 1 : 0] = levels;
  }
  state.counters["study_s"] = wall / n;
  state.counters["study_cpu_s"] = cpu / n;
}
BENCHMARK(BM_Paper002Taguchi)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace snakesim

int main(int argc, char** argv) {
  using namespace snakesim;
  g_scenario = bench::takeFlag(argc, argv, "scenario", g_scenario);
  g_dir = bench::takeFlag(argc, argv, "dir", g_dir);
  g_jobs = std::stoi(bench::takeFlag(argc, argv, "jobs", "0"));
  std::filesystem::create_directories(g_dir);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  bench::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const std::string file_run = "BM_Paper002Taguchi/0/iterations:1", rk4_run = "BM_Paper002Taguchi/1/iterations:1";
  const double wf = reporter.counter(file_run, "study_s"), wr = reporter.counter(rk4_run, "study_s");
  const double cf = reporter.counter(file_run, "study_cpu_s"), cr = reporter.counter(rk4_run, "study_cpu_s");
  if (wf > 0 && wr > 0)
    std::fprintf(stderr,
                 "paper 002 Taguchi study: the file's integrator %.1f s wall (%.1f s CPU), forced RK4 1e-4 s %.1f s wall "
                 "(%.1f s CPU): %.2fx faster in wall, %.2fx in CPU (issue 23: at least 2.5x); optimum levels %s (%s / %s)\n",
                 wf, cf, wr, cr, wr / wf, cr / cf, g_optimum[0] == g_optimum[1] ? "the same" : "DIFFER",
                 g_optimum[0].c_str(), g_optimum[1].c_str());
  return 0;
}

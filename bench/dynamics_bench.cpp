// Engine benchmarks (issue 2 item 11; STYLE.md sec. 7).
//
//   ForwardDynamics/links:N   forwardKinematics + aba, per call
//   Crba/links:N              forwardKinematics + crba (O(N^2): fills the (nv, nv) M)
//   Rnea/links:N              forwardKinematics + rnea
//   Kinematics/links:N        forwardKinematics alone (to subtract)
//   SystemForward/links:N     System::forward, the whole right-hand side
//                             (kinematics, friction, gait, computed torque, hybrid ABA)
//   Linearity                 ForwardDynamics at 16 and 200 links timed in
//                             alternating batches; ratio = per-link cost 200 / 16
//   DemoStep                  whole RK4 steps of the demo scenario
//
// N = 6, 16, 50, 200 links. Each runs at a typical gait state: the demo
// snake with N links simulated for kWarmupTime from its initial state; that
// state is restored at the start of every batch (each time Google Benchmark
// calls the function). Counter "per_link" is seconds per link per call (shown
// as ns; JSON in s). Targets: forward dynamics < 60 ns per link, and per-link
// cost at 200 links within 1.5x of 16 links.
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "bench_main.hpp"
#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/system/system.hpp"

namespace snakesim::bench {
namespace {

// ---- the demo scenario (issue 2 item 8: the 16-link serpentine snake of
// paper 002): 0.1 m, 0.1 kg links, anisotropic Coulomb ground (mu_t = 0.01,
// mu_n = 0.55, v_c = 1e-3 m/s), serpenoid gait and computed-torque control
// with the library defaults (gaits/gait.hpp, control/joint_control.hpp),
// RK4 at dt = 1e-4 s, joints starting on the reference, zero momentum.
constexpr int kDemoLinks = 16;
constexpr double kDemoDt = 1e-4;                // s
constexpr double kWarmupTime = 0.05;            // s of gait before any timing
constexpr int kSizes[] = {6, 16, 50, 200};

std::unique_ptr<System> demoSystem(int links) {
  SnakeParams p;
  p.links = links;
  p.length = {0.1};
  p.mass = {0.1};
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<GroundFriction>(CoulombFriction{0.01, 0.55, 1e-3}));
  ComputedTorqueControl c;
  return std::make_unique<System>(buildSnake(p), std::move(env), SerpenoidGait{}, c);
}

IntegratorParams demoIntegrator() {
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kRK4;
  ip.dt = kDemoDt;
  return ip;
}

// A demo snake of N links at a typical gait state (built once per N). After
// the warm-up, data's stage outputs are forward() at its state: f_ext holds
// the friction wrenches and qfrc_actuator the computed-torque joint torques,
// so aba() there reproduces the gait's accelerations.
struct Warm {
  explicit Warm(int links) : system(demoSystem(links)), data(system->makeData()), saved(system->makeData()) {
    system->setInitialState(data, 0.0, Vec3::Zero(), true, true);
    system->forward(data);
    auto integrator = makeIntegrator(demoIntegrator(), *system);
    const long n = std::lround(kWarmupTime / kDemoDt);
    for (long k = 0; k < n; ++k) integrator->step(*system, data, kDemoDt);
    saved = data;
    tau = Eigen::VectorXd::Zero(system->model().nv);
  }
  const Model& model() const { return system->model(); }
  void restore() { data = saved; }
  std::unique_ptr<System> system;
  Data data, saved;
  Eigen::VectorXd tau;  // rnea output
};

Warm& warm(int links) {
  static std::map<int, std::unique_ptr<Warm>> cache;
  auto& w = cache[links];
  if (!w) w = std::make_unique<Warm>(links);
  return *w;
}

// seconds per link per call: iterations * links / time, inverted
void setPerLink(benchmark::State& state, int links) {
  state.counters["per_link"] =
      benchmark::Counter(links, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ForwardDynamics(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  Warm& w = warm(links);
  w.restore();
  for (auto _ : state) {
    forwardKinematics(w.model(), w.data);
    aba(w.model(), w.data);
    benchmark::DoNotOptimize(w.data.qacc.data());
    benchmark::ClobberMemory();
  }
  setPerLink(state, links);
}

void BM_Crba(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  Warm& w = warm(links);
  w.restore();
  for (auto _ : state) {
    forwardKinematics(w.model(), w.data);
    crba(w.model(), w.data);
    benchmark::DoNotOptimize(w.data.M.data());
    benchmark::ClobberMemory();
  }
  setPerLink(state, links);
}

void BM_Rnea(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  Warm& w = warm(links);
  w.restore();
  for (auto _ : state) {
    forwardKinematics(w.model(), w.data);
    rnea(w.model(), w.data, w.data.qacc, w.tau);
    benchmark::DoNotOptimize(w.tau.data());
    benchmark::ClobberMemory();
  }
  setPerLink(state, links);
}

void BM_Kinematics(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  Warm& w = warm(links);
  w.restore();
  for (auto _ : state) {
    forwardKinematics(w.model(), w.data);
    benchmark::DoNotOptimize(w.data.V.data());
    benchmark::ClobberMemory();
  }
  setPerLink(state, links);
}

void BM_SystemForward(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  Warm& w = warm(links);
  w.restore();
  for (auto _ : state) {
    w.system->forward(w.data);
    benchmark::DoNotOptimize(w.data.qacc.data());
    benchmark::ClobberMemory();
  }
  setPerLink(state, links);
}

// Forward dynamics at 16 and 200 links in alternating batches of about the
// same duration (kCalls16 and kCalls200 calls), so the linearity ratio comes
// from one stretch of machine time. Timed in thread CPU time.
void BM_Linearity(benchmark::State& state) {
  constexpr int kSmall = 16, kLarge = 200;
  constexpr int kCalls16 = 2000, kCalls200 = 160;
  Warm& ws = warm(kSmall);
  Warm& wl = warm(kLarge);
  ws.restore();
  wl.restore();
  double t_small = 0.0, t_large = 0.0;
  long calls_small = 0, calls_large = 0;
  bool small_first = true;
  for (auto _ : state) {
    double dt_batch = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      const bool small = (pass == 0) == small_first;
      Warm& w = small ? ws : wl;
      const int calls = small ? kCalls16 : kCalls200;
      const double t0 = threadCpuSeconds();
      for (int k = 0; k < calls; ++k) {
        forwardKinematics(w.model(), w.data);
        aba(w.model(), w.data);
        benchmark::DoNotOptimize(w.data.qacc.data());
        benchmark::ClobberMemory();
      }
      const double dt = threadCpuSeconds() - t0;
      (small ? t_small : t_large) += dt;
      (small ? calls_small : calls_large) += calls;
      dt_batch += dt;
    }
    small_first = !small_first;
    state.SetIterationTime(dt_batch);
  }
  const double per_link_small = t_small / (static_cast<double>(calls_small) * kSmall);
  const double per_link_large = t_large / (static_cast<double>(calls_large) * kLarge);
  state.counters["ns_per_link_16"] = 1e9 * per_link_small;
  state.counters["ns_per_link_200"] = 1e9 * per_link_large;
  state.counters["ratio_200_over_16"] = per_link_large / per_link_small;
}

// Whole steps of the demo scenario: one RK4 step (4 right-hand sides) per
// iteration.
void BM_DemoStep(benchmark::State& state) {
  Warm& w = warm(kDemoLinks);
  w.restore();
  auto integrator = makeIntegrator(demoIntegrator(), *w.system);
  for (auto _ : state) integrator->step(*w.system, w.data, kDemoDt);
  if (!w.data.q.allFinite()) {
    state.SkipWithError("the demo state went non-finite");
    return;
  }
  state.counters["steps_per_s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgName("links");
  for (int n : kSizes) b->Arg(n);
}

BENCHMARK(BM_ForwardDynamics)->Apply(sizes);
BENCHMARK(BM_Crba)->Apply(sizes);
BENCHMARK(BM_Rnea)->Apply(sizes);
BENCHMARK(BM_Kinematics)->Apply(sizes);
BENCHMARK(BM_SystemForward)->Apply(sizes);
BENCHMARK(BM_Linearity)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DemoStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace snakesim::bench

int main(int argc, char** argv) {
  using namespace snakesim::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("demo_scenario",
                              "16 links 0.1 m 0.1 kg, coulomb mu_t 0.01 mu_n 0.55, serpenoid, computed torque, rk4 "
                              "dt 1e-4 s");
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  // summary of the targets (issue 2 item 11)
  std::fprintf(stderr, "\nforward dynamics (forwardKinematics + aba), ns per link (target < 60):\n");
  for (int n : kSizes) {
    const double s = reporter.counter("BM_ForwardDynamics/links:" + std::to_string(n), "per_link");
    if (s >= 0.0) std::fprintf(stderr, "  %3d links  %6.1f ns  %s\n", n, 1e9 * s, 1e9 * s < 60.0 ? "met" : "MISSED");
  }
  const double r = reporter.counter("BM_Linearity", "ratio_200_over_16");
  if (r >= 0.0)
    std::fprintf(stderr, "linearity, per-link cost 200 / 16 links, side by side (target <= 1.5): %.2f  %s\n", r,
                 r <= 1.5 ? "met" : "MISSED");
  const double sps = reporter.counter("BM_DemoStep", "steps_per_s");
  if (sps >= 0.0) std::fprintf(stderr, "demo scenario: %.0f RK4 steps/s (%.1f x real time at dt 1e-4)\n", sps, sps * 1e-4);
  benchmark::Shutdown();
  return 0;
}

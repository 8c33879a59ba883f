// Paper 000's stair run (issue 3 item 7): 60 s of simulated time at
// dt = 1e-4 with the adaptive pedal wave controller (k_c = 10.1), contact at
// 2N+1 points, 6 links with series elastic actuators. Target: under 2 s of
// wall time on one core, so the 151-run k_c sweep of Fig. 9 takes < 3 min on
// 2 cores. Each integrator's accuracy is shown against RK4 at the same step
// (mean forward speed and final CoM position); run the RK4 case first
// (registration order) so the others can report their difference.
//
//   pedal_wave_bench --benchmark_out=pedal_wave.json --benchmark_out_format=json
#include <map>
#include <numbers>
#include <string>

#include <benchmark/benchmark.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/control/adaptive_gait.hpp"
#include "snakesim/environment/contact.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

std::unique_ptr<System> stairRobot(ContactParams::Mode mode) {
  SnakeParams p;
  p.links = 6;
  p.length = {0.07};
  p.mass = {0.1};
  p.plane = Plane::kVertical;
  Model m = buildSnake(p);
  const SeriesElasticParams sp;
  addSeriesElasticActuators(m, sp);
  ContactParams cp;
  cp.mu = 0.82;
  cp.mode = mode;
  cp.radius = mode == ContactParams::Mode::kExact ? 0.01 : 0.0;
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<TerrainContact>(Terrain({flatGroundPolygon(), stairPolygon(0.47, 0.06, 0.11)}), cp));
  el.push_back(std::make_unique<SeriesElasticSpring>(std::vector<double>{sp.stiffness}));
  PedalWaveGait g;
  g.eta = -2.0 * std::numbers::pi / 5.0;
  AdaptivePedalControl c;
  c.motor.kp = 30.0;
  c.motor.kd = 15.0;
  c.adaptive.k_c = 10.1;
  return std::make_unique<System>(std::move(m), std::move(el), g, c);
}

struct Outcome {
  double speed, com_x, com_y;
};
std::map<std::string, Outcome>& outcomes() {
  static std::map<std::string, Outcome> o;
  return o;
}

void BM_StairRun60s(benchmark::State& state, IntegratorParams::Type type, ContactParams::Mode mode) {
  const auto sys = stairRobot(mode);
  IntegratorParams ip;
  ip.type = type;
  ip.dt = 1e-4;
  ip.rtol = 1e-5;
  ip.atol = 1e-7;
  RunOptions ro;
  ro.duration = 60.0;
  ro.output_rate = 20.0;
  ro.forward = Vec2::UnitX();
  RunResult r;
  for (auto _ : state) {
    Data d = sys->makeData();
    sys->setInitialState(d, 0.0, Vec3::Zero(), false, false);
    r = simulate(*sys, d, ip, ro);
    benchmark::DoNotOptimize(r.metrics.forward_velocity_m_per_s);
  }
  const Outcome o{r.metrics.forward_velocity_m_per_s, r.metrics.com_end_m.x(), r.metrics.com_end_m.y()};
  const std::string key = std::to_string(static_cast<int>(mode));
  state.counters["wall_s"] = r.wall_time_s;
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["speed_cm_per_s"] = 100.0 * o.speed;
  state.counters["completed"] = r.completed;
  if (type == IntegratorParams::Type::kRK4) {
    outcomes()[key] = o;
  } else if (auto it = outcomes().find(key); it != outcomes().end()) {
    // accuracy against RK4 at the same step
    state.counters["speed_diff_vs_rk4_rel"] = std::abs(o.speed - it->second.speed) / std::abs(it->second.speed);
    state.counters["com_end_diff_vs_rk4_m"] = std::hypot(o.com_x - it->second.com_x, o.com_y - it->second.com_y);
  }
}

void BM_Forward(benchmark::State& state) {
  const auto sys = stairRobot(ContactParams::Mode::kPoints2N1);
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3::Zero(), true, false);
  double t = 0.0;
  for (auto _ : state) {
    d.time = (t += 1e-6);
    sys->forward(d);
    benchmark::DoNotOptimize(d.qacc.data());
  }
}

using T = IntegratorParams::Type;
using M = ContactParams::Mode;
BENCHMARK(BM_Forward);
BENCHMARK_CAPTURE(BM_StairRun60s, rk4_points, T::kRK4, M::kPoints2N1)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_StairRun60s, semi_implicit_euler_points, T::kSemiImplicitEuler, M::kPoints2N1)
    ->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_StairRun60s, dormand_prince_points, T::kDormandPrince, M::kPoints2N1)
    ->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_StairRun60s, rk4_exact, T::kRK4, M::kExact)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_StairRun60s, semi_implicit_euler_exact, T::kSemiImplicitEuler, M::kExact)
    ->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace snakesim

BENCHMARK_MAIN();

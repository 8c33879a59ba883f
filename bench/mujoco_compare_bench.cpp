// snakesim against MuJoCo 2.2.2 on the same snake (issue 2 item 11): 6 and 20
// links on flat ground, anisotropic Coulomb friction (mu_t = 0.01,
// mu_n = 0.55), the same sinusoidal gait and joint torque PD, dt = 1e-4;
// MuJoCo's Euler against snakesim's semi-implicit Euler, RK4 against RK4.
// Target: snakesim >= 10x MuJoCo in steps per second.
//
// Each benchmark times both engines in one function, alternating batches of
// kBatchSteps steps, so the ratio counter comes from measurements taken side
// by side in the same run (STYLE.md sec. 7: only such ratios count). Batches
// are timed in thread CPU time (the reported "Time" is that, summed over both
// engines): on a shared, loaded VM wall time mostly measures the neighbours.
//
// Before the benchmarks a physics check prints (once, not a test) how far
// each engine's snake moved in a few simulated seconds; MuJoCo's soft contact
// friction is not snakesim's regularised Coulomb law, so it is reported only.
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_main.hpp"
#include "mujoco_snake.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/system/system.hpp"

namespace snakesim::bench {
namespace {

// ---- the compared scenario (issue 2 item 11) --------------------------------
constexpr double kDt = 1e-4;              // s, both engines
constexpr double kLinkLength = 0.1;       // m
constexpr double kLinkMass = 0.1;         // kg
constexpr double kMuT = 0.01;             // tangential Coulomb coefficient
constexpr double kMuN = 0.55;             // normal Coulomb coefficient
constexpr double kVc = 1e-3;              // m/s, snakesim's regularisation (paper 002 eq 15)
constexpr double kCapsuleRadius = 0.01;   // m, MuJoCo contact geometry only
// joint torque PD, the same law and gains in both (N m/rad, N m s/rad)
constexpr double kKp = 2.0;
constexpr double kKd = 0.05;
// lateral undulation (paper 001 eq 22): alpha (rad), omega = 2 pi 0.5 Hz, delta (rad)
SinusoidGait comparedGait() {
  SinusoidGait g;
  g.alpha = 0.5;
  g.omega = 2.0 * std::numbers::pi * 0.5;
  g.delta = 0.5;
  g.scaling = SinusoidGait::Scaling::kLateralUndulation;
  return g;
}
// ---- measurement ------------------------------------------------------------
constexpr double kWarmupTime = 0.2;       // s of gait simulated before timing
constexpr int kBatchSteps = 100;          // steps per engine per alternation

Model comparedModel(int links) {
  SnakeParams p;
  p.links = links;
  p.length = {kLinkLength};
  p.mass = {kLinkMass};
  return buildSnake(p);
}

std::unique_ptr<System> snakesimSystem(int links) {
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<GroundFriction>(CoulombFriction{kMuT, kMuN, kVc}));
  PdTorqueControl c;
  c.kp = kKp;
  c.kd = kKd;
  return std::make_unique<System>(comparedModel(links), std::move(env), comparedGait(), c);
}

IntegratorParams integratorParams(bool rk4) {
  IntegratorParams p;
  p.type = rk4 ? IntegratorParams::Type::kRK4 : IntegratorParams::Type::kSemiImplicitEuler;
  p.dt = kDt;
  return p;
}

// Both engines on one snake, started from the same state: joints on the gait
// reference at t = 0, base at rest at the origin.
struct Pair {
  Pair(int links, bool rk4)
      : system(snakesimSystem(links)),
        integrator(makeIntegrator(integratorParams(rk4), *system)),
        data(system->makeData()),
        saved(system->makeData()),
        mujoco(system->model(), MjcfSnakeOptions{kDt, rk4 ? mjINT_RK4 : mjINT_EULER, true, kMuT, kMuN, kCapsuleRadius}),
        gait(comparedGait()) {
    ref.resize(system->model().njoint());
    system->setInitialState(data, 0.0, Vec3::Zero(), true, false);
    system->forward(data);
    mujoco.setState(data.q, data.v, data.time);
  }
  void stepSnakesim() { integrator->step(*system, data, kDt); }
  // MuJoCo's control loop: gait reference at the current time, PD torque into
  // ctrl, one mj_step
  void stepMujoco() {
    sinusoidReference(gait, system->model().nlink, mujoco.data()->time, ref);
    mujoco.setPdTorques(ref.phi, ref.phi_dot, kKp, kKd);
    mujoco.step();
  }
  void save() {
    saved = data;
    mujoco_saved = mujoco.saveState();
  }
  void restore() {
    data = saved;
    mujoco.restoreState(mujoco_saved);
  }
  bool finite() const { return data.q.allFinite() && data.v.allFinite() && mujoco.finite(); }

  std::unique_ptr<System> system;
  std::unique_ptr<Integrator> integrator;
  Data data, saved;
  MujocoSnake mujoco;
  MujocoSnake::State mujoco_saved;
  SinusoidGait gait;
  JointReference ref;
};

// One warmed-up pair per (links, integrator), built on first use.
Pair& warmPair(int links, bool rk4) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Pair>> cache;
  auto& p = cache[{links, rk4}];
  if (!p) {
    p = std::make_unique<Pair>(links, rk4);
    const long n = std::lround(kWarmupTime / kDt);
    for (long k = 0; k < n; ++k) {
      p->stepSnakesim();
      p->stepMujoco();
    }
    p->save();
  }
  return *p;
}

// Steps per second of both engines, alternating batches, and their ratio.
void BM_SnakesimVsMujoco(benchmark::State& state, int links, bool rk4) {
  Pair& p = warmPair(links, rk4);
  p.restore();
  double t_snakesim = 0.0, t_mujoco = 0.0;
  long steps = 0;
  bool snakesim_first = true;
  for (auto _ : state) {
    double dt_s = 0.0, dt_m = 0.0;
    // alternate which engine runs first, so neither always finds a warm cache
    for (int pass = 0; pass < 2; ++pass) {
      const bool run_snakesim = (pass == 0) == snakesim_first;
      const double t0 = threadCpuSeconds();
      if (run_snakesim)
        for (int k = 0; k < kBatchSteps; ++k) p.stepSnakesim();
      else
        for (int k = 0; k < kBatchSteps; ++k) p.stepMujoco();
      const double dt = threadCpuSeconds() - t0;
      (run_snakesim ? dt_s : dt_m) = dt;
    }
    snakesim_first = !snakesim_first;
    t_snakesim += dt_s;
    t_mujoco += dt_m;
    steps += kBatchSteps;
    state.SetIterationTime(dt_s + dt_m);
  }
  if (!p.finite()) {
    state.SkipWithError("a state went non-finite");
    return;
  }
  const double sps_snakesim = static_cast<double>(steps) / t_snakesim;
  const double sps_mujoco = static_cast<double>(steps) / t_mujoco;
  state.counters["snakesim_steps_per_s"] = sps_snakesim;
  state.counters["mujoco_steps_per_s"] = sps_mujoco;
  state.counters["ratio"] = sps_snakesim / sps_mujoco;
  state.SetLabel(rk4 ? "rk4 vs mjINT_RK4" : "semi-implicit Euler vs mjINT_EULER");
}

std::string benchName(int links, bool rk4) {
  return std::string("SnakesimVsMujoco/") + (rk4 ? "rk4" : "euler") + "/links:" + std::to_string(links);
}

// ---- physics check ------------------------------------------------------------

struct Displacement {
  double forward = 0.0, lateral = 0.0;  // m, of the CoM, along / across the initial tail-to-head line
};

void physicsCheck(double duration) {
  for (int links : {6, 20}) {
    Pair p(links, false);
    const Model& m = p.system->model();
    // forward: the initial tail-to-head direction (the same state in both)
    forwardKinematics(m, p.data);
    const int head = m.link_body[m.nlink - 1];
    const Vec2 tip = p.data.X_world[head].transformPoint(Vec2(m.link_length[m.nlink - 1], 0.0));
    const Vec2 e_f = (tip - p.data.X_world[m.link_body[0]].r).normalized();
    const Vec2 e_l(-e_f.y(), e_f.x());
    const Vec2 c0_s = centerOfMass(m, p.data);
    const Vec2 c0_m = p.mujoco.centerOfMass();
    const long n = std::lround(duration / kDt);
    double err_s = 0.0, err_m = 0.0;  // RMS joint tracking error over the run (rad)
    for (long k = 0; k < n; ++k) {
      p.stepSnakesim();
      p.stepMujoco();
      // both at the new time: snakesim's forward() left its reference in data.ref
      sinusoidReference(p.gait, m.nlink, p.mujoco.data()->time, p.ref);
      for (int j = 0; j < m.njoint(); ++j) {
        err_s += std::pow(p.data.ref.phi[j] - p.data.q[m.joint_dof[j]], 2);
        err_m += std::pow(p.ref.phi[j] - p.mujoco.jointAngle(j), 2);
      }
    }
    mj_forward(p.mujoco.model(), p.mujoco.data());
    err_s = std::sqrt(err_s / (n * m.njoint()));
    err_m = std::sqrt(err_m / (n * m.njoint()));
    const Vec2 d_s = centerOfMass(m, p.data) - c0_s;
    const Vec2 d_m = p.mujoco.centerOfMass() - c0_m;
    const Displacement s{d_s.dot(e_f), d_s.dot(e_l)}, mj{d_m.dot(e_f), d_m.dot(e_l)};
    const bool finite = p.finite();
    // MuJoCo's own warnings (contact buffer, unstable accelerations, ...)
    int mj_warnings = 0;
    for (int w = 0; w < mjNWARNING; ++w) mj_warnings += p.mujoco.data()->warning[w].number;
    char line[400];
    std::snprintf(line, sizeof(line),
                  "%d links, %.1f s, semi-implicit Euler / mjINT_EULER: CoM forward %+.4f m (snakesim) vs %+.4f m "
                  "(MuJoCo), ratio %.2f; lateral %+.4f vs %+.4f m; RMS joint error %.3f vs %.3f rad; "
                  "same direction: %s; MuJoCo warnings: %d%s",
                  links, duration, s.forward, mj.forward, mj.forward != 0.0 ? s.forward / mj.forward : 0.0,
                  s.lateral, mj.lateral, err_s, err_m, (s.forward > 0.0) == (mj.forward > 0.0) ? "yes" : "NO",
                  mj_warnings, finite ? "" : " (NON-FINITE STATE)");
    std::fprintf(stderr, "physics check: %s\n", line);
    benchmark::AddCustomContext("physics_check_links_" + std::to_string(links), line);
  }
}

}  // namespace
}  // namespace snakesim::bench

int main(int argc, char** argv) {
  using namespace snakesim::bench;
  // --physics_check_s=SECONDS (0 skips it); --print_mjcf=LINKS prints the MJCF and exits
  const double check_s = std::stod(takeFlag(argc, argv, "physics_check_s", "3"));
  const int print_mjcf = std::stoi(takeFlag(argc, argv, "print_mjcf", "0"));
  if (print_mjcf > 0) {
    std::fputs(snakeMjcf(comparedModel(print_mjcf), MjcfSnakeOptions{}).xml.c_str(), stdout);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("mujoco_version", std::to_string(mj_version()));
  benchmark::AddCustomContext("dt_s", "1e-4");
  if (check_s > 0.0) physicsCheck(check_s);
  for (bool rk4 : {false, true})
    for (int links : {6, 20})
      benchmark::RegisterBenchmark(benchName(links, rk4).c_str(), BM_SnakesimVsMujoco, links, rk4)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  // summary of the target: snakesim >= 10x MuJoCo in steps per second
  std::fprintf(stderr, "\nsteps/s ratio snakesim / MuJoCo 2.2.2, measured side by side (target >= 10):\n");
  for (bool rk4 : {false, true})
    for (int links : {6, 20}) {
      const std::string name = benchName(links, rk4);
      const double r = reporter.counter(name, "ratio");
      if (r < 0.0) continue;
      std::fprintf(stderr, "  %-30s snakesim %9.0f  MuJoCo %8.0f  ratio %6.1f  %s\n", name.c_str(),
                   reporter.counter(name, "snakesim_steps_per_s"), reporter.counter(name, "mujoco_steps_per_s"), r,
                   r >= 10.0 ? "met" : "MISSED");
    }
  benchmark::Shutdown();
  return 0;
}

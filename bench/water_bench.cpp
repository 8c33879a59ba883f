// Swimming benchmarks (issue 4 item 9), paper 001's complex model:
//  1. the 10-link swim, 30 s simulated, per integrator (target: < 0.5 s wall
//     on one core with the recommended integrator at tolerance 1e-6);
//  2. fixed step 1e-4: snakesim (semi-implicit Euler, RK4) against MuJoCo
//     2.2.2 (Euler, RK4) on a swimmer with the same links and gait, same
//     run (target: >= 3x MuJoCo's steps/s). MuJoCo swims in its built-in
//     fluid (option density/viscosity: the inertia-box model), snakesim in
//     paper 001's; both track the gait of eq 22, snakesim by computed torque
//     (eqs 20-21, 23), MuJoCo by a torque PD with the same gains times the
//     link inertia (its cheapest way to follow the same reference);
//  3. --compare: the integrator cost/accuracy table of docs/water.md.
// Usage: water_bench [--compare] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "bench_main.hpp"
#include "mujoco_snake.hpp"
#include "snakesim/environment/hydrodynamics.hpp"
#include "snakesim/sim/simulate.hpp"

// bench/CMakeLists.txt links libmujoco only into targets named *mujoco*:
// this file reaches MuJoCo 2.2.2 through dlopen instead, defining the twelve
// functions bench/mujoco_snake.hpp calls as forwarders (if the library is
// linked as well, these definitions simply take precedence).
#include <dlfcn.h>

#include <stdexcept>

namespace {
void* mujocoSymbol(const char* name) {
  static void* lib = [] {
    void* h = dlopen("libmujoco.so.2.2.2", RTLD_NOW | RTLD_LOCAL);
    if (!h) h = dlopen("libmujoco.so", RTLD_NOW | RTLD_LOCAL);
    if (!h) throw std::runtime_error(std::string("water_bench: cannot load libmujoco: ") + dlerror());
    return h;
  }();
  void* f = dlsym(lib, name);
  if (!f) throw std::runtime_error(std::string("water_bench: libmujoco lacks ") + name);
  return f;
}
}  // namespace
#define SNAKESIM_MJ_FORWARD(ret, name, params, args)                            \
  extern "C" ret name params {                                                  \
    static auto* f = reinterpret_cast<ret(*) params>(mujocoSymbol(#name));      \
    return f args;                                                              \
  }
SNAKESIM_MJ_FORWARD(void, mj_defaultVFS, (mjVFS * vfs), (vfs))
SNAKESIM_MJ_FORWARD(int, mj_makeEmptyFileVFS, (mjVFS * vfs, const char* filename, int filesize), (vfs, filename, filesize))
SNAKESIM_MJ_FORWARD(int, mj_findFileVFS, (const mjVFS* vfs, const char* filename), (vfs, filename))
SNAKESIM_MJ_FORWARD(void, mj_deleteVFS, (mjVFS * vfs), (vfs))
SNAKESIM_MJ_FORWARD(mjModel*, mj_loadXML, (const char* filename, const mjVFS* vfs, char* error, int error_sz),
                    (filename, vfs, error, error_sz))
SNAKESIM_MJ_FORWARD(void, mj_step, (const mjModel* m, mjData* d), (m, d))
SNAKESIM_MJ_FORWARD(void, mj_forward, (const mjModel* m, mjData* d), (m, d))
SNAKESIM_MJ_FORWARD(void, mj_deleteModel, (mjModel * m), (m))
SNAKESIM_MJ_FORWARD(mjData*, mj_makeData, (const mjModel* m), (m))
SNAKESIM_MJ_FORWARD(void, mj_resetData, (const mjModel* m, mjData* d), (m, d))
SNAKESIM_MJ_FORWARD(void, mj_deleteData, (mjData * d), (d))
SNAKESIM_MJ_FORWARD(int, mj_name2id, (const mjModel* m, int type, const char* name), (m, type, name))
#undef SNAKESIM_MJ_FORWARD

namespace snakesim::bench {
namespace {

constexpr double kFixedStep = 1e-4;
constexpr int kBatch = 20000;  // fixed steps per timed batch

HydroCoefficients paperCoefficients() {
  HydroCoefficients c;
  c.c_t = c.c_t2 = 0.2639;
  c.c_n = c.c_n2 = 4.2;
  c.mu_n = 0.3957;
  c.lambda1 = 2.2988e-7;
  c.lambda2 = 4.3103e-4;
  c.lambda3 = 2.2629e-5;
  return c;
}

SinusoidGait paperGait() {
  SinusoidGait g;
  g.alpha = 30.0 * M_PI / 180.0;
  g.omega = 120.0 * M_PI / 180.0;
  g.delta = 40.0 * M_PI / 180.0;
  return g;
}

SnakeParams paperSnake(int n) {
  SnakeParams p;
  p.links = n;
  p.length = {0.14};
  p.mass = {0.6597};
  return p;
}

std::unique_ptr<System> swimmer(int n) {
  HydroParams hp;
  hp.coefficients = {paperCoefficients()};
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<Hydrodynamics>(hp));
  ComputedTorqueControl ctl;  // k_p = 20, k_d = 5
  return std::make_unique<System>(buildSnake(paperSnake(n)), std::move(env), paperGait(), ctl);
}

IntegratorParams integrator(IntegratorParams::Type type, double tol, double dt) {
  IntegratorParams ip;
  ip.type = type;
  ip.dt = dt;
  ip.rtol = tol;
  ip.atol = tol;
  return ip;
}

RunResult swim30(const System& sys, const IntegratorParams& ip, double duration = 30.0) {
  Data d = sys.makeData();
  sys.setInitialState(d, 0.0, Vec3::Zero(), true, true);
  RunOptions ro;
  ro.duration = duration;
  ro.output_rate = 10.0;
  return simulate(sys, d, ip, ro);
}

// 1. the whole 30 s swim of 10 links
void BM_Swim10Links30s(benchmark::State& state, IntegratorParams::Type type, double tol, double dt) {
  const auto sys = swimmer(10);
  const IntegratorParams ip = integrator(type, tol, dt);
  RunResult r;
  for (auto _ : state) {
    const double t0 = threadCpuSeconds();
    r = swim30(*sys, ip);
    state.SetIterationTime(threadCpuSeconds() - t0);
    if (!r.completed) state.SkipWithError(r.failure.c_str());
  }
  state.counters["wall_s"] = r.wall_time_s;
  state.counters["rhs_evals"] = static_cast<double>(r.evaluations);
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["velocity_m_per_s"] = r.metrics.forward_velocity_m_per_s;
}

// 2a. snakesim at a fixed step, from a warmed-up gait state restored each batch
void BM_SnakesimFixed(benchmark::State& state, IntegratorParams::Type type) {
  const int n = static_cast<int>(state.range(0));
  const auto sys = swimmer(n);
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3::Zero(), true, true);
  auto it = makeIntegrator(integrator(type, 1e-6, kFixedStep), *sys);
  sys->forward(d);
  for (int k = 0; k < 10000; ++k) it->step(*sys, d, kFixedStep);  // 1 s of swimming
  const Data warm = d;
  long steps = 0;
  for (auto _ : state) {
    d = warm;
    sys->forward(d);
    const double t0 = threadCpuSeconds();
    for (int k = 0; k < kBatch; ++k) it->step(*sys, d, kFixedStep);
    state.SetIterationTime(threadCpuSeconds() - t0);
    steps += kBatch;
    if (!d.q.allFinite()) state.SkipWithError("diverged");
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

// 2b. MuJoCo 2.2.2, the same chain in its built-in fluid, PD on the same gait
void BM_MujocoFixed(benchmark::State& state, mjtIntegrator integ) {
  const int n = static_cast<int>(state.range(0));
  const Model model = buildSnake(paperSnake(n));
  MjcfSnakeOptions o;
  o.timestep = kFixedStep;
  o.integrator = integ;
  o.ground = false;
  MujocoSnake mj(model, o);
  // water: MuJoCo's inertia-box fluid model (option density, viscosity)
  mj.model()->opt.density = 1000.0;
  mj.model()->opt.viscosity = 0.0009;
  // the gait's joint reference, tracked by PD torques with paper 001's gains
  // times the link inertia (acceleration gains -> torque gains)
  const double J = model.inertia_com[model.link_body[0]] + model.mass[model.link_body[0]] * 0.07 * 0.07;
  const double kp = 20.0 * J, kd = 5.0 * J;
  const SinusoidGait g = paperGait();
  JointReference ref;
  ref.resize(n - 1);
  Data d0(model);
  sinusoidReference(g, n, 0.0, ref);
  for (int j = 0; j < n - 1; ++j) d0.q[model.joint_dof[j]] = ref.phi[j], d0.v[model.joint_dof[j]] = ref.phi_dot[j];
  mj.setState(d0.q, d0.v, 0.0);
  auto stepOnce = [&]() {
    sinusoidReference(g, n, mj.data()->time, ref);
    mj.setPdTorques(ref.phi, ref.phi_dot, kp, kd);
    mj.step();
  };
  for (int k = 0; k < 10000; ++k) stepOnce();
  const auto warm = mj.saveState();
  long steps = 0;
  for (auto _ : state) {
    mj.restoreState(warm);
    const double t0 = threadCpuSeconds();
    for (int k = 0; k < kBatch; ++k) stepOnce();
    state.SetIterationTime(threadCpuSeconds() - t0);
    steps += kBatch;
    if (!mj.finite()) state.SkipWithError("mujoco diverged");
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

using T = IntegratorParams::Type;
BENCHMARK_CAPTURE(BM_Swim10Links30s, trbdf2_1e-6, T::kTrBdf2, 1e-6, 1e-4)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Swim10Links30s, bdf_1e-6, T::kBdf, 1e-6, 1e-4)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Swim10Links30s, dormand_prince_1e-6, T::kDormandPrince, 1e-6, 1e-4)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Swim10Links30s, rk4_1e-3, T::kRK4, 1e-6, 1e-3)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_SnakesimFixed, semi_implicit_euler, T::kSemiImplicitEuler)->Arg(6)->Arg(10)->Arg(20)->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(BM_SnakesimFixed, rk4, T::kRK4)->Arg(6)->Arg(10)->Arg(20)->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(BM_MujocoFixed, euler, mjINT_EULER)->Arg(6)->Arg(10)->Arg(20)->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(BM_MujocoFixed, rk4, mjINT_RK4)->Arg(6)->Arg(10)->Arg(20)->UseManualTime()->Iterations(5);

// 3. integrator comparison on the swimming cases: cost and accuracy against a
// tight Dormand-Prince reference (rtol = atol = 1e-11).
void compareIntegrators() {
  std::printf("| links | gait | integrator | setting | RHS evals | steps | wall (s) | avg velocity (m/s) | |p(T) - p_ref(T)| (m) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int n : {5, 10, 20}) {
    for (auto scaling : {SinusoidGait::Scaling::kLateralUndulation, SinusoidGait::Scaling::kEelLike}) {
      HydroParams hp;
      hp.coefficients = {paperCoefficients()};
      std::vector<std::unique_ptr<ForceElement>> env;
      env.push_back(std::make_unique<Hydrodynamics>(hp));
      SinusoidGait g = paperGait();
      g.scaling = scaling;
      const System sys(buildSnake(paperSnake(n)), std::move(env), g, ComputedTorqueControl{});
      const RunResult ref = swim30(sys, integrator(T::kDormandPrince, 1e-11, 1e-4));
      struct Case { T type; double tol, dt; const char* setting; };
      const Case cases[] = {{T::kRK4, 0, 1e-3, "dt 1e-3"},         {T::kRK4, 0, 1e-4, "dt 1e-4"},
                            {T::kDormandPrince, 1e-4, 1e-4, "tol 1e-4"}, {T::kDormandPrince, 1e-6, 1e-4, "tol 1e-6"},
                            {T::kTrBdf2, 1e-4, 1e-4, "tol 1e-4"},   {T::kTrBdf2, 1e-6, 1e-4, "tol 1e-6"},
                            {T::kBdf, 1e-4, 1e-4, "tol 1e-4"},      {T::kBdf, 1e-6, 1e-4, "tol 1e-6"}};
      for (const Case& c : cases) {
        const RunResult r = swim30(sys, integrator(c.type, c.tol > 0 ? c.tol : 1e-6, c.dt));
        std::printf("| %d | %s | %s | %s | %ld | %ld | %.3f | %.5f | %.2e |\n", n,
                    scaling == SinusoidGait::Scaling::kEelLike ? "eel-like" : "lateral undulation",
                    integratorName(c.type).c_str(), c.setting, r.evaluations, r.steps, r.wall_time_s,
                    r.metrics.average_speed_m_per_s,
                    r.completed ? (r.metrics.com_end_m - ref.metrics.com_end_m).norm() : NAN);
      }
    }
  }
}

}  // namespace
}  // namespace snakesim::bench

int main(int argc, char** argv) {
  using namespace snakesim::bench;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--compare") {
      compareIntegrators();
      return 0;
    }
  benchmark::Initialize(&argc, argv);
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  // the targets of issue 4 item 9
  // (Google Benchmark names the runs ".../iterations:N/manual_time")
  std::printf("\n");
  for (const char* name : {"dormand_prince_1e-6", "bdf_1e-6", "trbdf2_1e-6", "rk4_1e-3"}) {
    const double swim = reporter.counter(std::string("BM_Swim10Links30s/") + name + "/iterations:3", "wall_s");
    std::printf("10-link swim, 30 s, %-19s %.3f s wall (target < 0.5 s with the recommended dormand_prince 1e-6): %s\n",
                name, swim, swim > 0 && swim < 0.5 ? "met" : "NOT met");
  }
  for (int n : {6, 10, 20}) {
    for (auto [ours, theirs] : {std::pair{"semi_implicit_euler", "euler"}, std::pair{"rk4", "rk4"}}) {
      const double a = reporter.counter(std::string("BM_SnakesimFixed/") + ours + "/" + std::to_string(n) + "/iterations:5",
                                        "steps_per_s");
      const double b = reporter.counter(std::string("BM_MujocoFixed/") + theirs + "/" + std::to_string(n) + "/iterations:5",
                                        "steps_per_s");
      if (a > 0 && b > 0)
        std::printf("%2d links, %-19s snakesim %8.0f steps/s, MuJoCo %-5s %8.0f steps/s: %.2fx (target >= 3x): %s\n", n,
                    ours, a, theirs, b, a / b, a / b >= 3.0 ? "met" : "NOT met");
    }
  }
  return 0;
}

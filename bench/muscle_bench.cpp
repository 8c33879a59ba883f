// Paper 003's muscle-driven six-link snake (issue 11): speed of a 36 s run
// (target < 1 s CPU) and the locomotion experiment of Fig. 27 (about 100 mm
// in 36 s) with the power efficiency of eq 39, and its sensitivity to the
// values the paper leaves out (ground friction above all). The robot and the
// reasons for each value: experiments/drafts/paper003_locomotion.yaml and
// docs/muscle.md. After Google Benchmark's table, main prints a markdown
// table of every run (the one in docs/muscle.md):
//
//   build/bench/muscle_bench                      # everything (about 20 runs of 36 s)
//   build/bench/muscle_bench --benchmark_filter=Speed
//   build/bench/muscle_bench --curves=1    # model curves only (paper Figs 15-16, 19/23, 24-26)
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_main.hpp"
#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

/// One case of the experiment: the values the paper leaves out.
struct Paper003Case {
  double mu_t = 0.3;          ///< tangential Coulomb coefficient (assumed, docs/muscle.md)
  double mu_n = 0.5;          ///< normal Coulomb coefficient (assumed)
  double v_c = 1e-3;          ///< m/s, Coulomb regularisation threshold
  double time_constant = 0.1; ///< s, pressure lag (paper 003 sec. 4.3)
  double period = 0.9226;     ///< s, valve cycle (from the paper's 2.27 rad/s)
  MuscleWave::Direction direction = MuscleWave::Direction::kTailToHead;
  double delta = std::numbers::pi / 3;  ///< rad, phase lag between joints
  double link_length = 0.07;  ///< m, assumed: > 2 h2 = 63.5 mm so the four attachments of a link stay apart
  double inertia_scale = 1.0; ///< link inertia over the uniform rod's m L^2 / 12
  double stop_stiffness = 20.0;  ///< N m/rad
  double stop_damping = 0.04;    ///< N m s/rad
  double dt = 2e-4;           ///< s, RK4 step
  double duration = 36.0;     ///< s (paper Fig. 27)
};

constexpr double kTotalMass = 0.27;  // kg, paper 003 sec. 6.2.3
constexpr int kLinks = 6;

std::unique_ptr<System> paper003Robot(const Paper003Case& c) {
  SnakeParams sp;
  sp.links = kLinks;
  sp.length = {c.link_length};
  sp.mass = {kTotalMass / kLinks};
  sp.inertia = {c.inertia_scale * (kTotalMass / kLinks) * c.link_length * c.link_length / 12.0};
  PneumaticMuscleParams mp;
  mp.time_constant = c.time_constant;
  mp.wave.period = c.period;
  mp.wave.direction = c.direction;
  mp.wave.delta = c.delta;
  mp.stop_stiffness = c.stop_stiffness;
  mp.stop_damping = c.stop_damping;
  CoulombFriction cf;
  cf.mu_t = c.mu_t;
  cf.mu_n = c.mu_n;
  cf.v_c = c.v_c;
  cf.per_component = false;  // paper 003 eqs 20-21 divide by |v|
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<PneumaticMuscles>(mp, kLinks - 1));
  el.push_back(std::make_unique<GroundFriction>(cf));
  return std::make_unique<System>(buildSnake(sp), std::move(el), NoGait{}, OpenLoopControl{});
}

struct Outcome {
  bool completed = false;
  double cpu_s = 0.0;
  double forward_mm = 0.0;       // CoM displacement along the initial tail-to-head axis
  double lateral_mm = 0.0;
  double speed_mm_s = 0.0;       // forward_mm / duration
  double W_R_W = 0.0;            // mean absolute muscle joint power (W), int sum |tau phi'| / T
  double W_R_paper_W = 0.0;      // eq 39's form: sum_i mean|tau_i| mean|phi_i'|
  double mean_tau_Nm = 0.0;
  double mean_rate_rad_s = 0.0;
  double eta = 0.0;              // eq 39 with W_R_W (speed sign kept)
  double eta_paper_form = 0.0;   // eq 39 with W_R_paper_W
  double eta_paper_coeff = 0.0;  // the paper's eta = 1.556 v at our speed
};

Outcome runCase(const Paper003Case& c) {
  const auto sys = paper003Robot(c);
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3::Zero(), false, false);
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kRK4;
  ip.dt = c.dt;
  RunOptions ro;
  ro.duration = c.duration;
  ro.output_rate = 200.0;
  ro.forward = Vec2::UnitX();
  const double t0 = bench::threadCpuSeconds();
  const RunResult r = simulate(*sys, d, ip, ro);
  Outcome o;
  o.cpu_s = bench::threadCpuSeconds() - t0;
  o.completed = r.completed;
  const Table& T = r.trajectory;
  const size_t last = T.rows() - 1;
  const double x0 = T.at(0, T.column("com_x_m")), y0 = T.at(0, T.column("com_y_m"));
  o.forward_mm = 1e3 * (T.at(last, T.column("com_x_m")) - x0);
  o.lateral_mm = 1e3 * (T.at(last, T.column("com_y_m")) - y0);
  const double dur = T.at(last, 0);
  o.speed_mm_s = o.forward_mm / dur;
  o.W_R_W = T.at(last, T.column("muscle_work_abs_J")) / dur;
  // eq 39 as the paper evaluates it: mean joint torque times mean joint rate, per joint
  const int nj = kLinks - 1;
  for (int j = 1; j <= nj; ++j) {
    const int ct = T.column("muscle_torque_" + std::to_string(j) + "_Nm");
    const int cw = T.column("phi_dot_" + std::to_string(j) + "_rad_per_s");
    double st = 0.0, sw = 0.0;
    for (size_t k = 0; k < T.rows(); ++k) {
      st += std::abs(T.at(k, ct));
      sw += std::abs(T.at(k, cw));
    }
    st /= static_cast<double>(T.rows());
    sw /= static_cast<double>(T.rows());
    o.W_R_paper_W += st * sw;
    o.mean_tau_Nm += st / nj;
    o.mean_rate_rad_s += sw / nj;
  }
  // paper 003 eq 39: eta = (sum m_i) g v / W_R
  const double v = o.speed_mm_s * 1e-3, Mg = kTotalMass * sys->model().g;
  o.eta = Mg * v / o.W_R_W;
  o.eta_paper_form = Mg * v / o.W_R_paper_W;
  // the paper's numbers: 0.27 kg, 5 joints, 0.15 N m and 2.27 rad/s give eta = 1.556 v
  o.eta_paper_coeff = Mg / (5 * 0.15 * 2.27) * v;
  return o;
}

std::vector<std::pair<std::string, Outcome>>& outcomes() {
  static std::vector<std::pair<std::string, Outcome>> o;
  return o;
}

void BM_Paper003(benchmark::State& state, const char* name, Paper003Case c) {
  Outcome o;
  for (auto _ : state) {
    o = runCase(c);
    state.SetIterationTime(o.cpu_s);
  }
  state.counters["cpu_s"] = o.cpu_s;
  state.counters["forward_mm"] = o.forward_mm;
  state.counters["eta"] = o.eta;
  state.counters["completed"] = o.completed;
  outcomes().push_back({name, o});
}

Paper003Case base() { return Paper003Case{}; }
Paper003Case with(double Paper003Case::*field, double v) {
  Paper003Case c;
  c.*field = v;
  return c;
}
Paper003Case friction(double mu_t, double mu_n) {
  Paper003Case c;
  c.mu_t = mu_t;
  c.mu_n = mu_n;
  return c;
}
Paper003Case headToTail() {
  Paper003Case c;
  c.direction = MuscleWave::Direction::kHeadToTail;
  return c;
}

#define MUSCLE_CASE(name, expr) \
  BENCHMARK_CAPTURE(BM_Paper003, name, #name, expr)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond)

MUSCLE_CASE(Speed_default, base());
MUSCLE_CASE(step_1e-4, with(&Paper003Case::dt, 1e-4));
MUSCLE_CASE(step_5e-4, with(&Paper003Case::dt, 5e-4));
MUSCLE_CASE(mu_t_0.15, with(&Paper003Case::mu_t, 0.15));
MUSCLE_CASE(mu_t_0.45, with(&Paper003Case::mu_t, 0.45));
MUSCLE_CASE(mu_n_0.3, with(&Paper003Case::mu_n, 0.3));
MUSCLE_CASE(mu_n_0.75, with(&Paper003Case::mu_n, 0.75));
MUSCLE_CASE(mu_n_1.0, with(&Paper003Case::mu_n, 1.0));
MUSCLE_CASE(isotropic_0.3, friction(0.3, 0.3));
MUSCLE_CASE(isotropic_0.5, friction(0.5, 0.5));
MUSCLE_CASE(wheel_like_0.1_1.0, friction(0.1, 1.0));
MUSCLE_CASE(v_c_5e-3, with(&Paper003Case::v_c, 5e-3));
MUSCLE_CASE(time_constant_0.033, with(&Paper003Case::time_constant, 0.1 / 3.0));
MUSCLE_CASE(time_constant_0.2, with(&Paper003Case::time_constant, 0.2));
MUSCLE_CASE(period_0.6, with(&Paper003Case::period, 0.6));
MUSCLE_CASE(period_1.5, with(&Paper003Case::period, 1.5));
MUSCLE_CASE(head_to_tail, headToTail());
MUSCLE_CASE(delta_45deg, with(&Paper003Case::delta, std::numbers::pi / 4));
MUSCLE_CASE(delta_90deg, with(&Paper003Case::delta, std::numbers::pi / 2));
MUSCLE_CASE(link_length_0.08, with(&Paper003Case::link_length, 0.08));
MUSCLE_CASE(link_inertia_x2, with(&Paper003Case::inertia_scale, 2.0));
MUSCLE_CASE(stop_stiffness_10, with(&Paper003Case::stop_stiffness, 10.0));
MUSCLE_CASE(stop_stiffness_40, with(&Paper003Case::stop_stiffness, 40.0));
MUSCLE_CASE(stop_damping_0.01, with(&Paper003Case::stop_damping, 0.01));

// The model's curves against pressure (paper Figs 15-16, 19/23, 24-26) with the default geometry.
void printCurves() {
  const PneumaticMuscleParams mp;
  const double lim = mp.joint_limit;
  std::printf("| P kPa | free length mm (Fig. 15) | joint angle deg, unloaded (Fig. 16) | F at 60 mm N (Figs 19, 23) | "
              "tau blocked at 0 deg N m | tau at 15 deg N m | tau at 30 deg N m (Figs 24-26) |\n|---|---|---|---|---|---|---|\n");
  for (double P = 0.0; P <= 200e3 + 1.0; P += 20e3) {
    const double L = P >= mp.force.pressure_min ? muscleLengthAtForce(mp.force, 0.0, P) : mp.rest_length;
    double phi = 0.0;
    // the left muscle at its free length (antagonist slack), clipped to the joint range
    const bool in = jointAngleFromLength(mp.geometry, MuscleSide::kLeft, std::min(L, mp.rest_length), -lim, lim, phi);
    const auto tau = [&](double ph) {
      const double d = muscleLength(mp.geometry, MuscleSide::kLeft, ph);
      return muscleTorque(mp.geometry, MuscleSide::kLeft, ph, muscleForce(mp.force, d, P));
    };
    std::printf("| %.0f | %.2f | %s | %.2f | %.4f | %.4f | %.4f |\n", P * 1e-3, L * 1e3,
                in ? std::to_string(phi * 180.0 / std::numbers::pi).substr(0, 5).c_str() : "> 30 (end stop)",
                muscleForce(mp.force, mp.rest_length, P), tau(0.0), tau(lim / 2), tau(lim));
  }
}

}  // namespace
}  // namespace snakesim

int main(int argc, char** argv) {
  const bool curves = snakesim::bench::takeFlag(argc, argv, "curves", "0") == "1";
  if (curves) {
    snakesim::printCurves();
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (snakesim::outcomes().empty()) return 0;
  std::printf("\n| case | CPU s | forward mm in 36 s | lateral mm | mean power W | mean abs tau N m | mean abs rate rad/s | eta (eq 39, power) | eta (eq 39, paper's product form) | 1.556 v |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, o] : snakesim::outcomes()) {
    std::printf("| %s%s | %.3f | %.1f | %.1f | %.4f | %.4f | %.3f | %.5f | %.5f | %.5f |\n", name.c_str(),
                o.completed ? "" : " (diverged)", o.cpu_s, o.forward_mm, o.lateral_mm, o.W_R_W, o.mean_tau_Nm,
                o.mean_rate_rad_s, o.eta, o.eta_paper_form, o.eta_paper_coeff);
  }
  return 0;
}

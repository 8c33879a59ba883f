// Metrics (metrics/metrics.hpp) on hand-made trajectories whose answers are
// known in closed form: MetricsAccumulator fed with Data filled by hand, and
// one run of the whole pipeline with a known motion.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/metrics/metrics.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

using std::numbers::pi;

// Trapezoidal quadrature of smooth integrands at kSteps samples: relative
// error ~ (T / kSteps)^2; |.| kinks in the absolute power add O(h^2) too.
constexpr int kSteps = 20000;
constexpr double kQuadratureRelTol = 1e-6;
// Geometric quantities (positions of a rigid translation) are exact to round-off.
constexpr double kExactTol = 1e-12;
// Ratios of accumulated integrals (efficiency) and a simulated translation.
constexpr double kRatioTol = 1e-9;
// Joint work of a chain the controller holds straight in vacuum (J): zero up to round-off.
constexpr double kZeroWorkTol = 1e-20;

constexpr int kLinks = 4;
constexpr double kOmega = 2.0;  // rad/s: gait period 2 pi / omega (for whole-cycle averaging)

System makeSystem() {
  SnakeParams p;
  p.links = kLinks;
  p.length = {0.1};
  p.mass = {0.2};
  SinusoidGait g;
  g.omega = kOmega;
  return System(buildSnake(p), {}, g, ComputedTorqueControl{});
}

// Fills data at time t (q, v, torques), runs the position/velocity stage.
using Filler = std::function<void(double t, Data& data)>;

// Feeds the accumulator samples t = 0, h, ..., T (kSteps steps) and returns
// the metrics at T.
Metrics accumulate(const System& sys, const Filler& fill, double T, std::optional<Vec2> forward = std::nullopt) {
  Data data = sys.makeData();
  data.time = 0.0;
  fill(0.0, data);
  forwardKinematics(sys.model(), data);
  MetricsAccumulator acc(sys.model(), data, forward, sys.gaitPeriod());
  for (int k = 1; k <= kSteps; ++k) {
    data.time = T * k / kSteps;
    fill(data.time, data);
    forwardKinematics(sys.model(), data);
    acc.update(sys.model(), data);
  }
  return acc.finish(sys.model(), data);
}

// A straight snake at heading th0, its base moving at constant velocity u.
Filler rigidTranslation(double th0, const Vec2& u) {
  return [=](double t, Data& d) {
    d.q.setZero();
    d.v.setZero();
    d.q << u.x() * t, u.y() * t, th0, Eigen::VectorXd::Zero(d.q.size() - 3);
    d.v.head<2>() = u;
    d.qfrc_actuator.setZero();
  };
}

// paper 001 eq 24: average speed |p_CM(T) - p_CM(0)| / T; forward velocity
// along the initial tail-to-head direction, or along a given direction.
TEST(Metrics, AverageSpeedOfARigidTranslation) {
  const System sys = makeSystem();
  const double th0 = 0.5;
  const Vec2 u(0.03, -0.04);  // |u| = 0.05 m/s
  constexpr double kT = 3.0;
  const Metrics m = accumulate(sys, rigidTranslation(th0, u), kT);
  EXPECT_NEAR(m.duration_s, kT, kExactTol);
  EXPECT_NEAR(m.average_speed_m_per_s, u.norm(), kExactTol);
  EXPECT_NEAR(m.com_displacement_m, u.norm() * kT, kExactTol);
  EXPECT_LE((m.com_end_m - m.com_start_m - u * kT).norm(), kExactTol);
  // forward = initial tail-to-head of a straight snake = its heading
  EXPECT_LE((m.forward_direction - Vec2(std::cos(th0), std::sin(th0))).norm(), kExactTol);
  EXPECT_NEAR(m.forward_velocity_m_per_s, u.dot(Vec2(std::cos(th0), std::sin(th0))), kExactTol);
  // a given forward direction is normalised and used
  const Metrics my = accumulate(sys, rigidTranslation(th0, u), kT, Vec2(0.0, 2.0));
  EXPECT_NEAR(my.forward_velocity_m_per_s, u.y(), kExactTol);
  // no torque: no energy
  EXPECT_EQ(m.energy_abs_J, 0.0);
  EXPECT_EQ(m.average_power_W, 0.0);
}

// paper 001 eqs 27-28 with u_i = B sin(w t + i), phi_i' = A w cos(w t + i):
// |u phi'| = A B w |sin cos|, whose integral over one period 2 pi / w is 2 A B,
// while the net power integrates to zero. The base translates at |u|, so the
// energy per distance (paper 002 eq 14) is E / (|u| T).
TEST(Metrics, AbsolutePowerEnergyPerDistanceAndMeanSquareTorque) {
  const System sys = makeSystem();
  const Model& model = sys.model();
  constexpr double kA = 0.3, kB = 0.7, kCycles = 3.0;
  const double T = kCycles * 2.0 * pi / kOmega;
  const Vec2 u(0.02, 0.01);
  const Filler base = rigidTranslation(0.0, u);
  const Filler fill = [&](double t, Data& d) {
    base(t, d);
    for (int j = 0; j < model.njoint(); ++j) {
      const int dof = model.joint_dof[j];
      d.v[dof] = kA * kOmega * std::cos(kOmega * t + j);
      d.qfrc_actuator[dof] = kB * std::sin(kOmega * t + j);
    }
  };
  const Metrics m = accumulate(sys, fill, T);
  const int nj = model.njoint();
  const double E = nj * 2.0 * kA * kB * kCycles;
  EXPECT_NEAR(m.energy_abs_J, E, kQuadratureRelTol * E);
  EXPECT_NEAR(m.energy_net_J, 0.0, kQuadratureRelTol * E);
  // paper 001 eq 28: P_avg = E / T = (n-1) A B w / pi
  EXPECT_NEAR(m.average_power_W, nj * kA * kB * kOmega / pi, kQuadratureRelTol * m.average_power_W);
  EXPECT_NEAR(m.energy_per_distance_J_per_m, E / (u.norm() * T), kQuadratureRelTol * E / (u.norm() * T));
  EXPECT_NEAR(m.cost_of_transport, E / (model.totalMass() * model.g * u.norm() * T),
              kQuadratureRelTol * m.cost_of_transport);
  // paper 004 eq 13's mean square torque: (n-1) B^2 / 2 over whole cycles
  EXPECT_NEAR(m.mean_square_torque_N2m2, nj * kB * kB / 2.0, kQuadratureRelTol * nj * kB * kB);
  // whole run = 3 whole cycles
  EXPECT_EQ(m.gait_cycles, 3);
  ASSERT_TRUE(m.average_power_cycles_W.has_value());
  EXPECT_NEAR(*m.average_power_cycles_W, m.average_power_W, kQuadratureRelTol * m.average_power_W);
}

// Whole-cycle averaging: u_i = B cos(w t), phi_i' = A w cos(w t) for 2.125
// periods. Over whole cycles P = (n-1) A B w / 2; over the run it is
// (n-1) A B w (2 pi + pi/8 + 1/4) / (4.25 pi), which differs.
TEST(Metrics, WholeCycleAveragingDropsThePartialCycle) {
  const System sys = makeSystem();
  const Model& model = sys.model();
  constexpr double kA = 0.4, kB = 0.5;
  const double period = 2.0 * pi / kOmega;
  const double T = 2.125 * period;
  const Filler fill = [&](double t, Data& d) {
    rigidTranslation(0.0, Vec2(0.01, 0.0))(t, d);
    for (int j = 0; j < model.njoint(); ++j) {
      d.v[model.joint_dof[j]] = kA * kOmega * std::cos(kOmega * t);
      d.qfrc_actuator[model.joint_dof[j]] = kB * std::cos(kOmega * t);
    }
  };
  const Metrics m = accumulate(sys, fill, T);
  const int nj = model.njoint();
  const double P_cycles = nj * kA * kB * kOmega / 2.0;
  const double P_run = nj * kA * kB * kOmega * (2.0 * pi + pi / 8.0 + 0.25) / (4.25 * pi);
  EXPECT_EQ(m.gait_cycles, 2);
  ASSERT_TRUE(m.average_power_cycles_W.has_value());
  EXPECT_NEAR(*m.average_power_cycles_W, P_cycles, kQuadratureRelTol * P_cycles);
  EXPECT_NEAR(m.average_power_W, P_run, kQuadratureRelTol * P_run);
  EXPECT_GT(std::abs(P_run - P_cycles), 100.0 * kQuadratureRelTol * P_cycles) << "the test must tell them apart";
}

// The last whole cycle alone (the steady-state power): u_i = B (1 + t/T_g)
// cos(w t), phi_i' = A w cos(w t), for 2.125 periods T_g. Over cycle k the
// mean of |u phi'| is (n-1) A B w (k + 3/2) / 2 (the t cos(2wt) part
// integrates to zero over a whole period), so the last whole cycle (k = 1)
// gives (n-1) A B w 5/4 and the two whole cycles (n-1) A B w.
TEST(Metrics, LastCyclePowerIsTheLastWholeCycleAlone) {
  const System sys = makeSystem();
  const Model& model = sys.model();
  constexpr double kA = 0.4, kB = 0.5;
  const double period = 2.0 * pi / kOmega;
  const Filler fill = [&](double t, Data& d) {
    rigidTranslation(0.0, Vec2(0.01, 0.0))(t, d);
    for (int j = 0; j < model.njoint(); ++j) {
      d.v[model.joint_dof[j]] = kA * kOmega * std::cos(kOmega * t);
      d.qfrc_actuator[model.joint_dof[j]] = kB * (1.0 + t / period) * std::cos(kOmega * t);
    }
  };
  const Metrics m = accumulate(sys, fill, 2.125 * period);
  const int nj = model.njoint();
  const double P_last = nj * kA * kB * kOmega * 1.25, P_cycles = nj * kA * kB * kOmega;
  EXPECT_EQ(m.gait_cycles, 2);
  ASSERT_TRUE(m.power_last_cycle_W.has_value());
  ASSERT_TRUE(m.average_power_cycles_W.has_value());
  EXPECT_NEAR(*m.power_last_cycle_W, P_last, kQuadratureRelTol * P_last);
  EXPECT_NEAR(*m.average_power_cycles_W, P_cycles, kQuadratureRelTol * P_cycles);
  // under a cycle: neither
  const Metrics short_run = accumulate(sys, fill, 0.9 * period);
  EXPECT_FALSE(short_run.power_last_cycle_W.has_value());
  EXPECT_FALSE(short_run.average_power_cycles_W.has_value());
}

// Normal slip: a straight snake sliding sideways at v_n along its normal has
// mean |v_normal| = v_n and slip distance v_n T; with constant torques c the
// locomotive efficiency (paper 004 eq 13 as derived in metrics.hpp) is
// S / (slip distance * (n-1) c^2).
TEST(Metrics, NormalSlipAndLocomotiveEfficiency) {
  const System sys = makeSystem();
  const Model& model = sys.model();
  const double th0 = -0.7, v_n = 0.05, c = 0.2;
  constexpr double kT = 2.0;
  const Vec2 normal(-std::sin(th0), std::cos(th0));
  const Filler fill = [&](double t, Data& d) {
    rigidTranslation(th0, v_n * normal)(t, d);
    for (int dof : model.joint_dof) d.qfrc_actuator[dof] = c;
  };
  const Metrics m = accumulate(sys, fill, kT);
  EXPECT_NEAR(m.mean_normal_slip_m_per_s, v_n, kExactTol);
  EXPECT_NEAR(m.normal_slip_distance_m, v_n * kT, kExactTol);
  EXPECT_NEAR(m.mean_square_torque_N2m2, model.njoint() * c * c, kExactTol);
  EXPECT_NEAR(m.locomotive_efficiency, (v_n * kT) / (v_n * kT * model.njoint() * c * c), kRatioTol);
  // sideways: nothing forward
  EXPECT_NEAR(m.forward_velocity_m_per_s, 0.0, kExactTol);
}

// A run that starts at t0 != 0 averages over its own duration T - t0 and
// counts whole gait cycles from t0 (a 3 s run of a pi s gait has none).
TEST(Metrics, RunStartingAtNonzeroTimeAveragesOverItsOwnDuration) {
  const System sys = makeSystem();
  const Vec2 u(0.03, -0.04);
  constexpr double kT0 = 5.0, kDuration = 3.0;
  const Filler translate = rigidTranslation(0.2, u);
  const Filler fill = [&](double t, Data& d) { translate(t - kT0, d); };
  Data data = sys.makeData();
  data.time = kT0;
  fill(kT0, data);
  forwardKinematics(sys.model(), data);
  MetricsAccumulator acc(sys.model(), data, std::nullopt, sys.gaitPeriod());
  for (int k = 1; k <= kSteps; ++k) {
    data.time = kT0 + kDuration * k / kSteps;
    fill(data.time, data);
    forwardKinematics(sys.model(), data);
    acc.update(sys.model(), data);
  }
  const Metrics m = acc.finish(sys.model(), data);
  EXPECT_NEAR(m.duration_s, kDuration, kExactTol);
  EXPECT_NEAR(m.average_speed_m_per_s, u.norm(), kExactTol);
  // 3 s is less than one period (pi s at omega = 2): no whole cycle yet
  EXPECT_EQ(m.gait_cycles, 0);
}

// The whole pipeline on a motion known in closed form: a straight snake in
// vacuum, joints held straight by the computed-torque controller with no
// gait, released with a base velocity, translates at that velocity with zero
// joint torque.
TEST(Metrics, SimulatedFreeTranslationInVacuum) {
  SnakeParams p;
  p.links = 6;
  const System sys(buildSnake(p), {}, NoGait{}, ComputedTorqueControl{});
  Data data = sys.makeData();
  sys.setInitialState(data, 0.0, Vec3(0.2, 0.1, 0.3), false, false);
  const Vec2 u(0.05, 0.02);
  data.v.head<2>() = u;
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kRK4;
  ip.dt = 1e-3;
  RunOptions ro;
  ro.duration = 2.0;
  ro.output_rate = 10.0;
  const RunResult r = simulate(sys, data, ip, ro);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_NEAR(r.metrics.average_speed_m_per_s, u.norm(), kExactTol);
  EXPECT_NEAR(r.metrics.forward_velocity_m_per_s, u.dot(Vec2(std::cos(0.3), std::sin(0.3))), kExactTol);
  EXPECT_LE(r.metrics.energy_abs_J, kZeroWorkTol);
  EXPECT_EQ(r.trajectory.rows(), 21u);
}


// paper 000 sec. 4.2's "got over the stair" rule (StairRule): a robot that
// advances and passes the far edge climbed; one that creeps to a wall and
// rocks there is stuck from when it last advanced by more than the stall advance.
TEST(Metrics, StairCrossingClimbedAndStuck) {
  StairRule rule;
  rule.x_far = 0.58;
  constexpr double kDt = 0.01;
  std::vector<double> t, com, tail;
  // 2 cm/s for 60 s: the tail (0.2 m behind the CoM) passes 0.58 m at t = 39 s
  for (int i = 0; i <= 6000; ++i) {
    t.push_back(i * kDt);
    com.push_back(0.2 + 0.02 * i * kDt);
    tail.push_back(0.02 * i * kDt);
  }
  StairCrossing c = stairCrossing(t, com, tail, rule);
  constexpr double kTimeTol = 1.5 * kDt;
  EXPECT_TRUE(c.climbed);
  EXPECT_NEAR(c.climb_time_s, 0.58 / 0.02, kTimeTol);
  EXPECT_TRUE(std::isnan(c.stuck_time_s));
  // 2 cm/s until t = 12 s, then rocking +-4 mm at the gait frequency with no net advance
  for (size_t i = 0; i < t.size(); ++i) {
    const double ti = t[i];
    com[i] = 0.2 + 0.02 * std::min(ti, 12.0) + (ti > 12.0 ? 0.004 * std::sin(std::numbers::pi * (ti - 12.0)) : 0.0);
    tail[i] = com[i] - 0.2;
  }
  c = stairCrossing(t, com, tail, rule);
  EXPECT_FALSE(c.climbed);
  EXPECT_TRUE(std::isnan(c.climb_time_s));
  // the last anchor: where the CoM first exceeded the previous anchor by 1 cm, at or before 12 s
  EXPECT_GT(c.stuck_time_s, 12.0 - rule.stall_advance_m / 0.02 - kTimeTol);
  EXPECT_LE(c.stuck_time_s, 12.0 + kTimeTol);
  // a slow but steady creep (1.5 mm/s: 1.5 cm per 10 s) never stalls
  for (size_t i = 0; i < t.size(); ++i) {
    com[i] = 0.2 + 0.0015 * t[i];
    tail[i] = com[i] - 0.2;
  }
  c = stairCrossing(t, com, tail, rule);
  EXPECT_FALSE(c.climbed);
  EXPECT_TRUE(std::isnan(c.stuck_time_s));
}

}  // namespace
}  // namespace snakesim

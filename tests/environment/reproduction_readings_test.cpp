// The reading switches of docs/reproduction.md (paper 001's control-oriented
// l, paper 004's serpenoid phase, paper 002's eq 14 as printed) and the joint
// limits (environment/joint_limit.hpp): each test fails if its switch or stop
// does nothing.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/control/controller.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/joint_limit.hpp"
#include "snakesim/gaits/gait.hpp"
#include "snakesim/metrics/metrics.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

using std::numbers::pi;

constexpr double kRoundOff = 1e-12;

RunResult runParsed(const Scenario& sc) {
  const auto sys = buildSystem(sc);
  Data d = initialData(sc, *sys);
  RunResult r = runScenario(sc, *sys, d);
  EXPECT_TRUE(r.completed) << r.failure;
  return r;
}

constexpr const char* kCoYaml = R"(
model: control_oriented
robot: {links: 5, link_length: 0.14, link_mass: 0.6597}
environment:
  ground: {model: none}
  water: {}
gait: {type: sinusoid, alpha: 0.3, omega: 2.0, delta: 0.7}
run: {duration: 1}
)";

TEST(ReadingSwitches, ControlOrientedLIsHalfOrWholeLinkLength) {
  const Scenario half = parseScenario(kCoYaml, "co.yaml");
  EXPECT_DOUBLE_EQ(half.water.co.l, 0.07);  // default: Table 1's half length
  const Scenario whole = parseScenario(kCoYaml, "co.yaml", {parseOverride("environment.water.l_reading=link_length")});
  EXPECT_DOUBLE_EQ(whole.water.co.l, 0.14);  // Table 2: the length of a link
  // gait_scale is its own key: the reading changes l only
  EXPECT_DOUBLE_EQ(whole.water.co.gait_scale, half.water.co.gait_scale);
  // the two readings give different swims
  const RunResult a = runParsed(half);
  const RunResult b = runParsed(whole);
  EXPECT_NE(a.metrics.forward_velocity_m_per_s, b.metrics.forward_velocity_m_per_s);
  EXPECT_THROW(parseScenario(kCoYaml, "co.yaml", {parseOverride("environment.water.l_reading=quarter")}), InputError);
}

TEST(ReadingSwitches, Paper004PhaseHasNoHalfLinkShift) {
  // paper 004 eq 8 is paper 002 eq 3 advanced by half a link along the curve:
  // phi_004(s) = phi_002(s + L / (2 n)), and phi_004(0) = A sin(2 K_n pi i / n).
  constexpr int n = 8;
  const double L = 0.8;
  SerpenoidGait g002;
  g002.alpha = 0.6;
  g002.K_n = 1.5;
  g002.speed = 0.1;
  SerpenoidGait g004 = g002;
  g004.phase_reference = SerpenoidGait::PhaseReference::kPaper004;
  JointReference r002, r004;
  for (JointReference* r : {&r002, &r004}) {
    r->phi.resize(n - 1);
    r->phi_dot.resize(n - 1);
    r->phi_ddot.resize(n - 1);
    r->tau.resize(n - 1);
  }
  serpenoidReference(g004, n, L, 0.0, r004);
  const double A = -2.0 * g002.alpha * std::sin(g002.K_n * pi / n);
  for (int j = 0; j < n - 1; ++j) EXPECT_NEAR(r004.phi[j], A * std::sin(2.0 * g002.K_n * pi * (j + 1) / n), kRoundOff);
  const double t_half_link = L / (2.0 * n) / g002.speed;
  for (double t : {0.0, 0.37, 1.9}) {
    serpenoidReference(g004, n, L, t, r004);
    serpenoidReference(g002, n, L, t + t_half_link, r002);
    for (int j = 0; j < n - 1; ++j) {
      EXPECT_NEAR(r004.phi[j], r002.phi[j], kRoundOff);
      EXPECT_NEAR(r004.phi_dot[j], r002.phi_dot[j], kRoundOff);
    }
  }
  serpenoidReference(g002, n, L, 0.0, r002);
  EXPECT_GT(std::abs(r002.phi[0] - r004.phi[0]), 0.01);  // the switch changes the shape
}

TEST(ReadingSwitches, Eq14AsPrintedMultipliesJointTorqueByItsLinksAbsoluteRate) {
  SnakeParams p;
  p.links = 5;
  const System sys(buildSnake(p), {}, SerpenoidGait{}, ComputedTorqueControl{});
  const Model& m = sys.model();
  Data d = sys.makeData();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < m.nv; ++k) {
    d.q[k] = u(rng);
    d.v[k] = u(rng);
  }
  d.qfrc_actuator.setZero();
  for (int j = 0; j < m.njoint(); ++j) d.qfrc_actuator[m.joint_dof[j]] = u(rng);
  forwardKinematics(m, d);
  const LocomotionSample s = locomotionSample(m, d);
  // link i's absolute rate: the heading rate plus the joint rates before it
  double printed = 0.0, net = 0.0, omega = d.v[2];
  for (int j = 0; j < m.njoint(); ++j) {
    const double tau = d.qfrc_actuator[m.joint_dof[j]];
    printed += tau * omega;  // joint i with link i (same index)
    net += tau * d.v[m.joint_dof[j]];
    omega += d.v[m.joint_dof[j]];
  }
  EXPECT_NEAR(s.power_printed, printed, kRoundOff);
  EXPECT_NEAR(s.power_net, net, kRoundOff);
  EXPECT_GT(std::abs(s.power_printed - s.power_net), 1e-3);
}

TEST(JointLimit, TorqueIsZeroInsideRestoresOutsideAndNeverPulls) {
  constexpr double k = 100.0, c = 2.0, lim = 0.5;
  EXPECT_EQ(jointLimitTorque(0.49, 10.0, -lim, lim, k, c), 0.0);
  EXPECT_EQ(jointLimitTorque(-0.49, -10.0, -lim, lim, k, c), 0.0);
  EXPECT_NEAR(jointLimitTorque(0.6, 0.0, -lim, lim, k, c), -10.0, kRoundOff);
  EXPECT_NEAR(jointLimitTorque(-0.6, 0.0, -lim, lim, k, c), 10.0, kRoundOff);
  EXPECT_NEAR(jointLimitTorque(0.6, 1.0, -lim, lim, k, c), -12.0, kRoundOff);
  // leaving the stop fast: the damping would pull outward; the stop only lets go
  EXPECT_EQ(jointLimitTorque(0.51, -10.0, -lim, lim, k, c), 0.0);
  EXPECT_EQ(jointLimitTorque(-0.51, 10.0, -lim, lim, k, c), 0.0);
  // an asymmetric range [-0.2, 0.7]: each bound is its own
  EXPECT_EQ(jointLimitTorque(0.6, 0.0, -0.2, 0.7, k, c), 0.0);
  EXPECT_NEAR(jointLimitTorque(-0.3, 0.0, -0.2, 0.7, k, c), 10.0, kRoundOff);
  EXPECT_NEAR(jointLimitTorque(0.8, 0.0, -0.2, 0.7, k, c), -10.0, kRoundOff);
}

// paper 004's torque wave turns its joints through many turns; a limit of
// 0.5 rad holds them near it, and the stops take energy.
constexpr const char* kTorqueWaveYaml = R"(
robot: {links: 6, link_length: 0.1, link_mass: 1.0}
environment:
  ground: {model: coulomb, mu_t: 0.001, mu_n: 0.9}
gait: {type: torque_wave, tau_max: 0.8, omega: 3}
run: {duration: 4}
output: {rate: 200}
)";

double largestJointAngle(const RunResult& r) {
  double worst = 0.0;
  for (size_t c = 0; c < r.trajectory.columns.size(); ++c) {
    const std::string& name = r.trajectory.columns[c];
    // phi_<i>_rad (not phi_dot_*, phi_ref_*)
    if (name.rfind("phi_", 0) != 0 || name.rfind("phi_dot", 0) == 0 || name.rfind("phi_ref", 0) == 0) continue;
    for (size_t i = 0; i < r.trajectory.rows(); ++i) worst = std::max(worst, std::abs(r.trajectory.at(i, c)));
  }
  return worst;
}

RunResult runYaml(const char* yaml, const std::vector<Override>& ov) {
  return runParsed(parseScenario(yaml, "tw.yaml", ov));
}

TEST(JointLimit, EngagesOnPaper004TorqueWaveAndTakesEnergy) {
  constexpr double kLimit = 0.5;
  // stiff stop: overshoot k^-1 * (torque it holds) is a few hundredths of a rad
  constexpr double kOvershoot = 0.1;
  const RunResult free = runYaml(kTorqueWaveYaml, {});
  ASSERT_GT(largestJointAngle(free), 2.0 * kLimit);  // without limits the joints pass the limit
  const RunResult held = runYaml(kTorqueWaveYaml, {parseOverride("robot.joint_limit=0.5"),
                                                   parseOverride("robot.joint_limit_stiffness=200"),
                                                   parseOverride("robot.joint_limit_damping=1")});
  EXPECT_LT(largestJointAngle(held), kLimit + kOvershoot);
  const int e = held.trajectory.column("joint_limit_energy_J");
  const int n = held.trajectory.column("joint_limit_engaged");
  ASSERT_GE(e, 0);
  ASSERT_GE(n, 0);
  EXPECT_GT(held.trajectory.at(held.trajectory.rows() - 1, e), 0.0);
  double engaged = 0.0;
  for (size_t i = 0; i < held.trajectory.rows(); ++i) engaged = std::max(engaged, held.trajectory.at(i, n));
  EXPECT_GE(engaged, 1.0);
  EXPECT_THROW(parseScenario(kTorqueWaveYaml, "tw.yaml", {parseOverride("robot.joint_limit=-1")}), InputError);
}

}  // namespace
}  // namespace snakesim

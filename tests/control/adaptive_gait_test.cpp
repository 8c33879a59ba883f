// Motor-side PD (paper 000 eq 33) and the adaptive gait controller (eq 35).
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/control/adaptive_gait.hpp"
#include "snakesim/environment/contact.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

// Paper 000's robot on ground with the stair ahead of the head.
std::unique_ptr<System> paperRobot(bool adaptive, double k_c) {
  SnakeParams p;
  p.links = 6;
  p.length = {0.07};
  p.mass = {0.1};
  p.plane = Plane::kVertical;
  Model m = buildSnake(p);
  SeriesElasticParams sp;
  addSeriesElasticActuators(m, sp);
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<TerrainContact>(Terrain({flatGroundPolygon(), stairPolygon(0.47, 0.06, 0.11)}),
                                                ContactParams{}));
  el.push_back(std::make_unique<SeriesElasticSpring>(std::vector<double>{sp.stiffness}));
  PedalWaveGait g;
  g.eta = -2.0 * std::numbers::pi / 5.0;
  AdaptivePedalControl c;
  c.motor.kp = 30.0;
  c.motor.kd = 15.0;
  c.adaptive.k_c = k_c;
  if (adaptive) return std::make_unique<System>(std::move(m), std::move(el), g, c);
  return std::make_unique<System>(std::move(m), std::move(el), g, c.motor);
}

RunResult run(const System& sys, double T) {
  Data d = sys.makeData();
  sys.setInitialState(d, 0.0, Vec3::Zero(), false, false);
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kSemiImplicitEuler;
  ip.dt = 1e-4;
  RunOptions ro;
  ro.duration = T;
  ro.output_rate = 50.0;
  return simulate(sys, d, ip, ro);
}

TEST(MotorPd, IsPaperEquation33) {
  EXPECT_NEAR(motorPdTorque(0.2, 0.1, 0.25, 0.0, 30.0, 15.0), -30.0 * 0.05 + 15.0 * 0.1, 1e-12);
}

TEST(AdaptiveGait, AdmittanceSettlesToTheStaticDeflection) {
  // constant Q_e: Pi -> Pi_n + k_c Q_e / K_d (paper 000 eq 35 at rest)
  AdaptiveGaitParams a;
  a.k_c = 10.1;
  const double Pi_n = -1.2, Q = 0.05;
  double Pi = Pi_n, Pd = 0.0;
  constexpr double kDt = 1e-3;
  for (int k = 0; k < 20000; ++k) {
    Pd += kDt * admittanceAcceleration(Pi, Pd, Pi_n, Q, a);
    Pi += kDt * Pd;
  }
  EXPECT_NEAR(Pi, Pi_n + a.k_c * Q / a.K_d, 1e-9);
}

TEST(AdaptiveGait, ZeroGainReproducesTheOpenLoopGaitExactly) {
  const auto open = paperRobot(false, 0.0);
  const auto adapt = paperRobot(true, 0.0);
  EXPECT_EQ(adapt->controllerNumStates(), 10);
  const RunResult a = run(*open, 3.0), b = run(*adapt, 3.0);
  ASSERT_TRUE(a.completed && b.completed);
  ASSERT_EQ(a.trajectory.rows(), b.trajectory.rows());
  // the same columns (both report contact and springs), then the adaptive law's Pi and Pi - Pi_n per joint
  const size_t na = a.trajectory.columns.size(), nb = b.trajectory.columns.size();
  ASSERT_EQ(nb, na + 10);
  for (size_t c = 0; c < na; ++c) ASSERT_EQ(a.trajectory.columns[c], b.trajectory.columns[c]);
  EXPECT_EQ(b.trajectory.columns[na], "Pi_1_rad");
  EXPECT_EQ(b.trajectory.columns[na + 5], "Pi_dev_1_rad");
  // every shared value identical; k_c = 0 keeps Pi exactly on Pi_n (paper 000 eq 35)
  for (size_t r = 0; r < a.trajectory.rows(); ++r) {
    for (size_t c = 0; c < na; ++c) ASSERT_EQ(a.trajectory.at(r, c), b.trajectory.at(r, c)) << "row " << r << " col " << c;
    for (size_t j = 0; j < 5; ++j) {
      ASSERT_EQ(b.trajectory.at(r, na + j), -2.0 * std::numbers::pi / 5.0);
      ASSERT_EQ(b.trajectory.at(r, na + 5 + j), 0.0);
    }
  }
}

TEST(AdaptiveGait, NonzeroGainBendsTheGaitWithTheSpringTorque) {
  const auto adapt = paperRobot(true, 10.1);
  Data d = adapt->makeData();
  adapt->setInitialState(d, 0.0, Vec3::Zero(), false, false);
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kSemiImplicitEuler;
  ip.dt = 1e-4;
  RunOptions ro;
  ro.duration = 2.0;
  ro.output_rate = 10.0;
  const RunResult r = simulate(*adapt, d, ip, ro);
  ASSERT_TRUE(r.completed) << r.failure;
  const int o = adapt->controllerActOffset();
  double dev = 0.0;
  const auto& ctl = dynamic_cast<const AdaptivePedalController&>(adapt->controller());
  for (int j = 0; j < 5; ++j) dev = std::max(dev, std::abs(d.act[o + j] - ctl.nominalSpatialFrequency(j)));
  EXPECT_GT(dev, 1e-4) << "Pi should leave Pi_n under spring torque";
  // the trajectory's last row reports the same Pi - Pi_n
  const auto& tr = r.trajectory;
  for (int j = 0; j < 5; ++j) {
    const int c = tr.column("Pi_dev_" + std::to_string(j + 1) + "_rad");
    ASSERT_GE(c, 0);
    EXPECT_EQ(tr.at(tr.rows() - 1, c), d.act[o + j] - ctl.nominalSpatialFrequency(j));
  }
}

TEST(AdaptiveGait, RejectsAGaitOtherThanPedalWaveAndMissingRotors) {
  SnakeParams p;
  p.links = 3;
  EXPECT_THROW(System(buildSnake(p), {}, PedalWaveGait{}, MotorPdControl{}), std::invalid_argument);
  EXPECT_THROW(System(buildSnake(p), {}, SerpenoidGait{}, AdaptivePedalControl{}), std::invalid_argument);
}

}  // namespace
}  // namespace snakesim

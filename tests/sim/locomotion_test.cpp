// Whole-system locomotion checks on flat ground (issue 2 tests).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "snakesim/environment/ground.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

// The demo snake of paper 002 (16 links, 0.1 m, 0.1 kg) with a serpenoid gait.
std::unique_ptr<System> demoSnake(GroundFrictionLaw law, double alpha) {
  SnakeParams p;
  p.links = 16;
  p.length = {0.1};
  p.mass = {0.1};
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<GroundFriction>(law));
  SerpenoidGait g;
  g.alpha = alpha;
  g.K_n = 1.0;
  g.speed = 0.2;
  ComputedTorqueControl c;
  c.kp = 400.0;
  c.kd = 40.0;
  return std::make_unique<System>(buildSnake(p), std::move(env), g, c);
}

RunResult runFor(const System& sys, double duration) {
  Data data = sys.makeData();
  sys.setInitialState(data, 0.0, Vec3::Zero(), true, true);
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kRK4;
  ip.dt = 1e-3;
  RunOptions ro;
  ro.duration = duration;
  ro.output_rate = 50.0;
  return simulate(sys, data, ip, ro);
}

TEST(Locomotion, DemoSnakeMovesForwardUnderCoulombAndViscous) {
  const auto coulomb = demoSnake(CoulombFriction{0.01, 0.55, 1e-3}, 0.5);
  const auto viscous = demoSnake(ViscousFriction{1.0, 5.5}, 0.5);
  const RunResult rc = runFor(*coulomb, 8.0);
  const RunResult rv = runFor(*viscous, 8.0);
  ASSERT_TRUE(rc.completed) << rc.failure;
  ASSERT_TRUE(rv.completed) << rv.failure;
  // forward = initial tail-to-head direction; a serpentine wave pushes the snake that way
  EXPECT_GT(rc.metrics.forward_velocity_m_per_s, 0.01) << "coulomb";
  EXPECT_GT(rv.metrics.forward_velocity_m_per_s, 0.01) << "viscous";
  // and most of the CoM motion is forward
  EXPECT_GT(rc.metrics.forward_distance_m, 0.8 * rc.metrics.com_displacement_m);
  EXPECT_GT(rv.metrics.forward_distance_m, 0.8 * rv.metrics.com_displacement_m);
  std::printf("coulomb v=%g P=%g E/d=%g; viscous v=%g\n", rc.metrics.forward_velocity_m_per_s, rc.metrics.average_power_W, rc.metrics.energy_per_distance_J_per_m, rv.metrics.forward_velocity_m_per_s);
  EXPECT_GT(rc.metrics.average_power_W, 0.0);
  EXPECT_GT(rc.metrics.energy_per_distance_J_per_m, 0.0);
}

TEST(Locomotion, IsotropicFrictionMovesFarLessThanAnisotropic) {
  constexpr double kSmallAlpha = 0.2;
  const auto iso = demoSnake(CoulombFriction{0.3, 0.3, 1e-3, /*per_component=*/false}, kSmallAlpha);
  const auto aniso = demoSnake(CoulombFriction{0.01, 0.55, 1e-3}, kSmallAlpha);
  const RunResult ri = runFor(*iso, 6.0);
  const RunResult ra = runFor(*aniso, 6.0);
  ASSERT_TRUE(ri.completed && ra.completed);
  std::printf("iso %g aniso %g\n", ri.metrics.forward_distance_m, ra.metrics.forward_distance_m);
  EXPECT_GT(ra.metrics.forward_distance_m, 0.0);
  EXPECT_LT(std::abs(ri.metrics.forward_distance_m), 0.2 * ra.metrics.forward_distance_m)
      << "iso " << ri.metrics.forward_distance_m << " aniso " << ra.metrics.forward_distance_m;
}

}  // namespace
}  // namespace snakesim

// Invariants of the whole pipeline (System::forward + integrator), issue 2
// "Tests that must hold": without dissipation energy is conserved, with a
// gait running (internal torques only) linear and angular momentum are, and
// (INDEX.md reading notes) a snake in vacuum or under isotropic viscous
// friction of one coefficient per unit mass cannot move its CoM from rest.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/system/system.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

// issue 2: |E(t) - E(0)| / E(0) over 10 s with RK4 at dt = 1e-4.
constexpr double kEnergyRelTol = 1e-7;
constexpr double kEnergyDuration = 10.0;
constexpr double kDt = 1e-4;
// Momentum with a gait: |h(t) - h(0)| / scale, scale = |P0| + |L0| / L_body
// (+ the same for L times L_body), measured about 1e-12 (RK4 truncation).
constexpr double kMomentumRelTol = 1e-9;
constexpr double kMomentumDuration = 5.0;
// CoM from rest: drift bound in m over kRestDuration. The CoM is not a
// linear function of the state (q, v), so RK4 does not keep it exactly: the
// drift is RK4 truncation, measured 2.9e-10 m at dt = 1e-3 and 1.8e-11 m at
// 5e-4 (ratio 16, fourth order), about 3e-14 m at 1e-4.
constexpr double kComDriftTol = 1e-12;
constexpr double kRestDuration = 5.0;
constexpr double kRestDt = 1e-4;
// With anisotropic friction the same gait must move the CoM by at least this
// (so the rest tests are not vacuous: the gait does push the body).
constexpr double kAnisotropicMinDisplacement = 1e-3;
// The gait must drive the joints (N m), or the momentum test is vacuous.
constexpr double kMinGaitTorque = 1e-3;
// Released at rest: CoM speed from System::setInitialState(base_from_momentum).
constexpr double kRestSpeedTol = 1e-14;
// Vertical plane with gravity, no friction or torque: E = K + V conserved.
constexpr double kGravityEnergyDuration = 2.0;

OpenLoopControl openLoop() { return OpenLoopControl{}; }

ComputedTorqueControl computedTorque() {
  ComputedTorqueControl c;
  c.kp = 100.0;
  c.kd = 20.0;
  return c;
}

SinusoidGait testGait() {
  SinusoidGait g;
  g.alpha = 0.6;
  g.omega = 3.0;
  g.delta = 0.8;
  return g;
}

IntegratorParams rk4(double dt) {
  IntegratorParams p;
  p.type = IntegratorParams::Type::kRK4;
  p.dt = dt;
  return p;
}

double totalEnergy(const Model& m, const Data& d) { return kineticEnergy(m, d) + potentialEnergy(m, d); }

TEST(Conservation, EnergyWithoutFrictionGravityOrTorque) {
  std::mt19937 rng(606);
  const System sys(testutil::randomChain(6, rng, Plane::kHorizontal), {}, NoGait{}, openLoop());
  Data data = sys.makeData();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < sys.model().nv; ++i) {
    data.q[i] = u(rng);
    data.v[i] = 2.0 * u(rng);
  }
  auto integ = makeIntegrator(rk4(kDt), sys);
  sys.forward(data);
  const double E0 = totalEnergy(sys.model(), data);
  const Vec3 h0 = momentumWorld(sys.model(), data);
  ASSERT_GT(E0, 0.0);
  double worst = 0.0, worst_h = 0.0;
  const long steps = static_cast<long>(std::llround(kEnergyDuration / kDt));
  for (long k = 0; k < steps; ++k) {
    integ->step(sys, data, kDt);
    // the controller applies no torque: the chain is free
    ASSERT_EQ(data.qfrc_actuator.norm(), 0.0);
    worst = std::max(worst, std::abs(totalEnergy(sys.model(), data) - E0) / E0);
    worst_h = std::max(worst_h, (momentumWorld(sys.model(), data) - h0).norm() / h0.norm());
  }
  std::printf("energy drift over %g s: %.3g relative; momentum %.3g relative\n", kEnergyDuration, worst, worst_h);
  EXPECT_LE(worst, kEnergyRelTol);
  EXPECT_LE(worst_h, kMomentumRelTol);
}

// The same in the vertical plane: gravity is conservative, so K + V is
// constant (checks potentialEnergy against the gravity in the ABA).
TEST(Conservation, EnergyInVerticalPlaneWithGravity) {
  std::mt19937 rng(616);
  const System sys(testutil::randomChain(6, rng, Plane::kVertical), {}, NoGait{}, openLoop());
  Data data = sys.makeData();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < sys.model().nv; ++i) {
    data.q[i] = u(rng);
    data.v[i] = 2.0 * u(rng);
  }
  auto integ = makeIntegrator(rk4(kDt), sys);
  sys.forward(data);
  const double E0 = totalEnergy(sys.model(), data);
  // relative to the kinetic energy gained in the fall, not to E0 (V's zero is arbitrary)
  double worst = 0.0, k_max = kineticEnergy(sys.model(), data);
  const long steps = static_cast<long>(std::llround(kGravityEnergyDuration / kDt));
  for (long k = 0; k < steps; ++k) {
    integ->step(sys, data, kDt);
    worst = std::max(worst, std::abs(totalEnergy(sys.model(), data) - E0));
    k_max = std::max(k_max, kineticEnergy(sys.model(), data));
  }
  std::printf("vertical plane: energy drift %.3g J of max kinetic %.3g J\n", worst, k_max);
  EXPECT_LE(worst, kEnergyRelTol * k_max);
}

// Linear momentum and angular momentum about the world origin with the
// computed-torque controller tracking a sinusoid, no friction, no gravity:
// joint torques are internal, so both are constant. The base starts with a
// random velocity, so both are non-zero.
TEST(Conservation, MomentumWithGaitRunning) {
  std::mt19937 rng(707);
  const System sys(testutil::randomChain(6, rng, Plane::kHorizontal), {}, testGait(), computedTorque());
  Data data = sys.makeData();
  sys.setInitialState(data, 0.0, Vec3(0.3, -0.2, 0.5), true, false);
  data.v[0] = 0.4;
  data.v[1] = -0.3;
  data.v[2] = 1.5;
  // start off the reference so the PD terms work too
  for (int d : sys.model().joint_dof) data.q[d] += 0.1;
  auto integ = makeIntegrator(rk4(kDt), sys);
  sys.forward(data);
  const Vec3 h0 = momentumWorld(sys.model(), data);
  const double Lb = sys.model().totalLength();
  const double scale_P = h0.tail<2>().norm() + std::abs(h0[0]) / Lb;
  const double scale_L = scale_P * Lb;
  double worst_P = 0.0, worst_L = 0.0, max_tau = 0.0;
  const long steps = static_cast<long>(std::llround(kMomentumDuration / kDt));
  for (long k = 0; k < steps; ++k) {
    integ->step(sys, data, kDt);
    const Vec3 h = momentumWorld(sys.model(), data);
    worst_P = std::max(worst_P, (h.tail<2>() - h0.tail<2>()).norm() / scale_P);
    worst_L = std::max(worst_L, std::abs(h[0] - h0[0]) / scale_L);
    max_tau = std::max(max_tau, data.qfrc_actuator.cwiseAbs().maxCoeff());
  }
  std::printf("momentum drift over %g s with the gait: linear %.3g, angular %.3g (max |tau| %.3g N m)\n",
              kMomentumDuration, worst_P, worst_L, max_tau);
  // the gait must actually be driving the joints
  EXPECT_GT(max_tau, kMinGaitTorque);
  EXPECT_LE(worst_P, kMomentumRelTol);
  EXPECT_LE(worst_L, kMomentumRelTol);
}

// Maximum CoM distance from its start over a run of the gait from rest
// (zero linear and angular momentum: System::setInitialState's base_from_momentum).
double comExcursion(std::vector<std::unique_ptr<ForceElement>> env, std::mt19937& rng, double* final_disp) {
  const System sys(testutil::randomChain(6, rng, Plane::kHorizontal), std::move(env), testGait(),
                   computedTorque());
  Data data = sys.makeData();
  sys.setInitialState(data, 0.0, Vec3(0.1, 0.2, 0.3), true, true);
  auto integ = makeIntegrator(rk4(kRestDt), sys);
  sys.forward(data);
  const Vec2 c0 = centerOfMass(sys.model(), data);
  EXPECT_LT(centerOfMassVelocity(sys.model(), data).norm(), kRestSpeedTol) << "not released at rest";
  double worst = 0.0;
  const long steps = static_cast<long>(std::llround(kRestDuration / kRestDt));
  for (long k = 0; k < steps; ++k) {
    integ->step(sys, data, kRestDt);
    worst = std::max(worst, (centerOfMass(sys.model(), data) - c0).norm());
  }
  if (final_disp) *final_disp = (centerOfMass(sys.model(), data) - c0).norm();
  return worst;
}

TEST(Conservation, CenterOfMassStaysPutInVacuum) {
  std::mt19937 rng(808);
  const double drift = comExcursion({}, rng, nullptr);
  std::printf("vacuum: CoM excursion %.3g m\n", drift);
  EXPECT_LE(drift, kComDriftTol);
}

// Isotropic viscous friction with one coefficient per unit mass: the total
// force is -c sum m_i v_i = -c P, so P' = -c P and P(0) = 0 keeps P = 0.
// The chain's masses differ per link (randomChain): the law is per unit mass.
TEST(Conservation, CenterOfMassStaysPutUnderIsotropicViscousFriction) {
  std::mt19937 rng(909);
  std::vector<std::unique_ptr<ForceElement>> iso;
  iso.push_back(std::make_unique<GroundFriction>(ViscousFriction{3.0, 3.0}));
  const double drift = comExcursion(std::move(iso), rng, nullptr);
  // same chain (same seed) with anisotropic friction: the gait does move it
  std::mt19937 rng2(909);
  std::vector<std::unique_ptr<ForceElement>> aniso;
  aniso.push_back(std::make_unique<GroundFriction>(ViscousFriction{1.0, 5.5}));
  double moved = 0.0;
  comExcursion(std::move(aniso), rng2, &moved);
  std::printf("isotropic viscous: CoM excursion %.3g m; anisotropic: moved %.3g m\n", drift, moved);
  EXPECT_LE(drift, kComDriftTol);
  EXPECT_GT(moved, kAnisotropicMinDisplacement);
}

}  // namespace
}  // namespace snakesim

// Pedal wave gait (paper 000 eq 1 and its per-joint form eq 34).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "snakesim/gaits/pedal_wave.hpp"

namespace snakesim {
namespace {

constexpr double kTight = 1e-12;

TEST(PedalWave, MatchesPaperEquationOneWithSnakesimSign) {
  PedalWaveGait g;  // paper 000: A_p = pi/4, omega = pi, eta = -2.2 pi / 5
  EXPECT_NEAR(g.A_p, std::numbers::pi / 4, kTight);
  EXPECT_NEAR(g.eta, -2.2 * std::numbers::pi / 5, kTight);
  JointReference ref;
  ref.resize(5);
  const double t = 0.37;
  pedalWaveReference(g, 6, t, ref);
  for (int j = 1; j <= 5; ++j) {
    // paper 000 eq 1: alpha_j^d = A_p sin(omega t + eta (j - 1)); phi_j = -alpha_j
    const double alpha = g.A_p * std::sin(g.omega * t + g.eta * (j - 1));
    EXPECT_NEAR(ref.phi[j - 1], -alpha, kTight);
  }
  ASSERT_TRUE(gaitPeriod(g).has_value());
  EXPECT_NEAR(*gaitPeriod(g), 2.0, kTight);
}

TEST(PedalWave, RatesAreTheTimeDerivatives) {
  PedalWaveGait g;
  JointReference r0, rp, rm;
  r0.resize(5), rp.resize(5), rm.resize(5);
  constexpr double kH = 1e-5, kFd = 1e-7;
  const double t = 1.3;
  pedalWaveReference(g, 6, t, r0);
  pedalWaveReference(g, 6, t + kH, rp);
  pedalWaveReference(g, 6, t - kH, rm);
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(r0.phi_dot[j], (rp.phi[j] - rm.phi[j]) / (2 * kH), kFd);
    EXPECT_NEAR(r0.phi_ddot[j], (rp.phi_dot[j] - rm.phi_dot[j]) / (2 * kH), kFd);
  }
}

// eq 34 with constant Pi equals eq 1; with Pi(t) its rates carry the chain rule.
TEST(PedalWave, PerJointFormWithVaryingSpatialFrequency) {
  PedalWaveGait g;
  JointReference a, b;
  a.resize(5), b.resize(5);
  const std::vector<double> eta(5, g.eta), zero(5, 0.0);
  pedalWaveReference(g, 6, 0.8, a);
  pedalWaveReference(g, 5, 0.8, eta.data(), zero.data(), zero.data(), b);
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(a.phi[j], b.phi[j]);
    EXPECT_NEAR(a.phi_dot[j], b.phi_dot[j], kTight);
    EXPECT_NEAR(a.phi_ddot[j], b.phi_ddot[j], kTight);
  }
  // eta_j(t) = e0 + e1 t + e2 t^2 / 2
  const double e0 = -1.2, e1 = 0.3, e2 = -0.7;
  auto at = [&](double t, JointReference& r) {
    std::vector<double> E(5, e0 + e1 * t + 0.5 * e2 * t * t), Ed(5, e1 + e2 * t), Edd(5, e2);
    pedalWaveReference(g, 5, t, E.data(), Ed.data(), Edd.data(), r);
  };
  JointReference r0, rp, rm;
  r0.resize(5), rp.resize(5), rm.resize(5);
  constexpr double kH = 1e-5, kFd = 1e-6;
  at(0.6, r0);
  at(0.6 + kH, rp);
  at(0.6 - kH, rm);
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(r0.phi_dot[j], (rp.phi[j] - rm.phi[j]) / (2 * kH), kFd);
    EXPECT_NEAR(r0.phi_ddot[j], (rp.phi_dot[j] - rm.phi_dot[j]) / (2 * kH), kFd);
  }
}


// gait.phase: a starting phase psi is the same wave psi / omega later in time
TEST(PedalWave, StartingPhaseShiftsTheWaveInTime) {
  PedalWaveGait g, shifted;
  shifted.phase = 2.0 * std::numbers::pi / 3.0;
  JointReference a, b;
  a.resize(5);
  b.resize(5);
  const double t = 0.37;
  pedalWaveReference(shifted, 6, t, b);
  pedalWaveReference(g, 6, t + shifted.phase / g.omega, a);
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(b.phi[j], a.phi[j], kTight);
    EXPECT_NEAR(b.phi_dot[j], a.phi_dot[j], kTight);
  }
  pedalWaveReference(g, 6, t, a);
  EXPECT_GT(std::abs(b.phi[2] - a.phi[2]), 0.1) << "the phase must move the reference";
}

}  // namespace
}  // namespace snakesim

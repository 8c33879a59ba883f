// Gaits (gaits/gait.hpp): the serpenoid curve (paper 002 eqs 1-5, paper 004
// eqs 7-8 with its trapezoidal s profile), the general sinusoid (paper 001
// eq 22) and the travelling torque wave (paper 004 eq 14).
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/gaits/gait.hpp"

namespace snakesim {
namespace {

using std::numbers::pi;

// Central differences with step kFdStep: truncation ~h^2 |phi'''| / 6 and
// round-off ~1e-16 / h, both far below kFdTol (relative to 1 + |value|).
constexpr double kFdStep = 1e-5;
constexpr double kFdTol = 1e-7;
// Closed-form identities (amplitudes, integrals of curvature, profile values).
constexpr double kExactTol = 1e-12;
// Quadrature of the curvature (composite Simpson, kSimpsonIntervals per link).
constexpr int kSimpsonIntervals = 400;
constexpr double kQuadratureTol = 1e-11;
// Slack on the bound |f(t0 + e) - f(t0 - e)| <= 2 e max|f'|.
constexpr double kLipschitzSlack = 1.0 + 1e-6;
// Periodicity and wave shifts: round-off of sin at arguments up to ~50 rad.
constexpr double kPeriodicTol = 1e-10;

JointReference makeRef(int n) {
  JointReference r;
  r.resize(n - 1);
  return r;
}

// Checks phi_dot and phi_ddot of a reference function against central
// differences of phi and phi_dot at time t.
template <class RefFn>
void expectDerivativesMatchFiniteDifferences(const RefFn& ref_at, int n, double t, const char* what) {
  JointReference r = makeRef(n), rp = makeRef(n), rm = makeRef(n);
  ref_at(t, r);
  ref_at(t + kFdStep, rp);
  ref_at(t - kFdStep, rm);
  for (int j = 0; j < n - 1; ++j) {
    const double fd1 = (rp.phi[j] - rm.phi[j]) / (2.0 * kFdStep);
    const double fd2 = (rp.phi_dot[j] - rm.phi_dot[j]) / (2.0 * kFdStep);
    EXPECT_NEAR(r.phi_dot[j], fd1, kFdTol * (1.0 + std::abs(fd1))) << what << " joint " << j << " t " << t;
    EXPECT_NEAR(r.phi_ddot[j], fd2, kFdTol * (1.0 + std::abs(fd2))) << what << " joint " << j << " t " << t;
  }
}

// ---- serpenoid ------------------------------------------------------------------

TEST(SerpenoidGait, DerivativesMatchFiniteDifferencesAtConstantSpeed) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> t(0.0, 10.0);
  for (double K_n : {1.0, 2.0}) {
    SerpenoidGait g;
    g.alpha = 0.6;
    g.K_n = K_n;
    g.speed = 0.3;
    constexpr int kN = 16;
    constexpr double kL = 1.6;
    const auto at = [&](double time, JointReference& r) { serpenoidReference(g, kN, kL, time, r); };
    for (int k = 0; k < 20; ++k) expectDerivativesMatchFiniteDifferences(at, kN, t(rng), "serpenoid");
  }
}

TEST(SerpenoidGait, DerivativesMatchFiniteDifferencesOnTrapezoidalProfile) {
  SerpenoidGait g;
  g.alpha = 60.0 * pi / 180.0;  // paper 004: alpha_0 = 60 deg, K_n = 1, T = 8 s, a = 1 m/s^2
  g.K_n = 1.0;
  g.accel = 1.0;
  g.profile_T = 8.0;
  constexpr int kN = 20;
  constexpr double kL = 2.0;
  const auto at = [&](double time, JointReference& r) { serpenoidReference(g, kN, kL, time, r); };
  // inside each phase (s'' is discontinuous at 0.8, 7.2 and 8 s)
  for (double time : {0.3, 0.79, 0.81, 4.0, 7.1, 7.3, 7.9, 8.5}) expectDerivativesMatchFiniteDifferences(at, kN, time, "trapezoid");
}

TEST(SerpenoidGait, TrapezoidalProfileIsContinuousWithTheRightSpeeds) {
  SerpenoidGait g;
  g.accel = 1.0;
  g.profile_T = 8.0;
  const double a = g.accel, T = g.profile_T;
  const double v_cruise = a * T / 10.0;
  constexpr double kEps = 1e-9;
  for (double t0 : {0.1 * T, 0.9 * T, T}) {
    const CurveMotion lo = serpenoidCurveMotion(g, t0 - kEps), hi = serpenoidCurveMotion(g, t0 + kEps);
    // s and s' continuous (s'' jumps by a at each switch)
    EXPECT_NEAR(lo.s, hi.s, 2.0 * kEps * v_cruise * kLipschitzSlack) << "t0 " << t0;
    EXPECT_NEAR(lo.s_dot, hi.s_dot, 2.0 * kEps * a * kLipschitzSlack) << "t0 " << t0;
  }
  // phases: accelerate at a, cruise at a T / 10, decelerate to rest at T
  EXPECT_DOUBLE_EQ(serpenoidCurveMotion(g, 0.05 * T).s_ddot, a);
  EXPECT_NEAR(serpenoidCurveMotion(g, 0.5 * T).s_dot, v_cruise, kExactTol);
  EXPECT_DOUBLE_EQ(serpenoidCurveMotion(g, 0.5 * T).s_ddot, 0.0);
  EXPECT_DOUBLE_EQ(serpenoidCurveMotion(g, 0.95 * T).s_ddot, -a);
  EXPECT_NEAR(serpenoidCurveMotion(g, T - kEps).s_dot, 0.0, 2.0 * kEps * a);
  // final speed zero and the body stays at s(T) = 0.9 T v_cruise = 0.09 a T^2
  for (double t : {T, T + 1.0, 2.0 * T}) {
    const CurveMotion cm = serpenoidCurveMotion(g, t);
    EXPECT_EQ(cm.s_dot, 0.0);
    EXPECT_EQ(cm.s_ddot, 0.0);
    EXPECT_NEAR(cm.s, 0.09 * a * T * T, kExactTol);
  }
  // s' is the derivative of s and s'' of s' inside the phases
  for (double t : {0.03 * T, 0.5 * T, 0.93 * T}) {
    const CurveMotion c = serpenoidCurveMotion(g, t), p = serpenoidCurveMotion(g, t + kFdStep),
                      m = serpenoidCurveMotion(g, t - kFdStep);
    EXPECT_NEAR(c.s_dot, (p.s - m.s) / (2.0 * kFdStep), kFdTol);
    EXPECT_NEAR(c.s_ddot, (p.s_dot - m.s_dot) / (2.0 * kFdStep), kFdTol);
  }
}

// paper 002 eq 2: phi_i is the integral of the curvature rho(u) =
// -(2 K_n pi alpha / L) sin(2 K_n pi u / L) over [s + (i-1) l, s + i l], l = L / n,
// so eq 3 must equal a quadrature of eq 2, and the joint angles sum to the
// integral over [s, s + (n-1) l].
double curvatureIntegral(double alpha, double K_n, double L, double a, double b, int links_spanned = 1) {
  const auto rho = [&](double u) { return -(2.0 * K_n * pi * alpha / L) * std::sin(2.0 * K_n * pi * u / L); };
  const int m = kSimpsonIntervals * links_spanned;
  const double h = (b - a) / m;
  double sum = rho(a) + rho(b);
  for (int k = 1; k < m; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * rho(a + k * h);
  return sum * h / 3.0;
}

TEST(SerpenoidGait, JointAnglesAreIntegralsOfCurvature) {
  for (int n : {6, 16, 20}) {
    for (double K_n : {1.0, 2.0, 1.5}) {
      SerpenoidGait g;
      g.alpha = 0.5;
      g.K_n = K_n;
      g.speed = 0.1;
      const double L = 0.1 * n, l = L / n;
      for (double t : {0.0, 1.3, 7.7}) {
        JointReference r = makeRef(n);
        serpenoidReference(g, n, L, t, r);
        const double s = g.speed * t;
        double sum = 0.0;
        for (int i = 1; i <= n - 1; ++i) {
          EXPECT_NEAR(r.phi[i - 1], curvatureIntegral(g.alpha, K_n, L, s + (i - 1) * l, s + i * l), kQuadratureTol)
              << "n " << n << " K_n " << K_n << " joint " << i;
          sum += r.phi[i - 1];
        }
        EXPECT_NEAR(sum, curvatureIntegral(g.alpha, K_n, L, s, s + (n - 1) * l, n - 1), kQuadratureTol * n);
      }
    }
  }
}

TEST(SerpenoidGait, PeriodicWithPeriodLOverKnSpeed) {
  SerpenoidGait g;
  g.K_n = 2.0;
  g.speed = 0.25;
  constexpr int kN = 16;
  constexpr double kL = 1.6;
  const auto T = gaitPeriod(g, kL);
  ASSERT_TRUE(T.has_value());
  EXPECT_NEAR(*T, kL / (g.K_n * g.speed), kExactTol);
  JointReference a = makeRef(kN), b = makeRef(kN);
  serpenoidReference(g, kN, kL, 0.37, a);
  serpenoidReference(g, kN, kL, 0.37 + *T, b);
  EXPECT_LE((a.phi - b.phi).norm(), kPeriodicTol);
  EXPECT_LE((a.phi_dot - b.phi_dot).norm(), kPeriodicTol);
  g.accel = 1.0;
  EXPECT_FALSE(gaitPeriod(g, kL).has_value()) << "the trapezoidal profile is not periodic";
}

// ---- general sinusoid, paper 001 eq 22 -------------------------------------------

TEST(SinusoidGait, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> t(0.0, 10.0);
  for (auto scaling : {SinusoidGait::Scaling::kLateralUndulation, SinusoidGait::Scaling::kEelLike}) {
    SinusoidGait g;
    g.alpha = 0.7;
    g.omega = 2.5;
    g.delta = 0.9;
    g.phi0 = 0.15;
    g.scaling = scaling;
    constexpr int kN = 10;
    const auto at = [&](double time, JointReference& r) { sinusoidReference(g, kN, time, r); };
    for (int k = 0; k < 20; ++k) expectDerivativesMatchFiniteDifferences(at, kN, t(rng), "sinusoid");
  }
}

// Amplitude of joint i from two samples a quarter period apart:
// phi - phi0 = A sin(psi) and A cos(psi), so A = hypot of the two.
TEST(SinusoidGait, AmplitudesOfLateralUndulationAndEelLike) {
  SinusoidGait g;
  g.alpha = 0.5;
  g.omega = 2.0;
  g.delta = 0.7;
  g.phi0 = -0.2;
  const double quarter = 0.25 * 2.0 * pi / g.omega;
  for (int n : {5, 10, 20}) {
    for (auto scaling : {SinusoidGait::Scaling::kLateralUndulation, SinusoidGait::Scaling::kEelLike}) {
      g.scaling = scaling;
      JointReference a = makeRef(n), b = makeRef(n), c = makeRef(n);
      sinusoidReference(g, n, 0.3, a);
      sinusoidReference(g, n, 0.3 + quarter, b);
      sinusoidReference(g, n, 0.3 + 2.0 * quarter, c);
      for (int i = 1; i <= n - 1; ++i) {
        const double A = std::hypot(a.phi[i - 1] - g.phi0, b.phi[i - 1] - g.phi0);
        // paper 001 eq 22: g(i, n) = 1 or (n - i) / (n + 1), i = 1 .. n-1
        const double expected =
            scaling == SinusoidGait::Scaling::kEelLike ? g.alpha * (n - i) / (n + 1.0) : g.alpha;
        EXPECT_NEAR(A, expected, kExactTol) << "n " << n << " joint " << i;
        // phi_0 is the mean: samples half a period apart average to it
        EXPECT_NEAR(0.5 * (a.phi[i - 1] + c.phi[i - 1]), g.phi0, kExactTol);
      }
      // phase: joint i+1 lags joint i by delta, phi_i = A sin(omega t + (i-1) delta) + phi0
      EXPECT_NEAR(std::atan2(a.phi[1] - g.phi0, b.phi[1] - g.phi0) - std::atan2(a.phi[0] - g.phi0, b.phi[0] - g.phi0),
                  g.delta, kExactTol);
    }
  }
  const auto T = gaitPeriod(g);
  ASSERT_TRUE(T.has_value());
  EXPECT_NEAR(*T, 2.0 * pi / g.omega, kExactTol);
}

// ---- travelling torque wave, paper 004 eq 14 -------------------------------------

TEST(TorqueWaveGait, TravellingWaveOfEq14) {
  TorqueWaveGait g;
  g.tau_max = 0.8;
  g.omega = 3.0;
  constexpr int kN = 20;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> t(0.0, 10.0);
  for (int k = 0; k < 50; ++k) {
    const double time = t(rng);
    JointReference r = makeRef(kN), shifted = makeRef(kN), rp = makeRef(kN), rm = makeRef(kN);
    torqueWaveReference(g, kN, time, r);
    // a wave: joint i+1 at t + 2 pi / (n omega) repeats joint i at t
    torqueWaveReference(g, kN, time + 2.0 * pi / (kN * g.omega), shifted);
    torqueWaveReference(g, kN, time + kFdStep, rp);
    torqueWaveReference(g, kN, time - kFdStep, rm);
    for (int j = 0; j < kN - 1; ++j) {
      const int i = j + 1;
      EXPECT_NEAR(r.tau[j], g.tau_max * std::sin(2.0 * pi * i / kN - g.omega * time), kExactTol);
      EXPECT_LE(std::abs(r.tau[j]), g.tau_max);
      if (j + 1 < kN - 1) {
        EXPECT_NEAR(shifted.tau[j + 1], r.tau[j], kPeriodicTol);
      }
      // its rate is -omega tau_max cos(...): the derivative of eq 14
      EXPECT_NEAR((rp.tau[j] - rm.tau[j]) / (2.0 * kFdStep),
                  -g.omega * g.tau_max * std::cos(2.0 * pi * i / kN - g.omega * time), kFdTol);
      // open loop: no angle reference
      EXPECT_EQ(r.phi[j], 0.0);
      EXPECT_EQ(r.phi_dot[j], 0.0);
      EXPECT_EQ(r.phi_ddot[j], 0.0);
    }
  }
  const auto T = gaitPeriod(g);
  ASSERT_TRUE(T.has_value());
  EXPECT_NEAR(*T, 2.0 * pi / g.omega, kExactTol);
}

}  // namespace
}  // namespace snakesim

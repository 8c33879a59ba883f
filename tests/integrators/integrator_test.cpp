// Convergence order and error control of the integrators (issue 2 item 6 and
// "Tests that must hold": RK4 error falls by about 16 when the step halves;
// Dormand-Prince meets its tolerance on a problem with a known solution).
//
// Problems:
//  - a single free rod (no gravity, no friction): the CoM moves on a straight
//    line at constant velocity and the rod spins at constant rate, so the
//    engine's coordinates (tail end x, y and heading) are known in closed form;
//  - a free 2-link chain, a genuinely nonlinear problem, against a reference
//    computed with RK4 at a step 64 times finer (its error ~1e-15).
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "snakesim/integrators/integrator.hpp"
#include "snakesim/sim/simulate.hpp"
#include "snakesim/system/system.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

// Order ratios e(h) / e(h/2): RK4 16, semi-implicit Euler 2.
constexpr double kRk4RatioMin = 12.0, kRk4RatioMax = 20.0;
constexpr double kEulerRatioMin = 1.7, kEulerRatioMax = 2.3;
// The errors the ratios are taken from must be well above round-off, which
// accumulates to ~1e-13 over these runs (at most a few thousand steps).
constexpr double kMinErrorForRatio = 1e-11;
// Dormand-Prince: global error per component below this many times the
// local tolerance scale atol + rtol |x| (error accumulates over many steps).
constexpr double kDpToleranceFactor = 10.0;
// Landing on the end time exactly (s).
constexpr double kTimeTol = 1e-12;

OpenLoopControl openLoop() { return OpenLoopControl{}; }

// ---- single free rod with a closed-form motion -------------------------------
struct Rod {
  double l = 0.3, m = 0.5, d = 0.12, J = 0.004;  // CoM off-centre: base point moves on a trochoid
  double theta0 = 0.3, omega = 6.0;               // rad, rad/s
  Vec2 c0{0.1, -0.2}, vc{0.4, 0.25};              // CoM position (m) and velocity (m/s)

  System system() const {
    SnakeParams p;
    p.links = 1;
    p.length = {l};
    p.mass = {m};
    p.com_offset = {d};
    p.inertia = {J};
    return System(buildSnake(p), {}, NoGait{}, openLoop());
  }
  // exact state (x_b, y_b, theta, their rates) at time t: tail = CoM - d e(theta)
  Eigen::VectorXd exact(double t) const {
    const double th = theta0 + omega * t;
    Eigen::VectorXd x(6);
    x << c0.x() + vc.x() * t - d * std::cos(th), c0.y() + vc.y() * t - d * std::sin(th), th,
        vc.x() + d * omega * std::sin(th), vc.y() - d * omega * std::cos(th), omega;
    return x;
  }
  void setInitial(Data& data) const {
    const Eigen::VectorXd x = exact(0.0);
    data.time = 0.0;
    data.q = x.head(3);
    data.v = x.tail(3);
  }
};

Eigen::VectorXd stateOf(const Data& data) {
  Eigen::VectorXd x(data.q.size() + data.v.size());
  x << data.q, data.v;
  return x;
}

IntegratorParams params(IntegratorParams::Type type, double dt) {
  IntegratorParams p;
  p.type = type;
  p.dt = dt;
  return p;
}

// Max-norm error at t_end of a fixed-step run of the rod.
double rodError(IntegratorParams::Type type, double h, double t_end) {
  const Rod rod;
  const System sys = rod.system();
  Data data = sys.makeData();
  rod.setInitial(data);
  auto integ = makeIntegrator(params(type, h), sys);
  testutil::integrateTo(sys, data, *integ, t_end);
  EXPECT_NEAR(data.time, t_end, kTimeTol);
  return (stateOf(data) - rod.exact(t_end)).cwiseAbs().maxCoeff();
}

TEST(IntegratorOrder, Rk4OnFreeRodIsFourthOrder) {
  constexpr double kT = 2.0;
  const double e1 = rodError(IntegratorParams::Type::kRK4, 0.05, kT);
  const double e2 = rodError(IntegratorParams::Type::kRK4, 0.025, kT);
  const double e3 = rodError(IntegratorParams::Type::kRK4, 0.0125, kT);
  std::printf("rk4 rod: errors %.3g %.3g %.3g, ratios %.3f %.3f\n", e1, e2, e3, e1 / e2, e2 / e3);
  ASSERT_GT(e3, kMinErrorForRatio);
  EXPECT_GE(e1 / e2, kRk4RatioMin);
  EXPECT_LE(e1 / e2, kRk4RatioMax);
  EXPECT_GE(e2 / e3, kRk4RatioMin);
  EXPECT_LE(e2 / e3, kRk4RatioMax);
}

TEST(IntegratorOrder, SemiImplicitEulerOnFreeRodIsFirstOrder) {
  constexpr double kT = 2.0;
  const double e1 = rodError(IntegratorParams::Type::kSemiImplicitEuler, 2e-3, kT);
  const double e2 = rodError(IntegratorParams::Type::kSemiImplicitEuler, 1e-3, kT);
  std::printf("semi-implicit euler rod: errors %.3g %.3g, ratio %.3f\n", e1, e2, e1 / e2);
  ASSERT_GT(e2, kMinErrorForRatio);
  EXPECT_GE(e1 / e2, kEulerRatioMin);
  EXPECT_LE(e1 / e2, kEulerRatioMax);
}

// ---- free 2-link chain against a fine reference -------------------------------
System twoLinkSystem() {
  SnakeParams p;
  p.links = 2;
  p.length = {0.2, 0.15};
  p.mass = {0.3, 0.2};
  return System(buildSnake(p), {}, NoGait{}, openLoop());
}

void twoLinkInitial(Data& data) {
  data.time = 0.0;
  data.q << 0.0, 0.0, 0.2, 0.9;
  data.v << 0.3, -0.1, 1.0, -2.5;
}

Eigen::VectorXd twoLinkState(IntegratorParams::Type type, double h, double t_end) {
  const System sys = twoLinkSystem();
  Data data = sys.makeData();
  twoLinkInitial(data);
  auto integ = makeIntegrator(params(type, h), sys);
  testutil::integrateTo(sys, data, *integ, t_end);
  return stateOf(data);
}

TEST(IntegratorOrder, Rk4OnTwoLinkChainIsFourthOrder) {
  // measured in the asymptotic range: at twice these velocities (or T) the
  // ratios are 20-25, still falling towards 16 as h shrinks
  constexpr double kT = 0.5, kH = 0.02;
  const Eigen::VectorXd ref = twoLinkState(IntegratorParams::Type::kRK4, kH / 64.0, kT);
  const double e1 = (twoLinkState(IntegratorParams::Type::kRK4, kH, kT) - ref).cwiseAbs().maxCoeff();
  const double e2 = (twoLinkState(IntegratorParams::Type::kRK4, kH / 2, kT) - ref).cwiseAbs().maxCoeff();
  const double e3 = (twoLinkState(IntegratorParams::Type::kRK4, kH / 4, kT) - ref).cwiseAbs().maxCoeff();
  std::printf("rk4 2-link: errors %.3g %.3g %.3g, ratios %.3f %.3f\n", e1, e2, e3, e1 / e2, e2 / e3);
  ASSERT_GT(e3, kMinErrorForRatio);
  EXPECT_GE(e1 / e2, kRk4RatioMin);
  EXPECT_LE(e1 / e2, kRk4RatioMax);
  EXPECT_GE(e2 / e3, kRk4RatioMin);
  EXPECT_LE(e2 / e3, kRk4RatioMax);
}

TEST(IntegratorOrder, SemiImplicitEulerOnTwoLinkChainIsFirstOrder) {
  constexpr double kT = 1.0, kH = 1e-3;
  const Eigen::VectorXd ref = twoLinkState(IntegratorParams::Type::kRK4, 1e-4, kT);
  const double e1 = (twoLinkState(IntegratorParams::Type::kSemiImplicitEuler, kH, kT) - ref).cwiseAbs().maxCoeff();
  const double e2 =
      (twoLinkState(IntegratorParams::Type::kSemiImplicitEuler, kH / 2, kT) - ref).cwiseAbs().maxCoeff();
  std::printf("semi-implicit euler 2-link: errors %.3g %.3g, ratio %.3f\n", e1, e2, e1 / e2);
  ASSERT_GT(e2, kMinErrorForRatio);
  EXPECT_GE(e1 / e2, kEulerRatioMin);
  EXPECT_LE(e1 / e2, kEulerRatioMax);
}

// ---- Dormand-Prince 5(4) --------------------------------------------------------
struct DpRun {
  double worst_scaled;  // max_i |x_i - exact_i| / (atol + rtol max|x_i|)
  long steps;
  long rejected;
};

DpRun dpRod(double rtol, double atol, double t_end) {
  const Rod rod;
  const System sys = rod.system();
  Data data = sys.makeData();
  rod.setInitial(data);
  IntegratorParams p = params(IntegratorParams::Type::kDormandPrince, 1e-3);
  p.rtol = rtol;
  p.atol = atol;
  auto integ = makeIntegrator(p, sys);
  const long steps = testutil::integrateTo(sys, data, *integ, t_end);
  const Eigen::VectorXd x = stateOf(data), ex = rod.exact(t_end);
  double worst = 0.0;
  for (int i = 0; i < x.size(); ++i)
    worst = std::max(worst, std::abs(x[i] - ex[i]) / (atol + rtol * std::max(std::abs(x[i]), std::abs(ex[i]))));
  return {worst, steps, integ->rejected()};
}

TEST(DormandPrince, MeetsToleranceOnKnownSolution) {
  constexpr double kT = 3.0;
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    const DpRun r = dpRod(rtol, 1e-3 * rtol, kT);
    std::printf("dormand-prince rtol %.0e: global error %.3g x tolerance, %ld steps, %ld rejected\n", rtol,
                r.worst_scaled, r.steps, r.rejected);
    EXPECT_LE(r.worst_scaled, kDpToleranceFactor) << "rtol " << rtol;
  }
}

TEST(DormandPrince, LooserToleranceTakesFewerSteps) {
  constexpr double kT = 3.0;
  const DpRun loose = dpRod(1e-4, 1e-7, kT), tight = dpRod(1e-8, 1e-11, kT);
  EXPECT_LT(loose.steps, tight.steps);
  // for a 5th-order method the step count grows about as tol^(-1/5): x10^4 -> x6.3
  EXPECT_GT(static_cast<double>(tight.steps) / loose.steps, 3.0);
}

TEST(DormandPrince, MeetsToleranceOnTwoLinkChain) {
  constexpr double kT = 1.0;
  const Eigen::VectorXd ref = twoLinkState(IntegratorParams::Type::kRK4, 1e-4, kT);  // error ~1e-12
  constexpr double kRtol = 1e-7, kAtol = 1e-10;
  const System sys = twoLinkSystem();
  Data data = sys.makeData();
  twoLinkInitial(data);
  IntegratorParams p = params(IntegratorParams::Type::kDormandPrince, 1e-3);
  p.rtol = kRtol;
  p.atol = kAtol;
  auto integ = makeIntegrator(p, sys);
  testutil::integrateTo(sys, data, *integ, kT);
  const Eigen::VectorXd x = stateOf(data);
  double worst = 0.0;
  for (int i = 0; i < x.size(); ++i)
    worst = std::max(worst, std::abs(x[i] - ref[i]) / (kAtol + kRtol * std::abs(ref[i])));
  std::printf("dormand-prince 2-link: global error %.3g x tolerance\n", worst);
  EXPECT_LE(worst, kDpToleranceFactor);
}

// ---- a fixed step is honoured or refused (issue 18 item 2) --------------------------
// Once dt 0.02, 0.1 and 0.5 s at output.rate 100 all ran 0.01 s steps and
// reported their own dt. A fixed step must tile the output interval and the
// duration: then every step is dt.

TEST(FixedStepGrid, StepLongerThanTheOutputIntervalIsRefusedNamingBothKeys) {
  const auto p = fixedStepGridProblem(params(IntegratorParams::Type::kRK4, 0.1), 1.0, 100.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->key, "output.rate");
  EXPECT_NE(p->what.find("integrator.dt = 0.1 s"), std::string::npos) << p->what;
  EXPECT_NE(p->what.find("1/output.rate = 0.01 s"), std::string::npos) << p->what;
}

TEST(FixedStepGrid, StepThatDoesNotTileTheIntervalOrTheDurationIsRefused) {
  const auto ragged = fixedStepGridProblem(params(IntegratorParams::Type::kSemiImplicitEuler, 3e-4), 1.2, 100.0);
  ASSERT_TRUE(ragged.has_value());
  EXPECT_EQ(ragged->key, "output.rate");
  EXPECT_NE(ragged->what.find("33.3333 steps"), std::string::npos) << ragged->what;
  const auto tail = fixedStepGridProblem(params(IntegratorParams::Type::kRK4, 1e-4), 1.5e-4, 0.0);
  ASSERT_TRUE(tail.has_value());
  EXPECT_EQ(tail->key, "run.duration");
}

TEST(FixedStepGrid, WholeNumbersOfStepsAndAdaptiveMethodsAreAccepted) {
  // 16 s at 1e-4 with rows at 100 Hz: the experiment files' setting (round-off in 0.01 / 1e-4)
  EXPECT_FALSE(fixedStepGridProblem(params(IntegratorParams::Type::kRK4, 1e-4), 16.0, 100.0).has_value());
  EXPECT_FALSE(fixedStepGridProblem(params(IntegratorParams::Type::kRK4, 0.01), 1.0, 100.0).has_value());
  EXPECT_FALSE(fixedStepGridProblem(params(IntegratorParams::Type::kRK4, 1e-3), 0.7, 0.0).has_value());
  // an adaptive method's dt is its first step: it lands on the rows by design
  EXPECT_FALSE(fixedStepGridProblem(params(IntegratorParams::Type::kDormandPrince, 0.1), 1.0, 100.0).has_value());
}

TEST(FixedStepGrid, SimulateRefusesARaggedStepAndTakesEveryStepAtDt) {
  const System sys = twoLinkSystem();
  RunOptions ro;
  ro.duration = 0.2;
  ro.output_rate = 100.0;
  Data data = sys.makeData();
  twoLinkInitial(data);
  EXPECT_THROW(simulate(sys, data, params(IntegratorParams::Type::kRK4, 0.02), ro), std::invalid_argument);
  // dt 0.005 and 0.0025: 40 and 80 steps, each of dt (the old clamp made no difference above 0.01)
  for (double dt : {0.005, 0.0025}) {
    Data d = sys.makeData();
    twoLinkInitial(d);
    const RunResult r = simulate(sys, d, params(IntegratorParams::Type::kRK4, dt), ro);
    EXPECT_EQ(r.steps, std::lround(ro.duration / dt));
    EXPECT_NEAR(r.step_min_s, dt, 1e-12);
    EXPECT_NEAR(r.step_max_s, dt, 1e-12);
  }
}

}  // namespace
}  // namespace snakesim

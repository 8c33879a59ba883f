// SUNDIALS integrators (ARKODE TR-BDF2, CVODE BDF) behind the Integrator interface.
#include "snakesim/integrators/sundials.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "snakesim/environment/hydrodynamics.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

constexpr double kOutputTimeTol = 1e-12;  // output rows land on the output grid

// The paper 001 complex-model swimmer (N links, 2l = 0.14 m, m = 0.6597 kg).
std::unique_ptr<System> swimmer(int n, const ComponentSpec& ctl) {
  SnakeParams sp;
  sp.links = n;
  sp.length = {0.14};
  sp.mass = {0.6597};
  HydroParams hp;
  HydroCoefficients c;
  c.c_t = c.c_t2 = 0.2639;
  c.c_n = c.c_n2 = 4.2;
  c.mu_n = 0.3957;
  c.lambda1 = 2.2988e-7;
  c.lambda2 = 4.3103e-4;
  c.lambda3 = 2.2629e-5;
  hp.coefficients = {c};
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<Hydrodynamics>(hp));
  SinusoidGait g;
  g.alpha = 30.0 * M_PI / 180.0;
  g.omega = 120.0 * M_PI / 180.0;
  g.delta = 40.0 * M_PI / 180.0;
  return std::make_unique<System>(buildSnake(sp), std::move(env), g, ctl);
}

RunResult run(const System& sys, IntegratorParams ip, double duration) {
  Data d = sys.makeData();
  sys.setInitialState(d, 0.0, Vec3::Zero(), true, true);
  RunOptions ro;
  ro.duration = duration;
  ro.output_rate = 20.0;
  return simulate(sys, d, ip, ro);
}

double endError(const RunResult& a, const RunResult& ref) { return (a.metrics.com_end_m - ref.metrics.com_end_m).norm(); }

TEST(Sundials, TrBdf2AndBdfConvergeToTheReferenceAsToleranceTightens) {
  const auto sys = swimmer(5, ComputedTorqueControl{});
  IntegratorParams rk;
  rk.dt = 1e-4;
  const RunResult ref = run(*sys, rk, 3.0);
  ASSERT_TRUE(ref.completed);
  for (auto type : {IntegratorParams::Type::kTrBdf2, IntegratorParams::Type::kBdf}) {
    double prev = 1e9;
    for (double tol : {1e-4, 1e-6, 1e-8}) {
      IntegratorParams ip;
      ip.type = type;
      ip.dt = 1e-4;
      ip.rtol = tol;
      ip.atol = tol;
      const RunResult r = run(*sys, ip, 3.0);
      ASSERT_TRUE(r.completed) << integratorName(type) << ": " << r.failure;
      const double err = endError(r, ref);
      // a loose bound: the global error is a modest multiple of the tolerance
      EXPECT_LT(err, 1e3 * tol) << integratorName(type) << " tol " << tol;
      EXPECT_LT(err, prev) << integratorName(type) << " tol " << tol;
      prev = err;
      // dense output: every row on the 20 Hz grid
      ASSERT_EQ(r.trajectory.rows(), ref.trajectory.rows());
      for (size_t row = 0; row < r.trajectory.rows(); ++row)
        EXPECT_NEAR(r.trajectory.at(row, 0), row / 20.0, kOutputTimeTol);
      EXPECT_GT(r.evaluations, 0);
    }
  }
}

TEST(Sundials, RejectsNonPositiveTolerances) {
  const auto sys = swimmer(3, ComputedTorqueControl{});
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kTrBdf2;
  ip.rtol = 0.0;
  EXPECT_THROW(makeIntegrator(ip, *sys), std::invalid_argument);
  ip.type = IntegratorParams::Type::kBdf;
  ip.rtol = 1e-6;
  ip.atol = -1.0;
  EXPECT_THROW(makeIntegrator(ip, *sys), std::invalid_argument);
  EXPECT_EQ(integratorName(IntegratorParams::Type::kTrBdf2), "trbdf2");
  EXPECT_EQ(integratorName(IntegratorParams::Type::kBdf), "bdf");
}

// A torque PD at k_d = 5 N m s/rad on links of J ~ 1e-3 kg m^2 is stiff
// (a joint mode near k_d / J_eff): explicit RK4 at 1e-3 s blows up, the
// implicit methods run it at a fraction of the evaluations RK4 needs at a
// stable step.
TEST(Sundials, StiffTorquePdRunsWhereExplicitRk4Fails) {
  PdTorqueControl pd;
  pd.kp = 20.0;
  pd.kd = 5.0;
  const auto sys = swimmer(5, pd);
  IntegratorParams rk;
  rk.dt = 1e-3;
  const RunResult r_rk = run(*sys, rk, 1.0);
  EXPECT_FALSE(r_rk.completed) << "RK4 at 1e-3 s should be unstable here";
  for (auto type : {IntegratorParams::Type::kTrBdf2, IntegratorParams::Type::kBdf}) {
    IntegratorParams ip;
    ip.type = type;
    ip.dt = 1e-4;
    ip.rtol = 1e-6;
    ip.atol = 1e-6;
    const RunResult r = run(*sys, ip, 1.0);
    ASSERT_TRUE(r.completed) << integratorName(type) << ": " << r.failure;
    EXPECT_LT(r.evaluations, 20000) << integratorName(type);
  }
}

TEST(Sundials, PlainOdeSolverIntegratesExponentialDecayToTolerance) {
  for (auto m : {StiffOdeSolver::Method::kTrBdf2, StiffOdeSolver::Method::kBdf}) {
    IntegratorParams ip;
    ip.rtol = 1e-8;
    ip.atol = 1e-12;
    ip.dt = 1e-6;
    // stiff pair: x0' = -1000 (x0 - cos t), x1' = -x1
    StiffOdeSolver s(m, 2, ip, [](double t, const Eigen::VectorXd& x, Eigen::VectorXd& xd) {
      xd[0] = -1000.0 * (x[0] - std::cos(t));
      xd[1] = -x[1];
    });
    Eigen::VectorXd x(2);
    x << 1.0, 1.0;
    s.reset(0.0, x);
    double t = 0.0;
    while (t < 2.0) t = s.step(2.0, x);
    EXPECT_DOUBLE_EQ(t, 2.0);
    EXPECT_NEAR(x[1], std::exp(-2.0), 1e-6);
    // x0 = (k^2 cos t + k sin t)/(k^2 + 1) + a transient exp(-k t) long gone, k = 1000
    EXPECT_NEAR(x[0], (1e6 * std::cos(2.0) + 1e3 * std::sin(2.0)) / (1e6 + 1.0), 1e-6);
    EXPECT_LT(s.rhsEvaluations(), 20000);
  }
}

}  // namespace
}  // namespace snakesim

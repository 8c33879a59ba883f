// The control-oriented model of paper 001 (eqs 14-21) under eq 20-23.
#include "snakesim/system/control_oriented_001.hpp"

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

constexpr double kRoundOff = 1e-10;     // residual of two exact computations
constexpr double kTrackingTol = 1e-8;   // RK4 at 1e-3 s against the closed form

// The model run as an ODE system by the one simulate().
RunResult simulateControlOriented(const ControlOrientedModel& model, const ControlOrientedRun& run,
                                  const IntegratorParams& ip, const RunOptions& ro) {
  const ControlOrientedSystem sys(model.params(), run);
  Data d = sys.makeData();
  sys.setInitialState(d);
  return simulate(sys, d, ip, ro);
}

ControlOrientedParams paperParams(int N) {
  ControlOrientedParams p;  // defaults are paper 001's control-oriented values
  p.links = N;
  return p;
}

Eigen::VectorXd randomState(const ControlOrientedModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Eigen::VectorXd x(model.size());
  for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
  return x;
}

// Eqs 19g-19h as coded equal the force balance N m v_t' = e^T f_t,
// N m v_n' = e^T f_n of the per-link forces of eqs 15-16 (with eq 15's
// joint term read as the joint acceleration), and eq 19e with the force of
// eq 20 gives v_phi' = u_bar (eq 21).
TEST(ControlOriented001, RatesSatisfyTheLinkForceBalanceAndFeedbackLinearisation) {
  std::mt19937 rng(1);
  for (int N : {2, 3, 5, 10, 20}) {
    const ControlOrientedModel model(paperParams(N));
    const auto& P = model.params();
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd x = randomState(model, rng);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      Eigen::VectorXd u_bar(N - 1);
      for (int j = 0; j < N - 1; ++j) u_bar[j] = u(rng);
      Eigen::VectorXd xdot(model.size()), force(N - 1);
      model.rates(x, u_bar, xdot, &force);
      const Eigen::VectorXd phi = x.segment(model.iPhi(), N - 1);
      const Eigen::VectorXd v_phi = x.segment(model.iVphi(), N - 1);
      const double v_t = x[model.iVt()], v_n = x[model.iVn()];
      const double vt_dot = xdot[model.iVt()], vn_dot = xdot[model.iVn()];
      const Eigen::VectorXd e = Eigen::VectorXd::Ones(N);
      const Eigen::VectorXd Atphi = model.A().transpose() * phi;  // A^T phi
      const double k = P.mu_n / (2.0 * P.l), cp = model.cp();
      // eq 15 (added mass) and eq 16 (drag), per link
      const Eigen::VectorXd n_dot = v_n * e - model.Dbar() * v_phi;
      const Eigen::VectorXd n_ddot = vn_dot * e - model.Dbar() * u_bar;
      const Eigen::VectorXd fA_t = k * Atphi.cwiseProduct(n_ddot);
      const Eigen::VectorXd fA_n = k * Atphi * vt_dot - P.mu_n * n_ddot;
      const Eigen::VectorXd fD_t = -P.c_t * v_t * e + cp * Atphi.cwiseProduct(n_dot);
      const Eigen::VectorXd fD_n = -P.c_n * n_dot + cp * v_t * Atphi;
      EXPECT_NEAR(N * P.m * vt_dot, (fA_t + fD_t).sum(), kRoundOff) << "N " << N;
      EXPECT_NEAR(N * P.m * vn_dot, (fA_n + fD_n).sum(), kRoundOff) << "N " << N;
      // eq 19e with u of eq 20 returns u_bar
      const Eigen::VectorXd acc = model.jointAcceleration(x, force, vt_dot);
      EXPECT_LT((acc - u_bar).norm(), kRoundOff) << "N " << N;
      EXPECT_LT((xdot.segment(model.iVphi(), N - 1) - u_bar).norm(), kRoundOff);
    }
  }
}

// Under eq 20 + eq 23 the joint error e = phi* - phi obeys
// e'' + k_d e' + k_p e = 0: started off the gait by e0 with e'(0) = 0, each
// joint's error is e0 exp(-k_d t/2) (cos(b t) + k_d/(2b) sin(b t)),
// b = sqrt(k_p - k_d^2/4), for k_p = 20, k_d = 5.
TEST(ControlOriented001, JointErrorDecaysAsThePdGainsPredict) {
  const ControlOrientedModel model(paperParams(10));
  ControlOrientedRun run;
  run.gait.alpha = 0.05;
  run.gait.omega = 2.0;
  run.gait.delta = 0.5;
  run.controller.kp = 20.0;
  run.controller.kd = 5.0;
  run.joints_on_reference = false;  // straight and at rest: e(0) = phi*(0), e'(0) = phi*'(0)
  IntegratorParams ip;
  ip.dt = 1e-3;
  RunOptions ro;
  ro.duration = 4.0;
  ro.output_rate = 20.0;
  const RunResult r = simulateControlOriented(model, run, ip, ro);
  ASSERT_TRUE(r.completed) << r.failure;
  const double kp = 20.0, kd = 5.0, b = std::sqrt(kp - kd * kd / 4.0);
  JointReference ref;
  ref.resize(9);
  sinusoidReference(run.gait, 10, 0.0, ref);
  const Table& t = r.trajectory;
  double max_err0 = 0.0;
  for (size_t row = 0; row < t.rows(); ++row) {
    const double tt = t.at(row, 0);
    for (int j = 0; j < 9; ++j) {
      const double e0 = ref.phi[j], ed0 = ref.phi_dot[j];
      // e'' + kd e' + kp e = 0, e(0) = e0, e'(0) = ed0
      const double c2 = (ed0 + 0.5 * kd * e0) / b;
      const double e_pred = std::exp(-0.5 * kd * tt) * (e0 * std::cos(b * tt) + c2 * std::sin(b * tt));
      const double e_sim = t.at(row, t.column(fmt::format("phi_ref_{}_rad", j + 1))) -
                           t.at(row, t.column(fmt::format("phi_{}_rad", j + 1)));
      EXPECT_NEAR(e_sim, e_pred, kTrackingTol) << "joint " << j + 1 << " t " << tt;
      if (row == 0) max_err0 = std::max(max_err0, std::abs(e_sim));
    }
  }
  EXPECT_GT(max_err0, 0.01);  // the test starts off the gait
}

TEST(ControlOriented001, LateralUndulationAndEelLikeMotionSwimForward) {
  for (auto scaling : {SinusoidGait::Scaling::kLateralUndulation, SinusoidGait::Scaling::kEelLike}) {
    const ControlOrientedModel model(paperParams(10));
    ControlOrientedRun run;
    run.gait.alpha = 0.05;
    run.gait.omega = 2.0;
    run.gait.delta = 0.5;
    run.gait.scaling = scaling;
    IntegratorParams ip;
    ip.dt = 1e-3;
    RunOptions ro;
    ro.duration = 20.0;
    ro.output_rate = 10.0;
    const RunResult r = simulateControlOriented(model, run, ip, ro);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_GT(r.metrics.forward_velocity_m_per_s, 1e-4);
    EXPECT_GT(r.metrics.average_power_W, 0.0);
    ASSERT_TRUE(r.metrics.average_power_cycles_W.has_value());
    EXPECT_EQ(r.metrics.gait_cycles, static_cast<int>(20.0 / (2.0 * M_PI / 2.0)));
    EXPECT_EQ(r.trajectory.columns.size(), controlOrientedColumns(model).size());
  }
}

TEST(ControlOriented001, IntegratorsAgree) {
  const ControlOrientedModel model(paperParams(5));
  ControlOrientedRun run;
  run.gait.alpha = 0.05;
  RunOptions ro;
  ro.duration = 5.0;
  ro.output_rate = 10.0;
  IntegratorParams ip;
  ip.dt = 1e-3;
  const RunResult ref = simulateControlOriented(model, run, ip, ro);
  for (auto type : {IntegratorParams::Type::kDormandPrince, IntegratorParams::Type::kTrBdf2,
                    IntegratorParams::Type::kBdf}) {
    IntegratorParams a;
    a.type = type;
    a.dt = 1e-4;
    a.rtol = 1e-8;
    a.atol = 1e-10;
    const RunResult r = simulateControlOriented(model, run, a, ro);
    ASSERT_TRUE(r.completed) << r.failure;
    ASSERT_EQ(r.trajectory.rows(), ref.trajectory.rows());
    EXPECT_NEAR(r.metrics.com_end_m.x(), ref.metrics.com_end_m.x(), 1e-5) << integratorName(type);
    EXPECT_NEAR(r.metrics.com_end_m.y(), ref.metrics.com_end_m.y(), 1e-5) << integratorName(type);
  }
}

TEST(ControlOriented001, RejectsBadParameters) {
  ControlOrientedParams p;
  p.links = 1;
  EXPECT_THROW(ControlOrientedModel{p}, std::invalid_argument);
  p = ControlOrientedParams{};
  p.mu_n = -0.1;
  EXPECT_THROW(ControlOrientedModel{p}, std::invalid_argument);
  p = ControlOrientedParams{};
  p.l = 0.0;
  EXPECT_THROW(ControlOrientedModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace snakesim

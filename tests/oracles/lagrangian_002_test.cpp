// Paper 002's Lagrangian matrix form (eqs 6-13, dynamics/lagrangian_002.hpp)
// against the engine's ABA, CRBA and RNEA on seeded random chains, in the
// horizontal and the vertical plane (STYLE.md sec. 4; issue 2 "Tests that
// must hold": ABA accelerations equal the paper formulation's to 1e-9).
#include <cstdio>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "oracles/lagrangian_002.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "snakesim/environment/ground.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

// Accelerations: relative, ||qdd_lagrange - qdd_aba|| <= tol ||qdd_aba|| (issue 2).
constexpr double kAccelRelTol = 1e-9;
// Mass matrix T^T M_paper T against CRBA, relative to ||M||.
constexpr double kMassMatrixRelTol = 1e-12;
// Bias T^T (H + G) against RNEA(qdd = 0), relative to the bias's scale.
constexpr double kBiasRelTol = 1e-11;
// Closed-form H against the Christoffel-symbol H (same derivation, two routes).
constexpr double kChristoffelRelTol = 1e-12;
// Energies and CoM positions against the engine's kinematics.
constexpr double kKinematicsRelTol = 1e-12;
// Trials per chain size (half horizontal, half vertical plane).
constexpr int kTrials = 6;

Plane planeOf(int trial) { return trial % 2 == 0 ? Plane::kHorizontal : Plane::kVertical; }

// Random q, v; joint torques only on the joints; random world forces and
// moments at the CoMs, applied through data.f_ext as wrenchAtOrigin(com, F_body).
struct Inputs {
  Eigen::VectorXd tau;           // (n-1) joint torques
  std::vector<Vec2> forces_W;    // (n) CoM forces, world axes
  std::vector<double> moments;   // (n)
};

Inputs randomInputs(const Model& model, Data& data, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  testutil::randomState(model, data, rng);
  data.qfrc_actuator.setZero();
  data.qfrc_passive.setZero();
  for (auto& f : data.f_ext) f.setZero();
  forwardKinematics(model, data);
  Inputs in;
  in.tau = Eigen::VectorXd(model.njoint());
  for (int j = 0; j < model.njoint(); ++j) {
    in.tau[j] = 2.0 * u(rng);
    data.qfrc_actuator[model.joint_dof[j]] = in.tau[j];
  }
  for (int i = 0; i < model.nlink; ++i) {
    in.forces_W.emplace_back(u(rng), u(rng));
    in.moments.push_back(0.2 * u(rng));
    testutil::addComForceWorld(model, data, model.link_body[i], in.forces_W.back(), in.moments.back());
  }
  return in;
}

class Lagrangian002VsEngine : public ::testing::TestWithParam<int> {};

TEST_P(Lagrangian002VsEngine, AccelerationsEqualAba) {
  const int n = GetParam();
  std::mt19937 rng(2002 + n);
  double worst = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Model model = testutil::randomChain(n, rng, planeOf(trial));
    Data data(model);
    const Inputs in = randomInputs(model, data, rng);
    aba(model, data);
    // paper 002 eq 13 in its own coordinates, mapped back (eqs 6-8)
    const Lagrangian002 lag(chainParamsFromModel(model), model.gravity);
    const Eigen::VectorXd qdd_p =
        lag.acceleration(engineToPaper(data.q), engineToPaper(data.v), in.tau, in.forces_W, in.moments);
    const Eigen::VectorXd qdd = paperToEngine(qdd_p);
    const double rel = (qdd - data.qacc).norm() / data.qacc.norm();
    worst = std::max(worst, rel);
    EXPECT_LE(rel, kAccelRelTol) << "n=" << n << " trial=" << trial << "\nlagrange " << qdd.transpose()
                                 << "\naba " << data.qacc.transpose();
  }
  std::printf("n=%d worst relative acceleration difference %.3g\n", n, worst);
}

TEST_P(Lagrangian002VsEngine, MassMatrixMapsToCrbaAndIsSpd) {
  const int n = GetParam();
  std::mt19937 rng(3002 + n);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Model model = testutil::randomChain(n, rng, planeOf(trial));
    Data data(model);
    randomInputs(model, data, rng);
    crba(model, data);
    const Lagrangian002 lag(chainParamsFromModel(model), model.gravity);
    const Eigen::MatrixXd Mp = lag.massMatrix(engineToPaper(data.q));
    const Eigen::MatrixXd T = engineToPaperMatrix(n);
    // M_engine = T^T M_paper T, since qd_paper = T qd_engine and K is the same
    EXPECT_LE((T.transpose() * Mp * T - data.M).norm(), kMassMatrixRelTol * data.M.norm()) << "trial " << trial;
    EXPECT_LE((Mp - Mp.transpose()).norm(), kMassMatrixRelTol * Mp.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mp);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "paper 002 M must be positive definite";
  }
}

TEST_P(Lagrangian002VsEngine, BiasMapsToRnea) {
  const int n = GetParam();
  std::mt19937 rng(4002 + n);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Model model = testutil::randomChain(n, rng, planeOf(trial));
    Data data(model);
    randomInputs(model, data, rng);
    for (auto& f : data.f_ext) f.setZero();
    Eigen::VectorXd b(model.nv);
    rnea(model, data, Eigen::VectorXd::Zero(model.nv), b);
    const Lagrangian002 lag(chainParamsFromModel(model), model.gravity);
    const Eigen::VectorXd q = engineToPaper(data.q), qd = engineToPaper(data.v);
    const Eigen::MatrixXd T = engineToPaperMatrix(n);
    // generalised forces map back as Q_engine = T^T Q_paper
    const Eigen::VectorXd b_p = T.transpose() * (lag.coriolis(q, qd) + lag.gravityTerm(q));
    EXPECT_LE((b_p - b).norm(), kBiasRelTol * (b.norm() + lag.massMatrix(q).norm() * qd.squaredNorm()))
        << "trial " << trial << "\nlagrange " << b_p.transpose() << "\nrnea " << b.transpose();
  }
}

TEST_P(Lagrangian002VsEngine, CoriolisClosedFormEqualsChristoffelSymbols) {
  const int n = GetParam();
  std::mt19937 rng(5002 + n);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Model model = testutil::randomChain(n, rng, Plane::kHorizontal);
  const Lagrangian002 lag(chainParamsFromModel(model));
  Eigen::VectorXd q(n + 2), qd(n + 2);
  for (int i = 0; i < n + 2; ++i) {
    q[i] = u(rng);
    qd[i] = u(rng);
  }
  const Eigen::VectorXd H = lag.coriolis(q, qd), Hc = lag.coriolisChristoffel(q, qd);
  EXPECT_LE((H - Hc).norm(), kChristoffelRelTol * Hc.norm());
  // and dM/dq_k is the central difference of M (the analytic derivative is right)
  constexpr double kStep = 1e-6, kFdRelTol = 1e-8;
  for (int k = 0; k < n + 2; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += kStep;
    qm[k] -= kStep;
    const Eigen::MatrixXd fd = (lag.massMatrix(qp) - lag.massMatrix(qm)) / (2.0 * kStep);
    EXPECT_LE((fd - lag.massMatrixDerivative(q, k)).norm(), kFdRelTol * lag.massMatrix(q).norm()) << "k=" << k;
  }
}

TEST_P(Lagrangian002VsEngine, ActuationMatrixMapsToJointTorques) {
  const int n = GetParam();
  std::mt19937 rng(6002 + n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Model model = testutil::randomChain(n, rng, Plane::kHorizontal);
  const Lagrangian002 lag(chainParamsFromModel(model));
  Eigen::VectorXd tau(n - 1);
  for (int j = 0; j < n - 1; ++j) tau[j] = u(rng);
  // T^T B tau: zero on the base (internal torques), tau_i on joint dof i
  const Eigen::VectorXd Q = engineToPaperMatrix(n).transpose() * lag.actuationMatrix() * tau;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(n + 2);
  for (int j = 0; j < n - 1; ++j) expected[model.joint_dof[j]] = tau[j];
  constexpr double kExactTol = 1e-14;
  EXPECT_LE((Q - expected).norm(), kExactTol * (1.0 + tau.norm()));
}

TEST_P(Lagrangian002VsEngine, EnergiesAndComPositionsMatchEngine) {
  const int n = GetParam();
  std::mt19937 rng(7002 + n);
  const Model model = testutil::randomChain(n, rng, Plane::kVertical);
  Data data(model);
  randomInputs(model, data, rng);
  const Lagrangian002 lag(chainParamsFromModel(model), model.gravity);
  const Eigen::VectorXd q = engineToPaper(data.q), qd = engineToPaper(data.v);
  const double K = kineticEnergy(model, data), V = potentialEnergy(model, data);
  EXPECT_NEAR(lag.kineticEnergy(q, qd), K, kKinematicsRelTol * K);
  EXPECT_NEAR(0.5 * qd.dot(lag.massMatrix(q) * qd), K, kKinematicsRelTol * K);
  EXPECT_NEAR(lag.potentialEnergy(q), V, kKinematicsRelTol * (std::abs(V) + model.totalMass() * model.g));
  const std::vector<Vec2> p = lag.comPositions(q), v = lag.comVelocities(q, qd);
  for (int i = 0; i < n; ++i) {
    const int b = model.link_body[i];
    EXPECT_LE((p[i] - comPositionWorld(model, data, b)).norm(), kKinematicsRelTol * (1.0 + p[i].norm()));
    const Vec2 v_W = data.X_world[b].rotate(comVelocityBody(model, data, b));
    EXPECT_LE((v[i] - v_W).norm(), kKinematicsRelTol * (1.0 + v[i].norm()));
    // the Jacobian gives the same velocity
    EXPECT_LE((lag.comJacobian(q, i) * qd - v[i]).norm(), kKinematicsRelTol * (1.0 + v[i].norm()));
  }
}

// The friction callback route (F from a per-link force law) against the
// engine's GroundFriction element with the same law, in the horizontal plane.
TEST_P(Lagrangian002VsEngine, FrictionCallbackMatchesGroundFrictionElement) {
  const int n = GetParam();
  std::mt19937 rng(8002 + n);
  const CoulombFriction coulomb{0.1, 0.55, 0.5};  // v_c large so both regimes of eq 15 occur
  const ViscousFriction viscous{1.0, 5.5};
  for (int trial = 0; trial < 4; ++trial) {
    const Model model = testutil::randomChain(n, rng, Plane::kHorizontal);
    Data data(model);
    const Inputs in = randomInputs(model, data, rng);
    for (auto& f : data.f_ext) f.setZero();
    const bool use_coulomb = trial % 2 == 0;
    const GroundFriction element(use_coulomb ? GroundFrictionLaw(coulomb) : GroundFrictionLaw(viscous));
    element.apply(model, data, 0);
    aba(model, data);
    const Lagrangian002 lag(chainParamsFromModel(model));
    // the same law in world axes: rotate v into link axes, the force back out
    const LinkForceFn002 law = [&](int i, const LinkState002& s) {
      const double c = std::cos(s.theta), sn = std::sin(s.theta);
      const Vec2 v_L(c * s.v_com.x() + sn * s.v_com.y(), -sn * s.v_com.x() + c * s.v_com.y());
      const double m = lag.params().m[i];
      const Vec2 f_L = use_coulomb ? coulombFriction_L(v_L, coulomb, m * model.g) : viscousFriction_L(v_L, viscous, m);
      return Vec2(c * f_L.x() - sn * f_L.y(), sn * f_L.x() + c * f_L.y());
    };
    const Eigen::VectorXd qdd =
        paperToEngine(lag.acceleration(engineToPaper(data.q), engineToPaper(data.v), in.tau, law));
    EXPECT_LE((qdd - data.qacc).norm(), kAccelRelTol * data.qacc.norm()) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, Lagrangian002VsEngine, ::testing::Values(1, 2, 3, 6, 16, 50));

TEST(Lagrangian002Mapping, RoundTripAndMatrixAgree) {
  std::mt19937 rng(9002);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n : {1, 2, 5, 17}) {
    Eigen::VectorXd x(n + 2);
    for (int i = 0; i < n + 2; ++i) x[i] = u(rng);
    constexpr double kRoundOff = 1e-13;
    EXPECT_LE((paperToEngine(engineToPaper(x)) - x).norm(), kRoundOff * x.norm() * n);
    EXPECT_LE((engineToPaper(x) - engineToPaperMatrix(n) * x).norm(), kRoundOff * x.norm() * n);
    // paper 002 eq 6 by hand for the last link: theta_n = theta_1 + sum phi
    EXPECT_NEAR(engineToPaper(x)[n - 1], x.segment(2, n).sum(), kRoundOff * x.norm() * n);
  }
}

TEST(Lagrangian002Mapping, RejectsBadSizes) {
  ChainParams002 p{{0.1, 0.1}, {0.1, 0.1}, {0.05, 0.05}, {1e-4, 1e-4}};
  const Lagrangian002 lag(p);
  EXPECT_THROW(lag.massMatrix(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(lag.frictionTerm(Eigen::VectorXd::Zero(4), std::vector<Vec2>(3)), std::invalid_argument);
  p.m[1] = 0.0;
  EXPECT_THROW(Lagrangian002{p}, std::invalid_argument);
}

}  // namespace
}  // namespace snakesim

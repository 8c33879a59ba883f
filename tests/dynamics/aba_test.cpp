// ABA against CRBA + RNEA on seeded random chains (STYLE.md sec. 4).
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

constexpr double kAccelRelTol = 1e-9;

class AbaRandomChain : public ::testing::TestWithParam<int> {};

TEST_P(AbaRandomChain, AccelerationEqualsMinvTauMinusBias) {
  const int n = GetParam();
  std::mt19937 rng(1234 + n);
  for (int trial = 0; trial < 5; ++trial) {
    const Model model = testutil::randomChain(n, rng, trial % 2 == 0 ? Plane::kHorizontal : Plane::kVertical);
    Data data(model);
    testutil::randomState(model, data, rng);
    forwardKinematics(model, data);
    aba(model, data);
    const Eigen::VectorXd qacc_aba = data.qacc;
    // b = rnea(q, v, 0) with the same external forces
    Eigen::VectorXd b(model.nv), zero = Eigen::VectorXd::Zero(model.nv);
    rnea(model, data, zero, b);
    crba(model, data);
    const Eigen::VectorXd tau = data.qfrc_actuator + data.qfrc_passive;
    const Eigen::VectorXd qacc_ref = data.M.ldlt().solve(tau - b);
    EXPECT_LE((qacc_aba - qacc_ref).norm(), kAccelRelTol * (1.0 + qacc_ref.norm()))
        << "n=" << n << " trial=" << trial;
    // rnea(aba(tau)) == tau
    Eigen::VectorXd tau_back(model.nv);
    rnea(model, data, qacc_aba, tau_back);
    EXPECT_LE((tau_back - tau).norm(), kAccelRelTol * (1.0 + tau.norm()));
  }
}

TEST_P(AbaRandomChain, MassMatrixColumnsAreRneaDifferencesAndSpd) {
  const int n = GetParam();
  std::mt19937 rng(99 + n);
  const Model model = testutil::randomChain(n, rng, Plane::kVertical);
  Data data(model);
  testutil::randomState(model, data, rng);
  forwardKinematics(model, data);
  crba(model, data);
  const Eigen::MatrixXd M = data.M;
  EXPECT_LE((M - M.transpose()).norm(), 1e-12 * M.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  Eigen::VectorXd b(model.nv), col(model.nv), e = Eigen::VectorXd::Zero(model.nv);
  rnea(model, data, e, b);
  for (int i = 0; i < model.nv; ++i) {
    e.setZero();
    e[i] = 1.0;
    rnea(model, data, e, col);
    EXPECT_LE((col - b - M.col(i)).norm(), 1e-10 * (1.0 + M.norm())) << "column " << i;
  }
}

TEST_P(AbaRandomChain, HybridDynamicsReproducesPrescribedJoints) {
  const int n = GetParam();
  std::mt19937 rng(7 + n);
  const Model model = testutil::randomChain(n, rng, Plane::kHorizontal);
  Data data(model);
  testutil::randomState(model, data, rng);
  forwardKinematics(model, data);
  // prescribe random joint accelerations, base free
  Eigen::VectorXd qdd_in = Eigen::VectorXd::Random(model.nv), tau_extra(model.nv);
  for (int j : model.joint_dof) data.prescribed[j] = 1;
  abaHybrid(model, data, qdd_in, tau_extra);
  const Eigen::VectorXd qacc_h = data.qacc;
  for (int j : model.joint_dof) EXPECT_DOUBLE_EQ(qacc_h[j], qdd_in[j]);
  // applying the computed torque in plain ABA gives the same accelerations
  for (int j : model.joint_dof) data.qfrc_actuator[j] += tau_extra[j];
  std::fill(data.prescribed.begin(), data.prescribed.end(), 0);
  aba(model, data);
  EXPECT_LE((data.qacc - qacc_h).norm(), kAccelRelTol * (1.0 + qacc_h.norm()));
}

INSTANTIATE_TEST_SUITE_P(Sizes, AbaRandomChain, ::testing::Values(1, 2, 3, 6, 16, 50));

}  // namespace
}  // namespace snakesim

// Paper 000's Lagrangian matrix formulation (eqs 2-31, appendix) against the
// engine's CRBA / RNEA on the SEA chain, on random states.
#include <random>

#include <gtest/gtest.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "oracles/lagrangian_000.hpp"
#include "snakesim/dynamics/rnea.hpp"

namespace snakesim {
namespace {

constexpr double kRel = 1e-10;

void compare(int N, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), m(0.05, 0.3), J(2e-5, 2e-4);
  Paper000Params p;
  p.N = N;
  p.l = 0.035;
  for (int i = 0; i < N; ++i) {
    p.m_link.push_back(m(rng));
    p.J_link.push_back(J(rng));
  }
  p.n = 25.0;  // a small gear keeps the rotor terms on the same scale as the links
  p.J_r = 3e-6;
  const Model model = paper000EngineModel(p);
  const SeriesElasticSpring spring({p.K});
  Data d(model);
  const int nq = 2 * N + 1;
  ASSERT_EQ(model.nv, nq);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(nq), qd(nq);
    for (int i = 0; i < nq; ++i) q[i] = u(rng), qd[i] = u(rng);
    const Paper000Terms t = paper000Terms(p, q, qd);
    Eigen::VectorXd q_e, v_e, Jdq;
    Eigen::MatrixXd Jm;
    paper000ToEngine(p, model, q, qd, q_e, v_e, Jm, Jdq);
    d.q = q_e;
    d.v = v_e;
    for (auto& f : d.f_ext) f.setZero();
    forwardKinematics(model, d);
    // mass matrix: M_paper = J^T M_engine J, and the same kinetic energy
    crba(model, d);
    const Eigen::MatrixXd Mp = Jm.transpose() * d.M * Jm;
    EXPECT_LT((t.M - Mp).norm(), kRel * Mp.norm()) << "N " << N << " trial " << trial;
    EXPECT_NEAR(0.5 * qd.dot(t.M * qd), kineticEnergy(model, d), kRel * kineticEnergy(model, d));
    // gravity: rnea at rest with zero acceleration
    Eigen::VectorXd tau(nq);
    Data d0 = d;
    d0.v.setZero();
    forwardKinematics(model, d0);
    rnea(model, d0, Eigen::VectorXd::Zero(nq), tau);
    const Eigen::VectorXd Gp = Jm.transpose() * tau;
    EXPECT_LT((t.gravity - Gp).norm(), kRel * Gp.norm()) << "gravity";
    // Coriolis (derived): J^T (M_e J' q' + b_e) with gravity removed
    Eigen::VectorXd tv(nq);
    rnea(model, d, Jdq, tv);
    const Eigen::VectorXd Cp = Jm.transpose() * (tv - tau);
    EXPECT_LT((t.coriolis - Cp).norm(), kRel * (1.0 + Cp.norm())) << "coriolis";
    // springs: K_T q = -J^T qfrc_passive
    d.qfrc_passive.setZero();
    spring.apply(model, d, 0);
    const Eigen::VectorXd Kp = -(Jm.transpose() * d.qfrc_passive);
    EXPECT_LT((t.K_T * q - Kp).norm(), kRel * (1.0 + Kp.norm())) << "springs";
  }
}

TEST(Lagrangian000, AgreesWithEngineTwoLinks) { compare(2, 1); }
TEST(Lagrangian000, AgreesWithEngineSixLinks) { compare(6, 2); }
TEST(Lagrangian000, AgreesWithEngineTenLinks) { compare(10, 3); }

}  // namespace
}  // namespace snakesim

// Series elastic actuators (paper 000 eqs 11-23): rotor bodies, springs,
// the gear's effect on the motor torque, and the stiff-spring limit.
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

constexpr double kTight = 1e-12;

Model seaChain(int n, const SeriesElasticParams& sp, Plane plane = Plane::kHorizontal) {
  SnakeParams p;
  p.links = n;
  p.length = {0.07};
  p.mass = {0.1};
  p.plane = plane;
  Model m = buildSnake(p);
  addSeriesElasticActuators(m, sp);
  return m;
}

TEST(SeriesElastic, AddsOneGearedRotorPerJointAtTheJoint) {
  SeriesElasticParams sp;
  const Model m = seaChain(6, sp);
  ASSERT_EQ(m.nbody, 2 + 6 + 5);
  for (int j = 0; j < 5; ++j) {
    const int r = m.rotor_dof[j];
    ASSERT_GE(r, 0);
    EXPECT_EQ(m.parent[r], m.link_body[j]) << "the stator rides on the proximal link";
    EXPECT_DOUBLE_EQ(m.gear[r], sp.gear);
    EXPECT_DOUBLE_EQ(m.mass[r], sp.rotor_mass);
    EXPECT_DOUBLE_EQ(m.X_tree[r].r.x(), m.link_length[j]) << "rotor mass at the joint";
  }
  Model bad = seaChain(3, sp);
  EXPECT_THROW(addSeriesElasticActuators(bad, sp), std::invalid_argument) << "rotors twice";
  SeriesElasticParams neg = sp;
  neg.gear = 0.0;
  Model m2 = buildSnake(SnakeParams{});
  EXPECT_THROW(addSeriesElasticActuators(m2, neg), std::invalid_argument);
}

TEST(SeriesElastic, SpringTorqueIsEqualAndOppositeOnJointAndRotor) {
  SeriesElasticParams sp;
  const Model m = seaChain(4, sp);
  Data d(m);
  std::mt19937 rng(3);
  testutil::randomState(m, d, rng);
  const SeriesElasticSpring spring({2.0, 3.0, 4.0});
  d.qfrc_passive.setZero();
  spring.apply(m, d, 0);
  for (int j = 0; j < 3; ++j) {
    const double tau = (2.0 + j) * (d.q[m.rotor_dof[j]] - d.q[m.joint_dof[j]]);
    EXPECT_NEAR(d.qfrc_passive[m.joint_dof[j]], tau, kTight);
    EXPECT_NEAR(d.qfrc_passive[m.rotor_dof[j]], -tau, kTight);
    EXPECT_NEAR(spring.torque(m, d, j), tau, kTight);
  }
  // nothing on the base or on other dofs
  EXPECT_EQ(d.qfrc_passive.head<3>().norm(), 0.0);
  // the spring force is -grad of its energy (central differences)
  constexpr double kH = 1e-6, kFd = 1e-6;
  for (int j = 0; j < 3; ++j)
    for (int dof : {m.joint_dof[j], m.rotor_dof[j]}) {
      Data dp = d, dm = d;
      dp.q[dof] += kH;
      dm.q[dof] -= kH;
      const double g = (spring.potentialEnergy(m, dp) - spring.potentialEnergy(m, dm)) / (2 * kH);
      EXPECT_NEAR(d.qfrc_passive[dof], -g, kFd);
    }
}

// A motor torque tau_m between stator (carrier link) and rotor does virtual
// work tau_m * d(n beta): its generalised force is n tau_m on beta and zero on
// every other dof (the reaction on the carrier cancels the rotor's share).
TEST(SeriesElastic, MotorTorqueEntersBetaTimesGear) {
  SeriesElasticParams sp;
  sp.gear = 7.0;
  const Model m = seaChain(3, sp, Plane::kVertical);
  Data d(m);
  std::mt19937 rng(5);
  testutil::randomState(m, d, rng);
  for (auto& f : d.f_ext) f.setZero();
  forwardKinematics(m, d);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  Eigen::VectorXd tau0(m.nv), tau1(m.nv);
  rnea(m, d, zero, tau0);
  const int j = 1;
  const double tau_m = 0.3;
  const int r = m.rotor_dof[j];
  // moment +tau_m on the rotor, -tau_m on its carrier (both about the joint axis)
  d.f_ext[r] = Vec3(tau_m, 0.0, 0.0);
  d.f_ext[m.parent[r]] = Vec3(-tau_m, 0.0, 0.0);
  rnea(m, d, zero, tau1);
  // rnea gives tau = ... - J^T f_ext: the generalised force is tau0 - tau1
  const Eigen::VectorXd Q = tau0 - tau1;
  for (int i = 0; i < m.nv; ++i) {
    const double expected = i == r ? motorTorqueToGeneralised(tau_m, sp.gear) : 0.0;
    EXPECT_NEAR(Q[i], expected, 1e-12) << "dof " << m.body_name[i];
  }
}

// Energy T + V_spring is conserved by the free SEA chain (no input, no
// gravity): the rotors and springs are conservative parts of the tree.
TEST(SeriesElastic, FreeChainConservesEnergyWithSprings) {
  SeriesElasticParams sp;
  const Model m = seaChain(4, sp);
  const SeriesElasticSpring spring({sp.stiffness});
  Data d(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 2; i < m.nv; ++i) {
    d.q[i] = u(rng);
    d.v[i] = u(rng);
  }
  auto energy = [&](Data& s) {
    forwardKinematics(m, s);
    return kineticEnergy(m, s) + spring.potentialEnergy(m, s);
  };
  auto accel = [&](Data& s) {
    forwardKinematics(m, s);
    s.qfrc_passive.setZero();
    spring.apply(m, s, 0);
    aba(m, s);
  };
  const double E0 = energy(d);
  constexpr double kDt = 2e-5;
  constexpr int kSteps = 10000;
  for (int k = 0; k < kSteps; ++k) {
    // RK4 on (q, v)
    const Eigen::VectorXd q0 = d.q, v0 = d.v;
    Eigen::VectorXd kq[4], kv[4];
    for (int s = 0; s < 4; ++s) {
      const double c = s == 0 ? 0.0 : (s == 3 ? 1.0 : 0.5);
      if (s > 0) {
        d.q = q0 + c * kDt * kq[s - 1];
        d.v = v0 + c * kDt * kv[s - 1];
      }
      accel(d);
      kq[s] = d.v;
      kv[s] = d.qacc;
    }
    d.q = q0 + kDt / 6 * (kq[0] + 2 * kq[1] + 2 * kq[2] + kq[3]);
    d.v = v0 + kDt / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
  }
  constexpr double kEnergyRel = 1e-7;
  EXPECT_NEAR(energy(d), E0, kEnergyRel * E0);
}

// Same motor trajectory beta(t) prescribed on an SEA chain and on the rigid
// chain (beta and phi both prescribed): as K grows the SEA chain's free
// motion (base position and heading, joint angles) tends to the rigid one.
struct PrescribedRun {
  Eigen::VectorXd q;
};

PrescribedRun runPrescribed(const Model& m, double K, bool rigid, double T, double dt) {
  const SeriesElasticSpring spring({K});
  Data d(m);
  const int nj = m.njoint();
  constexpr double kA = 0.5, kW = 3.141592653589793, kDelta = 0.8;
  auto beta = [&](int j, double t, int order) {
    const double a = kW * t + kDelta * j;
    if (order == 0) return kA * std::sin(a);
    if (order == 1) return kA * kW * std::cos(a);
    return -kA * kW * kW * std::sin(a);
  };
  Eigen::VectorXd qacc_in = Eigen::VectorXd::Zero(m.nv), tau_out(m.nv);
  for (int j = 0; j < nj; ++j) {
    d.prescribed[m.rotor_dof[j]] = 1;
    if (rigid) d.prescribed[m.joint_dof[j]] = 1;
    d.q[m.rotor_dof[j]] = d.q[m.joint_dof[j]] = beta(j, 0.0, 0);
    d.v[m.rotor_dof[j]] = d.v[m.joint_dof[j]] = beta(j, 0.0, 1);
  }
  auto accel = [&](double t) {
    forwardKinematics(m, d);
    d.qfrc_passive.setZero();
    if (!rigid) spring.apply(m, d, 0);
    for (int j = 0; j < nj; ++j) {
      qacc_in[m.rotor_dof[j]] = beta(j, t, 2);
      qacc_in[m.joint_dof[j]] = beta(j, t, 2);
    }
    abaHybrid(m, d, qacc_in, tau_out);
  };
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Eigen::VectorXd q0 = d.q, v0 = d.v;
    Eigen::VectorXd kq[4], kv[4];
    for (int s = 0; s < 4; ++s) {
      const double c = s == 0 ? 0.0 : (s == 3 ? 1.0 : 0.5);
      d.q = q0 + c * dt * (s > 0 ? kq[s - 1] : Eigen::VectorXd::Zero(m.nv));
      d.v = v0 + c * dt * (s > 0 ? kv[s - 1] : Eigen::VectorXd::Zero(m.nv));
      accel(t + c * dt);
      kq[s] = d.v;
      kv[s] = d.qacc;
    }
    d.q = q0 + dt / 6 * (kq[0] + 2 * kq[1] + 2 * kq[2] + kq[3]);
    d.v = v0 + dt / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3]);
  }
  return {d.q};
}

TEST(SeriesElastic, StiffSpringsApproachTheRigidChain) {
  SeriesElasticParams sp;
  const Model m = seaChain(6, sp);
  constexpr double kT = 0.5, kDt = 2e-5;
  const PrescribedRun rigid = runPrescribed(m, 1.0, true, kT, kDt);
  std::vector<double> errs;
  for (double K : {1.0, 10.0, 100.0, 1000.0, 10000.0}) {
    const PrescribedRun sea = runPrescribed(m, K, false, kT, kDt);
    // base pose and joint angles (not the rotor dofs, prescribed in both)
    double e = (sea.q.head<3>() - rigid.q.head<3>()).norm();
    for (int dof : m.joint_dof) e = std::max(e, std::abs(sea.q[dof] - rigid.q[dof]));
    std::printf("K = %g N m/rad: max deviation from the rigid chain %.3e\n", K, e);
    errs.push_back(e);
  }
  // the trend: each tenfold stiffer spring is closer, and the stiffest is close
  for (size_t i = 1; i < errs.size(); ++i) EXPECT_LT(errs[i], 0.5 * errs[i - 1]) << "at step " << i;
  constexpr double kStiffLimit = 1e-3;
  EXPECT_LT(errs.back(), kStiffLimit);
}

}  // namespace
}  // namespace snakesim

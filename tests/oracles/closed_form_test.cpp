// N = 1 and N = 2 mass matrix, velocity products and gravity written by hand
// (tests/oracles/*.hpp) against crba() and rnea(), and aba() against
// M^-1 (Q - b) of the closed forms (STYLE.md sec. 4; issue 2: "for N = 1 and
// 2 the mass matrix and bias match closed forms written by hand").
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "oracles/single_rod.hpp"
#include "oracles/two_link.hpp"
#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"

namespace snakesim {
namespace {

// Relative to the norm of the closed-form quantity (issue brief: 1e-12).
constexpr double kClosedFormRelTol = 1e-12;
// Accelerations from the closed forms' M^-1 (Q - b): one linear solve more.
constexpr double kAccelRelTol = 1e-10;
constexpr int kSamples = 20;

// Gravity cases: horizontal plane, vertical plane (-g along y), and a tilted
// vector with both components (Model::gravity set directly: parameters only).
std::vector<Vec2> gravityCases() { return {Vec2::Zero(), Vec2(0.0, -9.81), Vec2(3.7, -8.2)}; }

Model chainModel(int links, const std::vector<double>& l, const std::vector<double>& m,
                 const std::vector<double>& d, const std::vector<double>& J, const Vec2& g) {
  SnakeParams p;
  p.links = links;
  p.length = l;
  p.mass = m;
  p.com_offset = d;
  p.inertia = J;
  p.plane = g.isZero() ? Plane::kHorizontal : Plane::kVertical;
  Model model = buildSnake(p);
  model.gravity = g;
  return model;
}

TEST(ClosedFormSingleRod, MassMatrixBiasAndAccelerationMatchEngine) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-2.0, 2.0), L(0.05, 0.4), Mass(0.05, 2.0), frac(0.1, 0.9);
  for (const Vec2& g : gravityCases()) {
    for (int s = 0; s < kSamples; ++s) {
      const double l = L(rng), m = Mass(rng), d = frac(rng) * l, J = frac(rng) * m * l * l / 6.0;
      const Model model = chainModel(1, {l}, {m}, {d}, {J}, g);
      Data data(model);
      for (int i = 0; i < 3; ++i) {
        data.q[i] = U(rng);
        data.v[i] = U(rng);
      }
      forwardKinematics(model, data);
      const oracles::RodParams rp{m, d, J};
      const Eigen::Matrix3d M = oracles::singleRodMassMatrix(rp, data.q[2]);
      const Eigen::Vector3d b = oracles::singleRodBias(rp, data.q[2], data.v[2], g.x(), g.y());
      crba(model, data);
      EXPECT_LE((data.M - M).norm(), kClosedFormRelTol * M.norm()) << "engine\n" << data.M << "\nhand\n" << M;
      Eigen::VectorXd b_engine(3);
      rnea(model, data, Eigen::VectorXd::Zero(3), b_engine);
      EXPECT_LE((b_engine - b).norm(), kClosedFormRelTol * (b.norm() + M.norm() * data.v.squaredNorm()))
          << "engine " << b_engine.transpose() << "\nhand " << b.transpose();
      // a pure moment on the rod (the heading dof) and a push on the base
      data.qfrc_actuator << U(rng), U(rng), U(rng);
      aba(model, data);
      const Eigen::Vector3d qdd = M.ldlt().solve(Eigen::Vector3d(data.qfrc_actuator) - b);
      EXPECT_LE((data.qacc - qdd).norm(), kAccelRelTol * qdd.norm());
    }
  }
}

TEST(ClosedFormTwoLink, MassMatrixBiasAndAccelerationMatchEngine) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> U(-2.0, 2.0), L(0.05, 0.4), Mass(0.05, 2.0), frac(0.1, 0.9);
  for (const Vec2& g : gravityCases()) {
    for (int s = 0; s < kSamples; ++s) {
      const double l1 = L(rng), l2 = L(rng), m1 = Mass(rng), m2 = Mass(rng);
      const double d1 = frac(rng) * l1, d2 = frac(rng) * l2;
      const double J1 = frac(rng) * m1 * l1 * l1 / 6.0, J2 = frac(rng) * m2 * l2 * l2 / 6.0;
      const Model model = chainModel(2, {l1, l2}, {m1, m2}, {d1, d2}, {J1, J2}, g);
      ASSERT_EQ(model.nv, 4);
      Data data(model);
      for (int i = 0; i < 4; ++i) {
        data.q[i] = U(rng);
        data.v[i] = U(rng);
      }
      forwardKinematics(model, data);
      const oracles::TwoLinkParams tp{l1, m1, d1, J1, m2, d2, J2};
      const Eigen::Matrix4d M = oracles::twoLinkMassMatrix(tp, data.q[2], data.q[3]);
      const Eigen::Vector4d b = oracles::twoLinkBias(tp, data.q[2], data.q[3], data.v[2], data.v[3], g.x(), g.y());
      crba(model, data);
      EXPECT_LE((data.M - M).norm(), kClosedFormRelTol * M.norm()) << "engine\n" << data.M << "\nhand\n" << M;
      Eigen::VectorXd b_engine(4);
      rnea(model, data, Eigen::VectorXd::Zero(4), b_engine);
      EXPECT_LE((b_engine - b).norm(), kClosedFormRelTol * (b.norm() + M.norm() * data.v.squaredNorm()))
          << "engine " << b_engine.transpose() << "\nhand " << b.transpose();
      // joint torque only (internal): the base and heading get no generalised force
      data.qfrc_actuator << 0.0, 0.0, 0.0, U(rng);
      aba(model, data);
      const Eigen::Vector4d qdd = M.ldlt().solve(Eigen::Vector4d(data.qfrc_actuator) - b);
      EXPECT_LE((data.qacc - qdd).norm(), kAccelRelTol * qdd.norm());
    }
  }
}

// A rod at rest in gravity falls freely: qdd = (g_x, g_y, 0) whatever its
// pose (the whole rod accelerates with g, no rotation). Known, not derived.
TEST(ClosedFormSingleRod, FreeFallUnderGravity) {
  const Vec2 g(3.7, -8.2);
  const Model model = chainModel(1, {0.3}, {0.7}, {0.1}, {0.004}, g);
  Data data(model);
  data.q << 0.4, -0.2, 1.1;
  forwardKinematics(model, data);
  aba(model, data);
  EXPECT_LE((data.qacc - Eigen::Vector3d(g.x(), g.y(), 0.0)).norm(), kClosedFormRelTol * g.norm());
}

}  // namespace
}  // namespace snakesim

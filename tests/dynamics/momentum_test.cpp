// baseVelocityForZeroMomentum (O(N)) against the crba() solve it replaces,
// and against the momentum it is meant to zero.
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/momentum.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

constexpr double kRelTol = 1e-10;      // O(N) result against the dense solve
constexpr double kMomentumTol = 1e-11;  // residual momentum, relative to the joint-motion momentum

// The dense reference: M_bb v_b = -M_b,rest v_rest from crba().
Vec3 denseBaseVelocity(const Model& model, Data& data) {
  data.v.head<3>().setZero();
  forwardKinematics(model, data);
  crba(model, data);
  const int nr = model.nv - 3;
  const Vec3 rhs = -data.M.block(0, 3, 3, nr) * data.v.tail(nr);
  return data.M.topLeftCorner<3, 3>().ldlt().solve(rhs);
}

class ZeroMomentum : public ::testing::TestWithParam<int> {};

TEST_P(ZeroMomentum, EqualsTheCrbaSolveAndZeroesMomentum) {
  const int n = GetParam();
  std::mt19937 rng(4321 + n);
  for (int trial = 0; trial < 6; ++trial) {
    Model model = testutil::randomChain(n, rng, trial % 2 == 0 ? Plane::kHorizontal : Plane::kVertical);
    // odd trials also carry added inertia (water), which both must include
    if (trial % 3 == 1)
      for (int b = 3; b < model.nbody; ++b)
        model.inertia_added[b] = 0.3 * model.inertia[b] + 0.01 * Mat3::Identity();
    Data data(model);
    testutil::randomState(model, data, rng);
    Data dense(model);
    dense.q = data.q;
    dense.v = data.v;
    const Vec3 ref = denseBaseVelocity(model, dense);
    const Vec3 vb = baseVelocityForZeroMomentum(model, data);
    EXPECT_LE((vb - ref).norm(), kRelTol * (1.0 + ref.norm())) << "n=" << n << " trial=" << trial;
    if (trial % 3 == 1) continue;
    // rigid bodies only: the world linear and angular momentum vanish
    const Vec3 h_joints = momentumWorld(model, data);  // base at rest: momentum of the joint motion alone
    data.v.head<3>() = vb;
    forwardKinematics(model, data);
    const Vec3 h = momentumWorld(model, data);
    EXPECT_LE(h.norm(), kMomentumTol * (1.0 + h_joints.norm())) << "n=" << n << " trial=" << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, ZeroMomentum, ::testing::Values(1, 2, 3, 6, 16, 50));

TEST(ZeroMomentum, NeedsNoMassMatrix) {
  // a Data that never saw crba() holds no (nv, nv) matrix, and the O(N) path leaves it so
  std::mt19937 rng(7);
  const Model model = testutil::randomChain(2000, rng, Plane::kHorizontal);
  Data data(model);
  testutil::randomState(model, data, rng);
  EXPECT_EQ(data.M.size(), 0);
  baseVelocityForZeroMomentum(model, data);
  EXPECT_EQ(data.M.size(), 0);
}

}  // namespace
}  // namespace snakesim

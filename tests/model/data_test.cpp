// Data(model) is complete for a compiled model, and the algorithms check it
// at entry (Pinocchio's model.check(data)).
#include "snakesim/model/data.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/control/adaptive_gait.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "snakesim/system/system.hpp"

namespace snakesim {
namespace {

SnakeParams chain(int n) {
  SnakeParams p;
  p.links = n;
  return p;
}

TEST(Data, FitsItsModelAndCheckPasses) {
  const Model m = buildSnake(chain(5));
  const Data d(m);
  EXPECT_NO_THROW(check(m, d));
  EXPECT_EQ(d.q.size(), m.nv);
  EXPECT_EQ(static_cast<int>(d.f_ext.size()), m.nbody);
}

TEST(Data, AlgorithmsRejectTheDataOfAnotherModel) {
  const Model small = buildSnake(chain(3)), big = buildSnake(chain(6));
  Data d(small);
  EXPECT_THROW(check(big, d), std::invalid_argument);
  EXPECT_THROW(crba(big, d), std::invalid_argument);
  Eigen::VectorXd qacc = Eigen::VectorXd::Zero(big.nv), tau = Eigen::VectorXd::Zero(big.nv);
  EXPECT_THROW(rnea(big, d, qacc, tau), std::invalid_argument);
  // a right-sized Data but wrong-sized arguments
  Data db(big);
  forwardKinematics(big, db);
  Eigen::VectorXd short_qacc = Eigen::VectorXd::Zero(big.nv - 1);
  EXPECT_THROW(rnea(big, db, short_qacc, tau), std::invalid_argument);
}

TEST(Data, TheSystemCompilesTheModelSoItsDataHoldsEveryState) {
  // series elastic rotors add bodies; the adaptive controller adds 2 (N-1) states
  Model m = buildSnake(chain(4));
  addSeriesElasticActuators(m, SeriesElasticParams{});
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<SeriesElasticSpring>(std::vector<double>{5.0}));
  const System sys(std::move(m), std::move(el), PedalWaveGait{}, AdaptivePedalControl{});
  EXPECT_EQ(sys.model().na, 2 * 3);
  const Data d = sys.makeData();
  EXPECT_EQ(d.act.size(), sys.model().na);
  EXPECT_EQ(d.q.size(), sys.model().nv);
  EXPECT_NO_THROW(check(sys.model(), d));
}

}  // namespace
}  // namespace snakesim

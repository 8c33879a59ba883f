// Self-intersection of the body (metrics/self_intersection.hpp): the segment
// test on known cases, the broad phase against all pairs, and runs: a body
// curled past a full turn is flagged in the metrics, the demo is not.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "scenario_util.hpp"
#include "snakesim/metrics/self_intersection.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

// random chains compared with the all-pairs loop
constexpr int kRandomChains = 2000;

TEST(SelfIntersection, SegmentTestOnKnownCases) {
  const Vec2 o(0, 0), x(1, 0), y(0, 1), xy(1, 1);
  EXPECT_TRUE(segmentsIntersect(o, xy, x, y));                           // an X
  EXPECT_FALSE(segmentsIntersect(o, x, y, xy));                          // parallel, apart
  EXPECT_TRUE(segmentsIntersect(o, x, Vec2(0.5, 0), Vec2(0.5, 1)));      // a T: an end on the other
  EXPECT_FALSE(segmentsIntersect(o, x, Vec2(0.5, 1e-9), Vec2(0.5, 1)));  // just above
  EXPECT_TRUE(segmentsIntersect(o, x, Vec2(0.5, 0), Vec2(2, 0)));        // collinear, overlapping
  EXPECT_FALSE(segmentsIntersect(o, x, Vec2(1.5, 0), Vec2(2, 0)));       // collinear, apart
  EXPECT_FALSE(segmentsIntersect(o, x, Vec2(2, -1), Vec2(2, 1)));        // the lines cross, the segments do not
}

std::vector<Vec2> chain(const std::vector<double>& angles, double l) {
  std::vector<Vec2> p{Vec2(0, 0)};
  double th = 0.0;
  p.push_back(Vec2(l, 0));
  for (double a : angles) {
    th += a;
    p.push_back(p.back() + l * Vec2(std::cos(th), std::sin(th)));
  }
  return p;
}

TEST(SelfIntersection, CountsNonAdjacentCrossingsOnly) {
  SelfIntersectionCheck check;
  // straight, or bent at 90 deg (adjacent links share a joint: not counted)
  EXPECT_EQ(check.crossingPairs(chain({0, 0, 0, 0}, 1.0)), 0);
  EXPECT_EQ(check.crossingPairs(chain({std::numbers::pi / 2}, 1.0)), 0);
  // a square turned a little past closing: link 4 crosses link 1
  EXPECT_EQ(check.crossingPairs(chain({1.7, 1.7, 1.7}, 1.0)), 1);
  // a triangle turned on: links 1 and 3 cross
  EXPECT_EQ(check.crossingPairs(chain({2.3, 2.3}, 1.0)), 1);
  EXPECT_EQ(check.crossingPairs(chain({2.0, 2.0}, 1.0)), 0);
}

TEST(SelfIntersection, BroadPhaseFindsWhatAllPairsFind) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> links(2, 40);
  std::uniform_real_distribution<double> angle(-2.5, 2.5);
  SelfIntersectionCheck check;
  int crossed = 0;
  for (int k = 0; k < kRandomChains; ++k) {
    std::vector<double> a(links(rng) - 1);
    for (double& x : a) x = angle(rng);
    const auto p = chain(a, 0.1);
    const int n = check.crossingPairs(p);
    ASSERT_EQ(n, SelfIntersectionCheck::crossingPairsBruteForce(p)) << "chain " << k;
    crossed += n > 0;
  }
  // both kinds occur
  EXPECT_GT(crossed, kRandomChains / 10);
  EXPECT_LT(crossed, kRandomChains - kRandomChains / 10);
}

std::string experiment(const std::string& name) {
  std::ifstream in(std::filesystem::path(SNAKESIM_SOURCE_DIR) / "experiments" / name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RunResult run(const std::string& yaml, const std::vector<Override>& ov) {
  return testutil::runYaml(yaml, "si.yaml", ov);
}

TEST(SelfIntersection, CurledBodyIsFlaggedTheDemoIsNot) {
  const std::string demo = experiment("demo_serpentine_002.yaml");
  const RunResult d = run(demo, {});
  ASSERT_TRUE(d.metrics.self_intersection_events.has_value());
  EXPECT_EQ(*d.metrics.self_intersection_events, 0);
  EXPECT_EQ(*d.metrics.self_intersection_time_s, 0.0);
  // the demo's snake, its joints driven from straight to 0.6 rad each: 15 x 0.6 = 9 rad of
  // curvature, more than a full turn, so the head curls over the tail
  const RunResult curled = run(demo, {parseOverride("gait={type: sinusoid, alpha: 0, omega: 1, delta: 0, phi0: 0.6}"),
                                      parseOverride("initial.joints=straight"), parseOverride("run.duration=4")});
  ASSERT_TRUE(curled.metrics.self_intersection_events.has_value());
  EXPECT_GE(*curled.metrics.self_intersection_events, 1);
  EXPECT_GT(*curled.metrics.self_intersection_time_s, 1.0);
  EXPECT_LE(*curled.metrics.self_intersection_time_s, 4.0);
}

}  // namespace
}  // namespace snakesim

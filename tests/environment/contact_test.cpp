// Terrain contact (paper 000 eqs 29-30): equilibrium on flat ground, the
// side face of a stair, a stair edge under the middle of a link, and
// dissipativity on random samples.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/contact.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {
namespace {

constexpr double kStairX0 = 0.1, kStairH = 0.06, kStairW = 0.11;

Model chain(int n, double L, Plane plane = Plane::kVertical) {
  SnakeParams p;
  p.links = n;
  p.length = {L};
  p.mass = {0.1};
  p.plane = plane;
  return buildSnake(p);
}

Terrain groundAndStair() { return Terrain({flatGroundPolygon(), stairPolygon(kStairX0, kStairH, kStairW)}); }

ContactParams params(ContactParams::Mode mode, double radius) {
  ContactParams p;
  p.mode = mode;
  p.radius = radius;
  p.mu = 0.5;
  return p;
}

// Pose a 1-link model: tail end at a, heading theta, twist (w, v) in world axes.
void poseLink(const Model& m, Data& d, const Vec2& a, double theta, const Vec2& v_W = Vec2::Zero(), double w = 0.0) {
  d.q.setZero();
  d.v.setZero();
  d.q[0] = a.x();
  d.q[1] = a.y();
  d.q[2] = theta;
  d.v[0] = v_W.x();
  d.v[1] = v_W.y();
  d.v[2] = w;
  forwardKinematics(m, d);
}

TEST(Terrain, RejectsBadPolygons) {
  // bow tie: edges 0-1 and 2-3 cross
  EXPECT_THROW(Terrain({{Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)}}), std::invalid_argument);
  EXPECT_THROW(Terrain({{Vec2(0, 0), Vec2(1, 1)}}), std::invalid_argument);
  EXPECT_THROW(Terrain({{Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}}), std::invalid_argument) << "zero area";
  // clockwise input is stored counter-clockwise with outward normals
  const Terrain t({{Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0), Vec2(0, 0)}});
  const BoundaryPoint b = t.closest(0, Vec2(0.5, 1.2));
  EXPECT_NEAR(b.normal.y(), 1.0, 1e-15);
  EXPECT_NEAR(b.signed_distance, 0.2, 1e-15);
  EXPECT_LT(t.closest(0, Vec2(0.5, 0.9)).signed_distance, 0.0);
}

TEST(Contact, LawsNeverPullAndFrictionOpposesSlip) {
  ContactParams p;
  EXPECT_EQ(contactNormalForce(0.01, -10.0, p), 0.0) << "fast separation: no pull";
  EXPECT_NEAR(contactNormalForce(0.01, 0.0, p), 3.5, 1e-12);
  EXPECT_GT(contactNormalForce(0.01, 0.1, p), 3.5) << "approach: the damper adds to the spring";
  EXPECT_NEAR(contactFrictionForce(1.0, 2.0, p), -p.mu * 2.0, 1e-15);
  EXPECT_NEAR(contactFrictionForce(0.5 * p.v_reg, 2.0, p), -0.5 * p.mu * 2.0, 1e-15) << "linear below v_reg";
}

// A straight chain laid on flat ground settles: sum of contact forces equals
// the weight, no horizontal force, and the chain does not creep.
void settleOnGround(ContactParams::Mode mode, double radius) {
  const Model m = chain(6, 0.07);
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<TerrainContact>(Terrain({flatGroundPolygon()}), params(mode, radius)));
  PdTorqueControl c;
  c.kp = 1.0;
  c.kd = 0.05;
  const System sys(m, std::move(el), NoGait{}, c);
  Data d = sys.makeData();
  sys.setInitialState(d, 0.0, Vec3(0.0, radius + 0.003, 0.0), false, false);
  IntegratorParams ip;
  ip.dt = 1e-4;
  RunOptions ro;
  ro.duration = 3.0;
  ro.output_rate = 10.0;
  const RunResult r = simulate(sys, d, ip, ro);
  ASSERT_TRUE(r.completed) << r.failure;
  const auto& tr = r.trajectory;
  const int fy = tr.column("contact_fy_total_N"), fx = tr.column("contact_fx_total_N"), bx = tr.column("base_x_m");
  ASSERT_GE(fy, 0);
  const size_t last = tr.rows() - 1, mid = tr.rows() / 2 + 5;
  const double W = m.totalMass() * m.g;
  constexpr double kWeightRel = 1e-6, kNoForce = 1e-9, kNoDrift = 1e-9;
  EXPECT_NEAR(tr.at(last, fy), W, kWeightRel * W);
  EXPECT_NEAR(tr.at(last, fx), 0.0, kNoForce);
  EXPECT_NEAR(tr.at(last, bx), tr.at(mid, bx), kNoDrift) << "drift";
  EXPECT_GE(tr.at(last, tr.column("contact_count")), 7.0);
}

TEST(Contact, ChainOnFlatGroundCarriesItsWeightPaperPoints) { settleOnGround(ContactParams::Mode::kPoints2N1, 0.0); }
TEST(Contact, ChainOnFlatGroundCarriesItsWeightExact) { settleOnGround(ContactParams::Mode::kExact, 0.01); }

// A horizontal link pushed into the side face of the stair: the force is horizontal, away from the stair.
TEST(Contact, SideOfStairPushesHorizontally) {
  const Model m = chain(1, 0.07);
  Data d(m);
  const Terrain terrain = groundAndStair();
  for (auto mode : {ContactParams::Mode::kPoints2N1, ContactParams::Mode::kExact}) {
    const double r = mode == ContactParams::Mode::kExact ? 0.005 : 0.0;
    // head end 1 mm into the side face, halfway up, moving towards it
    poseLink(m, d, Vec2(kStairX0 + 0.001 - r - 0.07, 0.5 * kStairH), 0.0, Vec2(0.01, 0.0));
    ContactSet cs;
    findContacts(m, d, terrain, params(mode, r), cs);
    ASSERT_EQ(cs.n, 1) << "mode " << static_cast<int>(mode);
    EXPECT_LT(cs.c[0].F_W.x(), 0.0);
    EXPECT_NEAR(cs.c[0].F_W.y(), 0.0, 1e-15);
    EXPECT_NEAR(cs.c[0].depth, 0.001, 1e-12);
    EXPECT_NEAR(cs.c[0].normal_W.x(), -1.0, 1e-15);
  }
}

// The stair's top corner under a quarter of a tilted link, both ends and the
// centre well clear: exact mode feels it, the 2N+1 points do not.
TEST(Contact, StairEdgeUnderTheLinkIsFoundOnlyInExactMode) {
  constexpr double kL = 0.2, kR = 0.01, kGap = 0.005, kTheta = 20.0 * std::numbers::pi / 180.0;
  const Model m = chain(1, kL);
  Data d(m);
  const Terrain terrain = groundAndStair();
  const Vec2 corner(kStairX0, kStairH);
  const Vec2 dir(std::cos(kTheta), std::sin(kTheta)), nrm(-std::sin(kTheta), std::cos(kTheta));
  // the axis passes kGap above the corner, at a quarter of the link
  poseLink(m, d, corner - 0.25 * kL * dir + kGap * nrm, kTheta);
  ContactSet exact, points;
  findContacts(m, d, terrain, params(ContactParams::Mode::kExact, kR), exact);
  findContacts(m, d, terrain, params(ContactParams::Mode::kPoints2N1, kR), points);
  EXPECT_EQ(points.n, 0) << "2N+1 candidate points miss the edge";
  ASSERT_EQ(exact.n, 1);
  EXPECT_NEAR(exact.c[0].depth, kR - kGap, 1e-12);
  EXPECT_NEAR(exact.c[0].normal_W.dot(nrm), 1.0, 1e-12) << "pushes the link away from the corner";
  EXPECT_NEAR(exact.c[0].p_L.x(), 0.25 * kL, 1e-12);
  EXPECT_GT(exact.c[0].F_W.y(), 0.0);
}

// Random states of a chain around the stair: friction never does positive
// work, and the whole contact force does at most the work released by its
// spring, F.v <= -k delta delta' (the rest is dissipated by the damper and
// friction). Also checks the wrench mapping: sum over bodies of f_ext . V
// equals the sum of F . v over contacts.
TEST(Contact, NeverAddsEnergyOnRandomSamples) {
  const Model m = chain(6, 0.07);
  Data d(m);
  const Terrain terrain = groundAndStair();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ux(-0.1, 0.25), uy(-0.01, 0.08), ua(-1.2, 1.2), uv(-0.5, 0.5);
  int active = 0;
  for (auto mode : {ContactParams::Mode::kPoints2N1, ContactParams::Mode::kExact}) {
    ContactParams p = params(mode, mode == ContactParams::Mode::kExact ? 0.01 : 0.0);
    for (int s = 0; s < 2000; ++s) {
      for (int i = 0; i < m.nv; ++i) {
        d.q[i] = i == 0 ? ux(rng) : (i == 1 ? uy(rng) : ua(rng));
        d.v[i] = uv(rng);
      }
      forwardKinematics(m, d);
      ContactSet cs;
      findContacts(m, d, terrain, p, cs);
      double power = 0.0;
      for (int k = 0; k < cs.n; ++k) {
        const ContactPoint& c = cs.c[k];
        const Vec2 t(c.normal_W.y(), -c.normal_W.x());
        constexpr double kRound = 1e-12;
        EXPECT_LE(c.f_t * t.dot(c.v_W), kRound) << "friction does positive work";
        EXPECT_GE(c.f_n, 0.0);
        EXPECT_LE(c.F_W.dot(c.v_W), -p.k * c.depth * c.depth_rate + kRound) << "contact adds energy";
        power += c.F_W.dot(c.v_W);
        ++active;
      }
      for (auto& f : d.f_ext) f.setZero();
      TerrainContact(terrain, p).apply(m, d, 0);
      double power_bodies = 0.0;
      for (int b = 0; b < m.nbody; ++b) power_bodies += d.f_ext[b].dot(d.V[b]);
      EXPECT_NEAR(power_bodies, power, 1e-10);
    }
  }
  EXPECT_GT(active, 2000) << "too few contacts sampled for the test to mean anything";
}

}  // namespace
}  // namespace snakesim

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
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"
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


// paper 000 sec. 2.3, each face its own frame: a point that enters the stair
// through its top face near the front corner keeps the top face's normal
// where the nearest-face mode switches to the side face, and the converse.
TEST(Contact, EntryFaceKeepsTheFaceThePointEnteredThrough) {
  const Model m = chain(1, 0.07);
  Data d(m);
  const Terrain terrain = groundAndStair();
  ContactParams entry = params(ContactParams::Mode::kPoints2N1, 0.0), nearest = entry;
  entry.face = ContactParams::Face::kEntry;
  std::vector<double> mem(contactMemorySize(m, terrain), std::nan(""));
  // the head end B of a level link at (x, y); the tail and the centre are clear of the stair and the ground
  auto at = [&](double x, double y, const ContactParams& p, bool remember) {
    poseLink(m, d, Vec2(x - 0.07, y), 0.0);
    ContactSet cs;
    findContacts(m, d, terrain, p, cs, remember ? mem.data() : nullptr, remember ? mem.data() : nullptr);
    return cs;
  };
  constexpr double kTol = 1e-12;
  // from 1 mm above the top, 3 mm behind the front face, down to 4 mm below the top and 2 mm behind the face
  EXPECT_EQ(at(kStairX0 + 0.003, kStairH + 0.001, entry, true).n, 0);
  ContactSet e = at(kStairX0 + 0.002, kStairH - 0.004, entry, true);
  const ContactSet n = at(kStairX0 + 0.002, kStairH - 0.004, nearest, false);
  ASSERT_EQ(e.n, 1);
  ASSERT_EQ(n.n, 1);
  EXPECT_NEAR(n.c[0].normal_W.x(), -1.0, kTol) << "nearest face: the side, 2 mm away";
  EXPECT_NEAR(n.c[0].depth, 0.002, kTol);
  EXPECT_NEAR(e.c[0].normal_W.y(), 1.0, kTol) << "entry face: the top it came through";
  EXPECT_NEAR(e.c[0].depth, 0.004, kTol);
  EXPECT_GT(e.c[0].F_W.y(), 0.0);
  // deeper and nearer the side: still the top face
  e = at(kStairX0 + 0.001, kStairH - 0.006, entry, true);
  ASSERT_EQ(e.n, 1);
  EXPECT_NEAR(e.c[0].normal_W.y(), 1.0, kTol);
  EXPECT_NEAR(e.c[0].depth, 0.006, kTol);
  // out of the block, then in through the side face to where the top is nearer: the side face
  EXPECT_EQ(at(kStairX0 - 0.001, kStairH - 0.003, entry, true).n, 0);
  e = at(kStairX0 + 0.004, kStairH - 0.003, entry, true);
  const ContactSet n2 = at(kStairX0 + 0.004, kStairH - 0.003, nearest, false);
  ASSERT_EQ(e.n, 1);
  ASSERT_EQ(n2.n, 1);
  EXPECT_NEAR(n2.c[0].normal_W.y(), 1.0, kTol) << "nearest face: the top, 3 mm away";
  EXPECT_NEAR(e.c[0].normal_W.x(), -1.0, kTol) << "entry face: the side";
  EXPECT_NEAR(e.c[0].depth, 0.004, kTol);
  // without a remembered previous position the entry mode starts from the nearest edge
  const ContactSet fresh = at(kStairX0 + 0.004, kStairH - 0.003, entry, false);
  ASSERT_EQ(fresh.n, 1);
  EXPECT_NEAR(fresh.c[0].normal_W.y(), 1.0, kTol);
}

// The same through the element's data.memory, an accepted step at a time:
// TerrainContact keeps the face in Data (two Data, two histories), written
// by updateMemory only; apply() reads it.
TEST(Contact, EntryFaceMemoryLivesInData) {
  const Model m = chain(1, 0.07);
  ContactParams p = params(ContactParams::Mode::kPoints2N1, 0.0);
  p.face = ContactParams::Face::kEntry;
  const TerrainContact tc(groundAndStair(), p);
  ASSERT_EQ(tc.numMemory(m), contactMemorySize(m, tc.terrain()));
  Data from_top(m), from_side(m);
  for (Data* d : {&from_top, &from_side}) {
    d->resizeMemory(tc.numMemory(m));
    tc.initialMemory(m, d->memory.data());
  }
  auto step = [&](Data& d, double x, double y) {
    poseLink(m, d, Vec2(x - 0.07, y), 0.0);
    for (auto& f : d.f_ext) f.setZero();
    const Eigen::VectorXd before = d.memory;
    tc.apply(m, d, 0);
    // a stage evaluation writes nothing (NaN-aware: unknown faces stay NaN)
    EXPECT_TRUE(d.memory.array().isNaN().cwiseEqual(before.array().isNaN()).all() &&
                (d.memory.array() == before.array() || before.array().isNaN()).all());
    const Vec3 w = d.f_ext[m.link_body[0]];
    tc.updateMemory(m, d);  // the pose accepted
    return w;
  };
  step(from_top, kStairX0 + 0.003, kStairH + 0.001);
  step(from_side, kStairX0 - 0.001, kStairH - 0.004);
  // the same final pose, two histories: the force is up (top face) or back (side face)
  const Vec3 w_top = step(from_top, kStairX0 + 0.002, kStairH - 0.004);
  const Vec3 w_side = step(from_side, kStairX0 + 0.002, kStairH - 0.004);
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(w_top[1], 0.0, kTol);
  EXPECT_NEAR(w_top[2], 350.0 * 0.004, kTol) << "k delta along +y, delta = 4 mm";
  EXPECT_NEAR(w_side[1], -350.0 * 0.002, kTol) << "k delta along -x, delta = 2 mm";
  EXPECT_NEAR(w_side[2], 0.0, kTol);
}

// A run remembers the entry faces of its accepted steps only: simulate()
// updates the memory after each step (the remembered position of every link
// centre is its centre at the final state), and a right-hand-side evaluation
// (an RK4 stage, a Newton iterate or a rejected step of the stiff solvers)
// at another state leaves it as it was.
TEST(Contact, EntryFaceMemoryChangesOnlyAtAcceptedSteps) {
  const Scenario sc = loadScenario(std::string(SNAKESIM_SOURCE_DIR) + "/experiments/paper000_stair.yaml",
                                   {Override{"environment.terrain.contact.face", "entry", "test"},
                                    Override{"integrator.method", "rk4", "test"},
                                    Override{"run.duration", "0.05", "test"}});
  const auto system = buildSystem(sc);
  Data data = initialData(sc, *system);
  const RunResult r = runScenario(sc, *system, data);
  ASSERT_TRUE(r.completed) << r.failure;
  const Model& m = system->model();
  const int np = 2;  // flat ground and the stair
  constexpr int kPerSlot = 3, kSlotsPerLink = 3;
  ASSERT_EQ(data.memory.size(), kPerSlot * kSlotsPerLink * m.nlink * np);
  Data at = data;
  forwardKinematics(m, at);
  int touching = 0;
  for (int i = 0; i < m.nlink; ++i) {
    const Transform2& X = at.X_world[m.link_body[i]];
    const Vec2 mid = 0.5 * (X.r + X.transformPoint(Vec2(m.link_length[i], 0.0)));
    for (int k = 0; k < np; ++k) {
      const double* slot = data.memory.data() + kPerSlot * ((i * kSlotsPerLink + 1) * np + k);  // the centre
      EXPECT_EQ(slot[1], mid.x()) << "link " << i << " polygon " << k;
      EXPECT_EQ(slot[2], mid.y()) << "link " << i << " polygon " << k;
      touching += std::isfinite(slot[0]);
    }
  }
  EXPECT_GT(touching, 0) << "no centre in contact: the test would not see faces";
  // a stage at another state: the body 5 mm lower and 1 cm ahead
  Data stage = data;
  stage.q[0] += 0.01;
  stage.q[1] -= 0.005;
  system->forward(stage);
  const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return ((a.array() == b.array()) || (a.array().isNaN() && b.array().isNaN())).all();
  };
  EXPECT_TRUE(same(stage.memory, data.memory)) << "forward() wrote data.memory";
  // the same state accepted: the memory moves with it
  system->acceptStep(stage);
  EXPECT_FALSE(same(stage.memory, data.memory)) << "acceptStep() did not update data.memory";
}

// Moment about the link's CoM of the contact wrench on a tilted link whose
// head end touches the ground while sliding.
double momentAboutCom(const Model& m, const Data& d, const ContactParams& p) {
  Data w = d;
  for (auto& f : w.f_ext) f.setZero();
  TerrainContact(Terrain({flatGroundPolygon()}), p).apply(m, w, 0);
  const int b = m.link_body[0];
  const Vec3& f = w.f_ext[b];
  const Vec2& c = m.com[b];
  return f[0] - (c.x() * f[2] - c.y() * f[1]);
}

// paper 000 sec. 2.3, "friction exerted on the centre of mass of each link":
// with friction_at = com, friction adds no moment about the CoM (the moment
// is the normal force's alone), at the contact point it does; the force is
// eq 30's from the contact point's slip either way.
TEST(Contact, FrictionAtTheComHasNoMomentAboutTheCom) {
  const Model m = chain(1, 0.07);
  Data d(m);
  constexpr double kTilt = 0.3;
  // head end 1 mm into the ground, sliding forward and turning
  const Vec2 B(0.05, -0.001);
  poseLink(m, d, B - 0.07 * Vec2(std::cos(-kTilt), std::sin(-kTilt)), -kTilt, Vec2(0.05, 0.0), 0.2);
  for (auto at : {ContactParams::FrictionAt::kContactPoint, ContactParams::FrictionAt::kCom}) {
    ContactParams with = params(ContactParams::Mode::kPoints2N1, 0.0), without = with;
    with.friction_at = without.friction_at = at;
    without.mu = 0.0;
    ContactSet cs;
    findContacts(m, d, Terrain({flatGroundPolygon()}), with, cs);
    ASSERT_EQ(cs.n, 1);
    ASSERT_GT(std::abs(cs.c[0].f_t), 0.01) << "friction must act for the test to mean anything";
    const double dM = momentAboutCom(m, d, with) - momentAboutCom(m, d, without);
    constexpr double kNoMoment = 1e-14, kSomeMoment = 1e-4;
    if (at == ContactParams::FrictionAt::kCom) {
      EXPECT_NEAR(dM, 0.0, kNoMoment) << "friction at the CoM";
      // the same eq 30 force from the contact point's slip, only moved to the CoM
      ContactParams here = with;
      here.friction_at = ContactParams::FrictionAt::kContactPoint;
      ContactSet cp;
      findContacts(m, d, Terrain({flatGroundPolygon()}), here, cp);
      ASSERT_EQ(cp.n, 1);
      EXPECT_EQ(cs.c[0].f_t, cp.c[0].f_t);
      EXPECT_EQ(cs.c[0].p_t_L, m.com[m.link_body[0]]);
    } else {
      EXPECT_GT(std::abs(dM), kSomeMoment) << "friction at the contact point turns the link";
    }
  }
}

}  // namespace
}  // namespace snakesim

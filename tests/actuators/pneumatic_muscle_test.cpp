// Pneumatic artificial muscle pairs (paper 003): kinematics eqs 1-6, force
// model eqs 34-37, point forces on the links eqs 22-25 against the torque of
// eq 38, the pressure lag, valve sequences, antagonistic mirror symmetry and
// the energy balance of a muscle-driven snake on Coulomb ground.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/sim/simulate.hpp"
#include "test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// counts heap allocations (a step must make none)
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace snakesim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTight = 1e-12;           // exact identities in double precision
constexpr double kGeomTol = 1e-9;          // m, geometry solved in closed form
constexpr double kDefaultRounding = 1e-6;  // m, the header's defaults are rounded to 0.1 um
constexpr double kFiniteDiffTol = 1e-6;    // relative, central differences with h = 1e-5
constexpr double kCheckValueTol = 0.05;    // N or mm: the check values are printed to 0.1
constexpr double kLagTol = 1e-6;           // relative to supply, RK4 at 1e-4 against the exponential
constexpr double kMirrorTol = 1e-9;        // m or rad after 2 s
constexpr double kEnergyTol = 3e-5;        // relative to the absolute muscle work, RK4 at 5e-5 s
constexpr double kMinConvergenceRatio = 3.0;  // residual(dt) / residual(dt / 2): second order gives 4

Model muscleSnake(int links) {
  SnakeParams p;
  p.links = links;
  p.length = {0.07};
  p.mass = {0.045};
  return buildSnake(p);
}

// The one contact with the System's constructor (it may change shape on main).
std::unique_ptr<System> makeSystem(Model model, std::vector<std::unique_ptr<ForceElement>> elements) {
  return std::make_unique<System>(std::move(model), std::move(elements), NoGait{}, OpenLoopControl{});
}

std::unique_ptr<System> muscleSystem(int links, const PneumaticMuscleParams& mp, bool friction) {
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<PneumaticMuscles>(mp, links - 1));
  if (friction) {
    CoulombFriction cf;
    cf.mu_t = 0.2;
    cf.mu_n = 0.6;
    cf.v_c = 2e-3;
    el.push_back(std::make_unique<GroundFriction>(cf));
  }
  return makeSystem(muscleSnake(links), std::move(el));
}

// paper 003 eqs 1-2 written out (signs restored) for the right muscle, frame of the proximal link, joint at x = h1
double lengthEq12(const MuscleGeometry& g, double h1, double phi) {
  const double al = g.alpha;
  const Vec2 p2(h1 - g.h2 + g.l * std::sin(al), -g.w - g.l * std::cos(al));
  // x and y of eq 2: h1 + h2 cos + w sin + l sin(phi - alpha), h2 sin - w cos - l cos(phi - alpha)
  const Vec2 q1(h1 + g.h2 * std::cos(phi) + g.w * std::sin(phi) + g.l * std::sin(phi - al),
                g.h2 * std::sin(phi) - g.w * std::cos(phi) - g.l * std::cos(phi - al));
  return (p2 - q1).norm();
}

TEST(MuscleKinematics, GeometryTurnsTheJoint30DegFor60To46_7mm) {
  const MuscleGeometry g = geometryFromContraction(0.060, 0.0467, 30 * kDeg, 0.010, 10 * kDeg);
  EXPECT_NEAR(muscleLength(g, MuscleSide::kRight, 0.0), 0.060, kGeomTol);
  EXPECT_NEAR(muscleLength(g, MuscleSide::kLeft, 0.0), 0.060, kGeomTol);
  // contracting the left muscle turns the joint to +30 deg, the right one to -30 deg
  EXPECT_NEAR(muscleLength(g, MuscleSide::kLeft, 30 * kDeg), 0.0467, kGeomTol);
  EXPECT_NEAR(muscleLength(g, MuscleSide::kRight, -30 * kDeg), 0.0467, kGeomTol);
  EXPECT_GT(muscleLength(g, MuscleSide::kRight, 30 * kDeg), 0.060) << "the antagonist is stretched";
  const MuscleGeometry def;
  EXPECT_NEAR(g.h2, def.h2, kDefaultRounding);
  EXPECT_NEAR(g.w, def.w, kDefaultRounding);
  EXPECT_EQ(validateGeometry(g, 30 * kDeg, 0.060), "");
  EXPECT_THROW(geometryFromContraction(0.060, 0.065, 30 * kDeg, 0.010, 10 * kDeg), std::invalid_argument);
  EXPECT_THROW(geometryFromContraction(0.060, 0.0467, 30 * kDeg, 0.030, 10 * kDeg), std::invalid_argument);
}

TEST(MuscleKinematics, Eq3MatchesTheAttachmentPointsOfEqs1And2) {
  const MuscleGeometry g;
  for (double phi = -60 * kDeg; phi <= 60 * kDeg; phi += 7 * kDeg)
    EXPECT_NEAR(muscleLength(g, MuscleSide::kRight, phi), lengthEq12(g, 0.07, phi), kTight) << phi;
  // the left muscle is the right one mirrored
  for (double phi = -60 * kDeg; phi <= 60 * kDeg; phi += 7 * kDeg)
    EXPECT_NEAR(muscleLength(g, MuscleSide::kLeft, phi), muscleLength(g, MuscleSide::kRight, -phi), kTight);
}

TEST(MuscleKinematics, Eq4InvertsEq3OnTheJointRange) {
  const MuscleGeometry g;
  for (MuscleSide side : {MuscleSide::kLeft, MuscleSide::kRight})
    for (int k = -12; k <= 12; ++k) {
      const double phi = 2.5 * k * kDeg;
      double back = 99.0;
      ASSERT_TRUE(jointAngleFromLength(g, side, muscleLength(g, side, phi), -30 * kDeg, 30 * kDeg, back));
      EXPECT_NEAR(back, phi, kTight);
    }
  double phi = 0.0;
  EXPECT_FALSE(jointAngleFromLength(g, MuscleSide::kRight, 0.040, -30 * kDeg, 30 * kDeg, phi)) << "too short";
  EXPECT_FALSE(jointAngleFromLength(g, MuscleSide::kRight, 0.090, -30 * kDeg, 30 * kDeg, phi)) << "too long";
}

TEST(MuscleKinematics, Eqs5And6AreTheDerivativesOfEq4) {
  const MuscleGeometry g;
  const double d0 = 0.055, d_dot = -0.012, d_ddot = 0.03, h = 1e-5;
  const auto phiAt = [&](double t) {
    double phi = 0.0;
    EXPECT_TRUE(jointAngleFromLength(g, MuscleSide::kLeft, d0 + d_dot * t + 0.5 * d_ddot * t * t, -0.6, 0.6, phi));
    return phi;
  };
  const double phi = phiAt(0.0);
  const double rate_fd = (phiAt(h) - phiAt(-h)) / (2 * h);
  const double acc_fd = (phiAt(h) - 2 * phi + phiAt(-h)) / (h * h);
  const double rate = jointRateFromLengthRate(g, MuscleSide::kLeft, phi, d_dot);
  EXPECT_GT(rate, 0.0) << "a shortening left muscle turns the joint to positive phi";
  EXPECT_NEAR(rate, rate_fd, kFiniteDiffTol * std::abs(rate));
  const double acc = jointAccelerationFromLength(g, MuscleSide::kLeft, phi, d_dot, d_ddot);
  EXPECT_NEAR(acc, acc_fd, 1e-3 * std::abs(acc)) << "second difference: looser";
  // slope used by eq 38 against a central difference of eq 3
  for (double p : {-0.4, 0.0, 0.3}) {
    const double fd = (muscleLength(g, MuscleSide::kRight, p + h) - muscleLength(g, MuscleSide::kRight, p - h)) / (2 * h);
    EXPECT_NEAR(muscleLengthSlope(g, MuscleSide::kRight, p), fd, kFiniteDiffTol * std::abs(fd));
  }
}

TEST(MuscleKinematics, ValidationNamesTheKey) {
  MuscleGeometry g;
  EXPECT_EQ(validateGeometry(g, 30 * kDeg, 0.060), "");
  EXPECT_EQ(validateGeometry(g, 75 * kDeg, 0.0).rfind("joint_limit:", 0), 0u) << "eq 3 not monotone up to 75 deg";
  EXPECT_EQ(validateGeometry(g, 30 * kDeg, 0.080).rfind("rest_length:", 0), 0u);
  MuscleGeometry bad = g;
  bad.w = -0.001;
  EXPECT_EQ(validateGeometry(bad, 30 * kDeg, 0.0).rfind("w:", 0), 0u);
  bad = g;
  bad.h2 = 0.001;
  EXPECT_EQ(validateGeometry(bad, 30 * kDeg, 0.0).rfind("h2:", 0), 0u);
}

TEST(MuscleForce, PaperCheckValues) {
  const MuscleForceModel m;
  // paper 003 Fig. 19 / issue 11: 26.2 N at 60 mm and 200 kPa (27.88 N measured)
  EXPECT_NEAR(muscleForce(m, 0.060, 200e3), 26.2, kCheckValueTol);
  // free length at 200 kPa: 46.0 mm (46.7 measured, Fig. 15)
  EXPECT_NEAR(1e3 * muscleLengthAtForce(m, 0.0, 200e3), 46.0, kCheckValueTol);
  EXPECT_NEAR(muscleForceUnclamped(m, muscleLengthAtForce(m, 3.0, 150e3), 150e3), 3.0, kTight * 1e3);
  EXPECT_NEAR(muscleLengthAtForce(m, 2.0, pressureForForce(m, 0.05, 2.0)), 0.05, kTight);
  // no force below about 4.5 kPa at 60 mm, and none once the muscle is shorter than its free length
  EXPECT_EQ(muscleForce(m, 0.060, 4.4e3), 0.0);
  EXPECT_GT(muscleForce(m, 0.060, 4.7e3), 0.0);
  EXPECT_EQ(muscleForce(m, 0.045, 200e3), 0.0);
  EXPECT_EQ(muscleForce(m, 0.060, 0.0), 0.0);
  EXPECT_EQ(muscleForce(m, 0.060, -5e3), 0.0);
  // clamped above pressure_max and length_max
  EXPECT_EQ(muscleForce(m, 0.060, 400e3), muscleForce(m, 0.060, m.pressure_max));
  EXPECT_EQ(muscleForce(m, 0.100, 100e3), muscleForce(m, m.length_max, 100e3));
  // monotone: more pressure or more stretch pulls harder, inside the range
  for (double P = 10e3; P < 200e3; P += 10e3) {
    EXPECT_GT(muscleForce(m, 0.060, P + 10e3), muscleForce(m, 0.060, P));
    EXPECT_GT(muscleForce(m, 0.062, P), muscleForce(m, 0.060, P));
  }
}

TEST(MuscleForce, ValidationRejectsUndefinedRanges) {
  MuscleForceModel m;
  EXPECT_EQ(validateForceModel(m), "");
  m.pressure_max = 500e3;  // beyond exp(a / c) = 490 kPa
  EXPECT_EQ(validateForceModel(m).rfind("pressure_max:", 0), 0u) << validateForceModel(m);
  m = MuscleForceModel{};
  m.c = 0.02;  // exp(0.07 / 0.02) = 33 kPa inside the range
  EXPECT_EQ(validateForceModel(m).rfind("pressure_max:", 0), 0u);
  m = MuscleForceModel{};
  m.a = -0.01;
  m.c = -0.01;  // a - c ln P < 0 at the low end
  EXPECT_EQ(validateForceModel(m).rfind("pressure_min:", 0), 0u);
  m = MuscleForceModel{};
  m.b = std::nan("");
  EXPECT_EQ(validateForceModel(m).rfind("b:", 0), 0u);
  PneumaticMuscleParams p;
  p.supply_pressure = 300e3;
  EXPECT_EQ(validatePneumaticMuscleParams(p, 5).rfind("supply_pressure:", 0), 0u);
  EXPECT_THROW(PneumaticMuscles(p, 5), std::invalid_argument);
}

TEST(MuscleForces, Eq38TorqueIsTheMomentOfThePointForces) {
  // one joint: the distal link carries only this joint's muscles, its origin is the joint
  PneumaticMuscleParams mp;
  const PneumaticMuscles el(mp, 1);
  const Model m = muscleSnake(2);
  Data d(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    d.act.resize(el.numStates(m));
    d.act_dot.resize(el.numStates(m));
    d.act.setZero();
    for (int k = 0; k < m.nv; ++k) {
      d.q[k] = 0.5 * u(rng);
      d.v[k] = u(rng);
    }
    d.act[0] = 105e3 * (1.0 + u(rng));
    d.act[1] = 105e3 * (1.0 + u(rng));
    forwardKinematics(m, d);
    for (auto& f : d.f_ext) f.setZero();
    d.qfrc_passive.setZero();
    el.apply(m, d, 0);
    const int bc = m.link_body[1], bp = m.link_body[0];
    const double phi = d.q[m.joint_dof[0]];
    const double tau38 = muscleTorque(mp.geometry, MuscleSide::kLeft, phi, el.force(m, d, 0, MuscleSide::kLeft, 0)) +
                         muscleTorque(mp.geometry, MuscleSide::kRight, phi, el.force(m, d, 0, MuscleSide::kRight, 0));
    EXPECT_NEAR(d.f_ext[bc][0], tau38, kTight) << "moment about the joint of the forces on the distal link";
    EXPECT_NEAR(el.jointTorque(m, d, 0, 0), tau38, kTight);
    // the pair is internal: equal and opposite forces along one line
    const Vec2 F_c = d.X_world[bc].rotate(d.f_ext[bc].tail<2>());
    const Vec2 F_p = d.X_world[bp].rotate(d.f_ext[bp].tail<2>());
    EXPECT_NEAR((F_c + F_p).norm(), 0.0, kTight);
    // length from the points is eq 3
    for (MuscleSide s : {MuscleSide::kLeft, MuscleSide::kRight})
      EXPECT_NEAR(el.lengthFromPoints(m, d, 0, s), muscleLength(mp.geometry, s, phi), kTight);
  }
  EXPECT_GT(std::abs(muscleTorque(mp.geometry, MuscleSide::kLeft, 0.0, muscleForce(mp.force, 0.060, 200e3))), 0.2)
      << "paper Figs 25-26: up to 0.22 N m";
}

TEST(MuscleForces, PointForcesDriveTheChainLikeTheJointTorques) {
  // on a 6-link floating chain the point forces give the same accelerations as tau of eq 38 at the joints
  PneumaticMuscleParams mp;
  mp.stop_stiffness = 0.0;
  mp.stop_damping = 0.0;
  const PneumaticMuscles el(mp, 5);
  const Model m = muscleSnake(6);
  Data d(m), d2(m);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  d.act.resize(el.numStates(m));
  d.act_dot.resize(el.numStates(m));
  for (int k = 0; k < m.nv; ++k) d.q[k] = d2.q[k] = 0.5 * u(rng);
  for (int k = 0; k < m.nv; ++k) d.v[k] = d2.v[k] = u(rng);
  for (int k = 0; k < d.act.size(); ++k) d.act[k] = 105e3 * (1.0 + u(rng));
  forwardKinematics(m, d);
  forwardKinematics(m, d2);
  for (auto& f : d.f_ext) f.setZero();
  d.qfrc_passive.setZero();
  d.qfrc_actuator.setZero();
  el.apply(m, d, 0);
  aba(m, d);
  for (auto& f : d2.f_ext) f.setZero();
  d2.qfrc_passive.setZero();
  d2.qfrc_actuator.setZero();
  for (int j = 0; j < 5; ++j) d2.qfrc_actuator[m.joint_dof[j]] = el.jointTorque(m, d, j, 0);
  aba(m, d2);
  for (int k = 0; k < m.nv; ++k) EXPECT_NEAR(d.qacc[k], d2.qacc[k], 1e-9 * (1.0 + std::abs(d2.qacc[k]))) << k;
}

TEST(MuscleValves, PressureFollowsTheFirstOrderLagClosedForm) {
  PneumaticMuscleParams mp;
  mp.command = MuscleCommand::kTable;
  // joint 1 left opens at 0 and closes at 0.25 s; right opens at 0.1 s
  mp.table.time = {0.0, 0.1, 0.25};
  mp.table.state = {{1, 0}, {1, 1}, {0, 1}};
  const auto sys = muscleSystem(2, mp, true);
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3::Zero(), false, false);
  IntegratorParams ip;
  ip.dt = 1e-4;
  RunOptions ro;
  ro.duration = 0.6;
  ro.output_rate = 100.0;
  const RunResult r = simulate(*sys, d, ip, ro);
  ASSERT_TRUE(r.completed) << r.failure;
  const int cl = r.trajectory.column("pressure_1_L_Pa"), cr = r.trajectory.column("pressure_1_R_Pa");
  const int vl = r.trajectory.column("valve_1_L");
  ASSERT_GE(cl, 0);
  ASSERT_GE(vl, 0);
  const double Ps = mp.supply_pressure, tau = mp.time_constant;
  const double P_close = Ps * (1.0 - std::exp(-0.25 / tau));
  for (size_t k = 0; k < r.trajectory.rows(); ++k) {
    const double t = r.trajectory.at(k, 0);
    const double left = t <= 0.25 ? Ps * (1.0 - std::exp(-t / tau)) : P_close * std::exp(-(t - 0.25) / tau);
    const double right = t <= 0.1 ? 0.0 : Ps * (1.0 - std::exp(-(t - 0.1) / tau));
    // exact to RK4 accuracy until the first switch; after it, the step that straddles a
    // switch (fixed steps do not land on it) costs up to one step of the command jump
    const double tol = t < 0.1 - ip.dt ? kLagTol * Ps : Ps * ip.dt / tau;
    EXPECT_NEAR(r.trajectory.at(k, cl), left, tol) << t;
    EXPECT_NEAR(r.trajectory.at(k, cr), right, tol) << t;
  }
}

TEST(MuscleValves, WaveTravelsTheWayAsked) {
  PneumaticMuscleParams mp;
  const double T = mp.wave.period, scan = 1e-5;
  // first opening of joint j's left valve in the second period
  const auto opening = [&](const PneumaticMuscles& el, int j) {
    for (double t = T; t < 2.0 * T; t += scan)
      if (el.valveState(j, MuscleSide::kLeft, t) > 0.5 && el.valveState(j, MuscleSide::kLeft, t - scan) < 0.5)
        return t;
    return -1.0;
  };
  // the neighbour towards the head opens delta / (2 pi) of a period later (tail to head) or earlier
  const double lag = T * mp.wave.delta / (2.0 * std::numbers::pi);
  const PneumaticMuscles tail_to_head(mp, 5);
  mp.wave.direction = MuscleWave::Direction::kHeadToTail;
  const PneumaticMuscles head_to_tail(mp, 5);
  for (int j = 1; j < 5; ++j) {
    EXPECT_NEAR(std::fmod(opening(tail_to_head, j) - opening(tail_to_head, j - 1) + T, T), lag, 2 * scan);
    EXPECT_NEAR(std::fmod(opening(head_to_tail, j) - opening(head_to_tail, j - 1) + T, T), T - lag, 2 * scan);
  }
  // never both sides of one joint at once
  for (double t = 0.0; t < 2.0; t += 0.01)
    for (int j = 0; j < 5; ++j)
      EXPECT_LT(tail_to_head.valveState(j, MuscleSide::kLeft, t) + tail_to_head.valveState(j, MuscleSide::kRight, t), 1.5);
}

TEST(MuscleValves, ProportionalCommandPutsTheFreeLengthOnTheReference) {
  PneumaticMuscleParams mp;
  mp.command = MuscleCommand::kProportional;
  const PneumaticMuscles el(mp, 5);
  int checked = 0;
  for (double t = 0.0; t < 1.0; t += 0.05)
    for (int j = 0; j < 5; ++j)
      for (MuscleSide s : {MuscleSide::kLeft, MuscleSide::kRight}) {
        const double P = el.commandedPressure(j, s, t);
        if (P <= mp.force.pressure_min || P >= mp.supply_pressure) continue;
        EXPECT_NEAR(muscleLengthAtForce(mp.force, 0.0, P), muscleLength(mp.geometry, s, el.waveReference(j, t)),
                    kTight);
        ++checked;
      }
  EXPECT_GT(checked, 20);
}

TEST(MuscleValves, TableValidation) {
  PneumaticMuscleParams mp;
  mp.command = MuscleCommand::kTable;
  mp.table.time = {0.0, 0.5, 0.4};
  mp.table.state = {{1, 0}, {0, 1}, {1, 0}};
  EXPECT_NE(validatePneumaticMuscleParams(mp, 1).find("times must increase"), std::string::npos);
  mp.table.time = {0.0, 0.5};
  mp.table.state = {{1, 0}, {0, 1, 0}};
  EXPECT_NE(validatePneumaticMuscleParams(mp, 1).find("2 muscles"), std::string::npos);
  mp.table.state = {{1, 0}, {0, 1}};
  EXPECT_EQ(validatePneumaticMuscleParams(mp, 1), "");
  mp.time_constant = 0.0;
  EXPECT_EQ(validatePneumaticMuscleParams(mp, 1).rfind("time_constant:", 0), 0u);
}

PneumaticMuscleParams randomTable(std::mt19937& rng, int njoint, bool mirrored) {
  PneumaticMuscleParams mp;
  mp.command = MuscleCommand::kTable;
  std::bernoulli_distribution open(0.5);
  for (int k = 0; k < 10; ++k) {
    mp.table.time.push_back(0.2 * k);
    std::vector<int> row(2 * njoint);
    for (int j = 0; j < njoint; ++j) {
      const int side = open(rng) ? 0 : 1;  // one side open, as a three-way valve pair does
      row[2 * j + (mirrored ? 1 - side : side)] = 1;
    }
    mp.table.state.push_back(row);
  }
  return mp;
}

TEST(MuscleSymmetry, MirroredValveSequenceGivesTheMirroredMotion) {
  std::mt19937 rng_a(21), rng_b(21);
  const auto sys = muscleSystem(6, randomTable(rng_a, 5, false), true);
  const auto mir = muscleSystem(6, randomTable(rng_b, 5, true), true);
  IntegratorParams ip;
  ip.dt = 2e-4;
  RunOptions ro;
  ro.duration = 2.0;
  ro.output_rate = 50.0;
  ro.forward = Vec2::UnitX();
  Data d1 = sys->makeData(), d2 = mir->makeData();
  sys->setInitialState(d1, 0.0, Vec3::Zero(), false, false);
  mir->setInitialState(d2, 0.0, Vec3::Zero(), false, false);
  const RunResult r1 = simulate(*sys, d1, ip, ro), r2 = simulate(*mir, d2, ip, ro);
  ASSERT_TRUE(r1.completed && r2.completed);
  const auto& T1 = r1.trajectory;
  const auto& T2 = r2.trajectory;
  double moved = 0.0;
  for (size_t k = 0; k < T1.rows(); ++k) {
    EXPECT_NEAR(T2.at(k, T2.column("base_x_m")), T1.at(k, T1.column("base_x_m")), kMirrorTol);
    EXPECT_NEAR(T2.at(k, T2.column("base_y_m")), -T1.at(k, T1.column("base_y_m")), kMirrorTol);
    EXPECT_NEAR(T2.at(k, T2.column("base_heading_rad")), -T1.at(k, T1.column("base_heading_rad")), kMirrorTol);
    for (int j = 1; j <= 5; ++j) {
      const std::string c = "phi_" + std::to_string(j) + "_rad";
      EXPECT_NEAR(T2.at(k, T2.column(c)), -T1.at(k, T1.column(c)), kMirrorTol);
    }
    moved = std::max(moved, std::abs(T1.at(k, T1.column("phi_3_rad"))));
  }
  EXPECT_GT(moved, 20 * kDeg) << "the joints must actually swing";
}

// Wraps GroundFriction and integrates its power in one state (the friction work, <= 0).
class FrictionWorkMeter final : public ForceElement {
 public:
  explicit FrictionWorkMeter(GroundFrictionLaw law) : f_(law) {}
  std::string name() const override { return "friction_meter"; }
  int numStates(const Model&) const override { return 1; }
  void apply(const Model& model, Data& data, int o) const override {
    f_.apply(model, data, o);
    double power = 0.0;
    for (int i = 0; i < model.nlink; ++i)
      power += f_.linkForce_L(model, data, i, o).dot(comVelocityBody(model, data, model.link_body[i]));
    data.act_dot[o] = power;
  }

 private:
  GroundFriction f_;
};

struct EnergyBudget {
  double muscle, muscle_abs, stop, friction, dKE;
  double residual() const { return muscle + friction + stop - dKE; }
};

EnergyBudget runEnergyBudget(double dt) {
  PneumaticMuscleParams mp;
  mp.wave.period = 0.6;
  std::vector<std::unique_ptr<ForceElement>> el;
  el.push_back(std::make_unique<PneumaticMuscles>(mp, 5));
  CoulombFriction cf;
  cf.mu_t = 0.2;
  cf.mu_n = 0.6;
  cf.v_c = 2e-3;
  el.push_back(std::make_unique<FrictionWorkMeter>(cf));
  const auto sys = makeSystem(muscleSnake(6), std::move(el));
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3::Zero(), false, false);
  sys->forward(d);
  const double ke0 = kineticEnergy(sys->model(), d);
  IntegratorParams ip;
  ip.dt = dt;
  const auto integ = makeIntegrator(ip, *sys);
  testutil::integrateTo(*sys, d, *integ, 3.0);
  sys->forward(d);
  const int w = sys->actOffset(0) + 2 * 5;
  return {d.act[w], d.act[w + 1], d.act[w + 2], d.act[sys->actOffset(1)], kineticEnergy(sys->model(), d) - ke0};
}

TEST(MuscleEnergy, MuscleWorkEqualsKineticEnergyPlusLosses) {
  // muscle work int F (-d') dt (from eq 5), friction work, end-stop work and the kinetic energy are
  // integrated independently; a wrong lever arm or frame of the point forces breaks the balance
  const EnergyBudget e1 = runEnergyBudget(1e-4), e2 = runEnergyBudget(5e-5);
  EXPECT_GT(e2.muscle, 0.0);
  EXPECT_LT(e2.friction, 0.0) << "friction only dissipates";
  EXPECT_LT(e2.stop, 0.0) << "the end stops must have engaged (and dissipate)";
  EXPECT_NEAR(e2.residual(), 0.0, kEnergyTol * e2.muscle_abs)
      << "muscle " << e2.muscle << " friction " << e2.friction << " stop " << e2.stop << " dKE " << e2.dKE;
  // the residual is integration error: it falls with the step (second order: the regularised
  // Coulomb law and the end stops have kinks where RK4 loses its fourth order)
  EXPECT_GT(std::abs(e1.residual()) / std::abs(e2.residual()), kMinConvergenceRatio)
      << e1.residual() << " -> " << e2.residual();
}

TEST(MuscleElement, StepsAllocateNothing) {
  for (MuscleCommand cmd : {MuscleCommand::kWaveSign, MuscleCommand::kTable, MuscleCommand::kProportional}) {
    std::mt19937 rng(2);
    PneumaticMuscleParams mp = randomTable(rng, 5, false);
    mp.command = cmd;
    const auto sys = muscleSystem(6, mp, true);
    Data d = sys->makeData();
    sys->setInitialState(d, 0.0, Vec3::Zero(), false, false);
    IntegratorParams ip;
    ip.dt = 2e-4;
    const auto integ = makeIntegrator(ip, *sys);
    sys->forward(d);
    integ->step(*sys, d, 1.0);
    const long before = g_allocations.load();
    for (int k = 0; k < 500; ++k) integ->step(*sys, d, 1.0);
    EXPECT_EQ(g_allocations.load() - before, 0) << static_cast<int>(cmd);
  }
}

}  // namespace
}  // namespace snakesim

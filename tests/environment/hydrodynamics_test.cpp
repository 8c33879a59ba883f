#include <cstdio>
// Hydrodynamic force law of paper 001 (eqs 5-10) and its ForceElement.
#include "snakesim/sim/run_scenario.hpp"
#include "snakesim/environment/hydrodynamics.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/simulate.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

constexpr double kRoundOff = 1e-12;       // relative agreement of two exact computations
constexpr double kExponentTol = 1e-9;     // scaling exponent of a power law, round-off
constexpr double kDriftTolerance = 1e-3;  // relative |v_com - V_c| after the drift run

// Paper 001's complex-model coefficients (simulation study).
HydroCoefficients paperCoefficients() {
  HydroCoefficients c;
  c.c_t = c.c_t2 = 0.2639;
  c.c_n = c.c_n2 = 4.2;
  c.mu_n = 0.3957;
  c.lambda1 = 2.2988e-7;
  c.lambda2 = 4.3103e-4;
  c.lambda3 = 2.2629e-5;
  return c;
}

SnakeParams paperSnake(int n) {
  SnakeParams p;
  p.links = n;
  p.length = {0.14};  // 2l: the coefficients only follow from the formulas with l = 0.07
  p.mass = {0.6597};
  return p;
}

// A constant force at the CoM of link 0, in link axes (for the added-mass test).
class ConstantLinkForce final : public ForceElement {
 public:
  explicit ConstantLinkForce(Vec2 F_L) : F_L_(F_L) {}
  std::string name() const override { return "constant_force"; }
  void apply(const Model& model, Data& data, int) const override {
    const int b = model.link_body[0];
    data.f_ext[b] += wrenchAtOrigin(model.com[b], F_L_);
  }

 private:
  Vec2 F_L_;
};

TEST(Hydrodynamics, GeometryFormulasReproducePaper001Coefficients) {
  // a = 0.03 m, b = 0.05 m, 2l = 0.14 m, rho = 1000, C_f = 0.03, C_D = C_A = C_M = 1
  // give four of the five values paper 001 prints to their printed digits
  // (within half a unit of the last one), and m = rho pi a b 2l = 0.6597 kg
  // (neutral buoyancy) as well. mu_n does not: rho pi a^2 2l = 0.39584 kg,
  // printed 0.3957 (1.4 units of its last digit off).
  FluidGeometry g;
  g.a = 0.03;
  g.b = 0.05;
  g.half_length = 0.07;
  const HydroCoefficients c = hydroCoefficientsFromGeometry(g);
  const HydroCoefficients p = paperCoefficients();
  // half a unit of the printed last digit: 0.2639, 4.2, 2.2988e-7, 4.3103e-4,
  // and lambda3 2.2629e-5 (not printed by the paper: this file's own value)
  EXPECT_LE(std::abs(c.c_t - p.c_t), 0.5e-4);
  EXPECT_LE(std::abs(c.c_n - p.c_n), 0.5e-1);
  EXPECT_LE(std::abs(c.lambda1 - p.lambda1), 0.5e-11);
  EXPECT_LE(std::abs(c.lambda2 - p.lambda2), 0.5e-8);
  EXPECT_LE(std::abs(c.lambda3 - p.lambda3), 0.5e-9);
  // mu_n misses the printed 0.3957 and rounds to 0.39584
  EXPECT_GT(std::abs(c.mu_n - p.mu_n), 0.5e-4);
  EXPECT_LE(std::abs(c.mu_n - 0.39584), 0.5e-5);
  EXPECT_EQ(c.c_t2, c.c_t);
  EXPECT_EQ(c.c_n2, c.c_n);
  EXPECT_LE(std::abs(g.rho * std::numbers::pi * g.a * g.b * 2.0 * g.half_length - 0.6597), 0.5e-4);
  // the values, for experiments/ledger.py (docs/reproduction.md)
  std::printf("ledger_coefficient c_t %.10g\nledger_coefficient c_n %.10g\nledger_coefficient mu_n %.10g\n"
              "ledger_coefficient lambda1 %.10g\nledger_coefficient lambda2 %.10g\nledger_coefficient lambda3 %.10g\n",
              c.c_t, c.c_n, c.mu_n, c.lambda1, c.lambda2, c.lambda3);
}

// Units of ref. [2]'s formulas (docs/water.md): scaling every length by s
// scales a coefficient built from rho and lengths as s^k, where k = 3 + the
// power of m in its unit. An added mass (kg) is k = 3 and an added moment of
// inertia (kg m^2) k = 5; the formulas give mu_n k = 3 but lambda1 k = 7
// (kg m^4), lambda2 k = 4 (kg m: neither N m s nor N m s^2), lambda3 k = 5
// (kg m^2 = N m s^2, a quadratic torque coefficient), c_t and c_n k = 2
// (kg/m = N s^2/m^2, quadratic drag coefficients that eq 7 uses as linear
// ones). The strip-theory values printed below (the normal added mass and
// drag per unit length, integrated over x^2 or |x|^3 along the link) are
// what a rotating link of these coefficients would see; docs/water.md quotes them.
TEST(Hydrodynamics, GeometryFormulaUnitsByLengthScaling) {
  FluidGeometry g;
  g.a = 0.03;
  g.b = 0.05;
  g.half_length = 0.07;
  FluidGeometry g2 = g;
  constexpr double kScale = 2.0;
  g2.a *= kScale;
  g2.b *= kScale;
  g2.half_length *= kScale;
  const HydroCoefficients c = hydroCoefficientsFromGeometry(g), c2 = hydroCoefficientsFromGeometry(g2);
  const auto power = [&](double v, double v2) { return std::log(v2 / v) / std::log(kScale); };
  EXPECT_NEAR(power(c.c_t, c2.c_t), 2.0, kExponentTol);
  EXPECT_NEAR(power(c.c_n, c2.c_n), 2.0, kExponentTol);
  EXPECT_NEAR(power(c.mu_n, c2.mu_n), 3.0, kExponentTol);
  EXPECT_NEAR(power(c.lambda1, c2.lambda1), 7.0, kExponentTol);
  EXPECT_NEAR(power(c.lambda2, c2.lambda2), 4.0, kExponentTol);
  EXPECT_NEAR(power(c.lambda3, c2.lambda3), 5.0, kExponentTol);
  const double l = g.half_length;
  // added yaw inertia of the normal added mass mu_n / 2l per metre: int x^2 dx = mu_n l^2 / 3
  // linear and quadratic yaw drag of c_n / 2l per metre: c_n l^2 / 3 and c_n l^3 / 4
  std::printf("strip_theory lambda1 %.4g (formula %.4g)\nstrip_theory lambda2 %.4g (formula %.4g)\n"
              "strip_theory lambda3 %.4g (formula %.4g)\n",
              c.mu_n * l * l / 3.0, c.lambda1, c.c_n * l * l / 3.0, c.lambda2, c.c_n2 * l * l * l / 4.0, c.lambda3);
}

TEST(Hydrodynamics, RejectsBadInput) {
  FluidGeometry g;
  g.rho = 0.0;
  EXPECT_THROW(hydroCoefficientsFromGeometry(g), std::invalid_argument);
  g = FluidGeometry{};
  g.a = -0.01;
  EXPECT_THROW(hydroCoefficientsFromGeometry(g), std::invalid_argument);
  HydroCoefficients c;
  c.mu_n = -1.0;
  EXPECT_THROW(validateHydroCoefficients(c), std::invalid_argument);
  HydroParams hp;
  hp.coefficients = {c};
  EXPECT_THROW(Hydrodynamics{hp}, std::invalid_argument);
  c = HydroCoefficients{};
  c.c_n = -0.1;
  hp.coefficients = {c};
  EXPECT_THROW(Hydrodynamics{hp}, std::invalid_argument);
}

// The engine's forward dynamics with the element equals the paper's
// equations written in world coordinates (eqs 6-10 as matrices) applied to
// the rigid chain: on random chains and states, RNEA of the rigid model
// with the paper's fluid forces reproduces the applied joint torques.
TEST(Hydrodynamics, MatchesPaperEquationsInWorldFormOnRandomChains) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.1, 2.0);
  for (int n : {1, 2, 3, 8, 20}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Model rigid = testutil::randomChain(n, rng, Plane::kHorizontal);
      HydroParams hp;
      HydroCoefficients c;
      c.c_t = pos(rng), c.c_n = pos(rng), c.c_t2 = pos(rng), c.c_n2 = pos(rng);
      c.mu_n = pos(rng), c.lambda1 = 1e-3 * pos(rng), c.lambda2 = pos(rng), c.lambda3 = pos(rng);
      hp.coefficients = {c};
      hp.current = Vec2(u(rng), u(rng));
      const Hydrodynamics hydro(hp);
      Model fluid = rigid;
      hydro.addInertia(fluid);
      Data d(fluid);
      testutil::randomState(fluid, d, rng);
      for (auto& f : d.f_ext) f.setZero();
      forwardKinematics(fluid, d);
      hydro.apply(fluid, d, 0);
      aba(fluid, d);
      // the paper's forces on the rigid chain, from the accelerations found
      Data r(rigid);
      r.q = d.q;
      r.v = d.v;
      forwardKinematics(rigid, r);
      for (int i = 0; i < n; ++i) {
        const int b = rigid.link_body[i];
        const double s = d.X_world[b].s, co = d.X_world[b].c;
        const double th_d = d.V[b][0], th_dd = d.a[b][0];
        const Vec2 cm = rigid.com[b];
        // CoM velocity and classical acceleration in world axes
        const Vec2 v_C = d.X_world[b].rotate(comVelocityBody(rigid, d, b));
        const Vec2 vL = comVelocityBody(rigid, d, b);
        const Vec2 a_sp(d.a[b][1] - th_dd * cm.y(), d.a[b][2] + th_dd * cm.x());
        const Vec2 a_C = d.X_world[b].rotate(a_sp + Vec2(-th_d * vL.y(), th_d * vL.x()));
        const double Vx = hp.current.x(), Vy = hp.current.y();
        // paper 001 eq 6
        Vec2 fA;
        fA.x() = -(c.mu_n * s * s * a_C.x() - c.mu_n * s * co * a_C.y()) -
                 (-c.mu_n * s * co * Vx - c.mu_n * s * s * Vy) * th_d;
        fA.y() = -(-c.mu_n * s * co * a_C.x() + c.mu_n * co * co * a_C.y()) -
                 (c.mu_n * co * co * Vx + c.mu_n * s * co * Vy) * th_d;
        // paper 001 eq 9
        const double Vrx = co * (v_C.x() - Vx) + s * (v_C.y() - Vy);
        const double Vry = -s * (v_C.x() - Vx) + co * (v_C.y() - Vy);
        // paper 001 eqs 7 and 8
        const double gx = c.c_t * Vrx + c.c_t2 * Vrx * std::abs(Vrx);
        const double gy = c.c_n * Vry + c.c_n2 * Vry * std::abs(Vry);
        const Vec2 fD(-(co * gx - s * gy), -(s * gx + co * gy));
        // paper 001 eq 10
        const double tau = -c.lambda1 * th_dd - c.lambda2 * th_d - c.lambda3 * th_d * std::abs(th_d);
        r.f_ext[b] = wrenchAtOrigin(cm, d.X_world[b].rotateInverse(fA + fD), tau);
      }
      Eigen::VectorXd tau_rnea(rigid.nv);
      rnea(rigid, r, d.qacc, tau_rnea);
      const Eigen::VectorXd tau_applied = d.qfrc_actuator + d.qfrc_passive;
      EXPECT_LT((tau_rnea - tau_applied).norm(), kRoundOff * (1.0 + tau_applied.norm()) * 1e2)
          << "n = " << n << " trial " << trial;
    }
  }
}

// Added mass enters the mass matrix exactly: a single link pushed normally
// by a constant force F gains momentum (m + mu_n) v_n = F t, to round-off,
// from the first step on. A lagged added-mass force -mu_n a(t - h) at the
// same step does not match, and it diverges once mu_n > m.
TEST(Hydrodynamics, AddedMassEntersExactlyNotLagged) {
  constexpr double kForce = 0.7;  // N
  constexpr double kStep = 1e-3, kDuration = 1.0;
  for (double ratio : {0.3957 / 0.6597, 2.0}) {
    SnakeParams sp = paperSnake(1);
    HydroParams hp;
    HydroCoefficients c;
    c.mu_n = ratio * 0.6597;
    hp.coefficients = {c};
    std::vector<std::unique_ptr<ForceElement>> env;
    env.push_back(std::make_unique<Hydrodynamics>(hp));
    env.push_back(std::make_unique<ConstantLinkForce>(Vec2(0.0, kForce)));
    OpenLoopControl ctl;
    const System sys(buildSnake(sp), std::move(env), NoGait{}, ctl);
    const double m = 0.6597, mu = c.mu_n;
    Data d = sys.makeData();
    sys.setInitialState(d, 0.0, Vec3::Zero(), false, false);
    sys.forward(d);
    // first evaluation, no history: a_n = F / (m + mu_n)
    EXPECT_NEAR(d.qacc[1], kForce / (m + mu), kRoundOff * kForce / m);
    IntegratorParams ip;
    ip.dt = kStep;
    RunOptions ro;
    ro.duration = kDuration;
    ro.output_rate = 10.0;
    const RunResult res = simulate(sys, d, ip, ro);
    ASSERT_TRUE(res.completed) << res.failure;
    EXPECT_NEAR((m + mu) * d.v[1], kForce * kDuration, kRoundOff);
    EXPECT_NEAR(d.v[0], 0.0, kRoundOff);
    EXPECT_NEAR(d.v[2], 0.0, kRoundOff);
    // the same link with the added-mass force lagged by one step
    double v = 0.0, a_prev = 0.0;
    bool diverged = false;
    for (int k = 0; k < static_cast<int>(kDuration / kStep); ++k) {
      const double a = (kForce - mu * a_prev) / m;
      v += kStep * a;
      a_prev = a;
      if (!std::isfinite(v) || std::abs(a) > 1e6) {
        diverged = true;
        break;
      }
    }
    if (ratio < 1.0) {
      EXPECT_FALSE(diverged);
      EXPECT_GT(std::abs((m + mu) * v - kForce * kDuration), 1e3 * kRoundOff) << "a lagged force would match";
    } else {
      EXPECT_TRUE(diverged) << "lagged added mass heavier than the link must diverge";
    }
  }
}

TEST(Hydrodynamics, LinkStartedWithNormalVelocityKeepsItsMomentum) {
  HydroParams hp;
  HydroCoefficients c;
  c.mu_n = 0.3957;
  c.lambda1 = 2.2988e-7;
  hp.coefficients = {c};
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<Hydrodynamics>(hp));
  OpenLoopControl ctl;
  const System sys(buildSnake(paperSnake(1)), std::move(env), NoGait{}, ctl);
  Data d = sys.makeData();
  sys.setInitialState(d, 0.0, Vec3(0.0, 0.0, 0.3), false, false);
  // normal direction of the link at heading 0.3
  const Vec2 n(-std::sin(0.3), std::cos(0.3));
  d.v.head<2>() = 0.25 * n;
  IntegratorParams ip;
  ip.dt = 1e-3;
  RunOptions ro;
  ro.duration = 2.0;
  const RunResult res = simulate(sys, d, ip, ro);
  ASSERT_TRUE(res.completed);
  EXPECT_NEAR((0.6597 + 0.3957) * d.v.head<2>().dot(n), (0.6597 + 0.3957) * 0.25, kRoundOff);
  EXPECT_NEAR(d.v[2], 0.0, kRoundOff);
}

TEST(Hydrodynamics, DragAndFluidTorquesNeverAddEnergy) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), pos(0.0, 5.0);
  for (int k = 0; k < 10000; ++k) {
    HydroCoefficients c;
    c.c_t = pos(rng), c.c_n = pos(rng), c.c_t2 = pos(rng), c.c_n2 = pos(rng);
    c.lambda2 = pos(rng), c.lambda3 = pos(rng);
    const Vec2 v(u(rng), u(rng));
    const double w = u(rng);
    EXPECT_LE(fluidDrag_L(v, c).dot(v), 0.0);
    EXPECT_LE(fluidDragTorque(w, c) * w, 0.0);
  }
  // and the element's dissipation column is >= 0 on random chains and currents
  for (int n : {2, 8}) {
    for (int trial = 0; trial < 50; ++trial) {
      Model model = testutil::randomChain(n, rng, Plane::kHorizontal);
      HydroParams hp;
      hp.coefficients = {paperCoefficients()};
      hp.current = Vec2(u(rng), u(rng));
      const Hydrodynamics h(hp);
      h.addInertia(model);
      Data d(model);
      testutil::randomState(model, d, rng);
      forwardKinematics(model, d);
      EXPECT_GE(h.dissipation(model, d), 0.0);
    }
  }
}

std::unique_ptr<System> passiveChain(int n, const Vec2& current) {
  HydroParams hp;
  hp.coefficients = {paperCoefficients()};
  hp.current = current;
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<Hydrodynamics>(hp));
  OpenLoopControl ctl;  // no actuation
  return std::make_unique<System>(buildSnake(paperSnake(n)), std::move(env), NoGait{}, ctl);
}

TEST(Hydrodynamics, NeutrallyBuoyantChainAtRestInStillWaterStaysAtRest) {
  const auto sys = passiveChain(5, Vec2::Zero());
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3(0.1, -0.2, 0.4), false, false);
  const Eigen::VectorXd q0 = d.q;
  IntegratorParams ip;
  ip.dt = 1e-3;
  RunOptions ro;
  ro.duration = 5.0;
  const RunResult res = simulate(*sys, d, ip, ro);
  ASSERT_TRUE(res.completed);
  EXPECT_LT((d.q - q0).lpNorm<Eigen::Infinity>(), kRoundOff);
  EXPECT_LT(d.v.lpNorm<Eigen::Infinity>(), kRoundOff);
}

TEST(Hydrodynamics, ChainInUniformCurrentDriftsTowardsCurrentVelocity) {
  const Vec2 V(0.2, 0.1);
  const auto sys = passiveChain(5, V);
  Data d = sys->makeData();
  sys->setInitialState(d, 0.0, Vec3::Zero(), false, false);
  IntegratorParams ip;
  ip.type = IntegratorParams::Type::kDormandPrince;
  ip.dt = 1e-3;
  ip.rtol = 1e-8;
  ip.atol = 1e-10;
  RunOptions ro;
  ro.duration = 30.0;
  ro.output_rate = 10.0;
  const RunResult res = simulate(*sys, d, ip, ro);
  ASSERT_TRUE(res.completed) << res.failure;
  const Table& t = res.trajectory;
  const int cvx = t.column("com_vx_m_per_s"), cvy = t.column("com_vy_m_per_s");
  // the gap to the current's velocity shrinks from one second to the next
  double prev = V.norm();
  for (size_t r = 10; r < t.rows(); r += 10) {
    const double gap = (Vec2(t.at(r, cvx), t.at(r, cvy)) - V).norm();
    EXPECT_LT(gap, prev) << "t = " << t.at(r, 0);
    prev = gap;
  }
  EXPECT_LT(prev, kDriftTolerance * V.norm());
}

// paper 001 Remark 1: with the fluid coefficients zero and ground friction
// on, the swimming model is the land model.
TEST(Hydrodynamics, LandModelIsTheSpecialCaseWithZeroFluidCoefficients) {
  for (const GroundFrictionLaw law :
       {GroundFrictionLaw{ViscousFriction{1.0, 5.5}}, GroundFrictionLaw{CoulombFriction{0.01, 0.55, 1e-3}}}) {
    SinusoidGait g;
    g.alpha = 0.5;
    g.omega = 2.0;
    g.delta = 0.6;
    ComputedTorqueControl ctl;
    std::vector<std::unique_ptr<ForceElement>> land_env, swim_env;
    land_env.push_back(std::make_unique<GroundFriction>(law));
    swim_env.push_back(std::make_unique<Hydrodynamics>(HydroParams{}));
    swim_env.push_back(std::make_unique<GroundFriction>(law));
    const System land(buildSnake(paperSnake(10)), std::move(land_env), g, ctl);
    const System swim(buildSnake(paperSnake(10)), std::move(swim_env), g, ctl);
    IntegratorParams ip;
    ip.dt = 1e-3;
    RunOptions ro;
    ro.duration = 3.0;
    ro.output_rate = 20.0;
    Data dl = land.makeData(), ds = swim.makeData();
    land.setInitialState(dl, 0.0, Vec3::Zero(), true, true);
    swim.setInitialState(ds, 0.0, Vec3::Zero(), true, true);
    const RunResult rl = simulate(land, dl, ip, ro);
    const RunResult rs = simulate(swim, ds, ip, ro);
    ASSERT_TRUE(rl.completed && rs.completed);
    ASSERT_EQ(rl.trajectory.rows(), rs.trajectory.rows());
    // compare every column the land run has (the swim run adds fluid_dissipation_W)
    for (size_t col = 0; col < rl.trajectory.columns.size(); ++col) {
      const int cs = rs.trajectory.column(rl.trajectory.columns[col]);
      ASSERT_GE(cs, 0);
      for (size_t r = 0; r < rl.trajectory.rows(); ++r)
        EXPECT_NEAR(rl.trajectory.at(r, col), rs.trajectory.at(r, cs), kRoundOff * (1.0 + std::abs(rl.trajectory.at(r, col))))
            << rl.trajectory.columns[col] << " row " << r;
    }
    EXPECT_GT(std::abs(rl.metrics.forward_velocity_m_per_s), 1e-4);
    EXPECT_NEAR(rl.metrics.forward_velocity_m_per_s, rs.metrics.forward_velocity_m_per_s, kRoundOff);
  }
}

}  // namespace
}  // namespace snakesim

namespace snakesim {
namespace {

constexpr const char* kSwimYaml = R"(
robot: {links: 5, link_length: 0.14, link_mass: 0.6597}
environment:
  ground: {model: none}
  water: {c_t: 0.2639}
gait: {type: sinusoid, alpha: 0.3, omega: 2.0, delta: 0.7}
run: {duration: 1}
)";

TEST(HydrodynamicsScenario, WaterSectionBuildsTheFluidElementAndBadInputNamesLineAndKey) {
  const Scenario sc = parseScenario(kSwimYaml, "swim.yaml");
  ASSERT_TRUE(sc.water.enabled);
  EXPECT_EQ(sc.water.hydro.coefficients.at(0).c_t, 0.2639);
  EXPECT_EQ(sc.water.hydro.coefficients.at(0).c_n2, 4.2);  // default: the linear one (paper eqs 7-8)
  const auto sys = buildSystem(sc);
  ASSERT_EQ(sys->elements().size(), 1u);
  EXPECT_EQ(sys->elements()[0]->name(), "hydrodynamics");
  // the resolved scenario loads again to the same water
  const Scenario again = parseScenario(resolvedYaml(sc), "resolved.yaml");
  EXPECT_EQ(again.water.hydro.coefficients.at(0).mu_n, sc.water.hydro.coefficients.at(0).mu_n);
  auto message = [](const std::vector<Override>& ov) {
    try {
      parseScenario(kSwimYaml, "swim.yaml", ov);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({parseOverride("environment.water.c_n=-1")}), "--set: environment.water.c_n: must be >= 0, got -1 N s/m");
  EXPECT_EQ(message({parseOverride("environment.water={geometry: {rho: 0}}")}),
            "--set: environment.water.geometry.rho: must be > 0, got 0 kg/m^3");
  EXPECT_NE(message({parseOverride("environment.water.geometry={a: 0.03}")}).find("give either geometry or the coefficients"),
            std::string::npos);
  EXPECT_NE(message({parseOverride("integrator.rtol=0")}).find("integrator.rtol"), std::string::npos);
  // a key the chosen model does not know
  EXPECT_EQ(message({parseOverride("model=control_oriented")}), "no error");  // c_t is known to both models
  const std::string e = message({parseOverride("model=control_oriented"), parseOverride("environment.water.c_t2=1")});
  EXPECT_NE(e.find("environment.water.c_t2: unknown key of environment.water for model control_oriented"), std::string::npos) << e;
  // a file error carries its line
  const std::string bad = std::string(kSwimYaml) + "model: submarine\n";
  try {
    parseScenario(bad, "swim.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& err) {
    EXPECT_EQ(err.key(), "model");
    EXPECT_EQ(err.line(), 8);
  }
}

TEST(HydrodynamicsScenario, ControlOrientedModelRunsThroughTheScenario) {
  const Scenario sc = parseScenario(std::string(kSwimYaml) + "model: control_oriented\n", "co.yaml",
                                    {parseOverride("environment.water={}")});
  ASSERT_TRUE(sc.water.control_oriented);
  EXPECT_DOUBLE_EQ(sc.water.co.l, 0.07);
  EXPECT_DOUBLE_EQ(sc.water.co.gait_scale, 0.07);
  const auto sys = buildSystem(sc);
  Data d = initialData(sc, *sys);
  const RunResult r = runScenario(sc, *sys, d);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_GT(r.metrics.forward_velocity_m_per_s, 0.0);
  EXPECT_EQ(r.trajectory.columns.front(), "time_s");
}

}  // namespace
}  // namespace snakesim

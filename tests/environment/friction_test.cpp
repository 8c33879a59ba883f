// Ground friction laws (environment/friction.hpp) and the GroundFriction
// element (environment/ground.hpp), issue 2 item 4: each law opposes
// sliding, its magnitude never exceeds mu m g, it is continuous where the
// paper's law is; STYLE.md sec. 4: every dissipative law has F . v <= 0 on
// random samples.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/dynamics/rnea.hpp"
#include "snakesim/environment/friction.hpp"
#include "snakesim/environment/ground.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

constexpr int kSamples = 20000;
// Power and bounds: exact up to round-off of a few products.
constexpr double kRoundOff = 1e-12;
// Continuity probes: half-width of the interval sampled around a point, and
// the slack on the Lipschitz bound.
constexpr double kProbe = 1e-9;
constexpr double kLipschitzSlack = 1.0 + 1e-6;

// Velocities spread over scales around the thresholds (1e-6 .. 10 m/s), both signs.
double randomSpeed(std::mt19937& rng) {
  std::uniform_real_distribution<double> e(-6.0, 1.0), s(-1.0, 1.0);
  const double v = std::pow(10.0, e(rng));
  return s(rng) < 0.0 ? -v : v;
}

// ---- viscous, paper 002 eq 16 --------------------------------------------------

TEST(ViscousFriction, OpposesSlidingAndIsLinearPerUnitMass) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> c(0.0, 10.0), m(0.01, 2.0);
  for (int k = 0; k < kSamples; ++k) {
    const ViscousFriction p{c(rng), c(rng)};
    const double mass = m(rng);
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    const Vec2 F = viscousFriction_L(v, p, mass);
    EXPECT_LE(F.dot(v), 0.0);
    // each direction opposes its own sliding
    EXPECT_LE(F.x() * v.x(), 0.0);
    EXPECT_LE(F.y() * v.y(), 0.0);
    // paper 002 eq 16: f_e = -m C_e v_e
    EXPECT_NEAR(F.x(), -mass * p.c_t * v.x(), kRoundOff * (1.0 + std::abs(F.x())));
    EXPECT_NEAR(F.y(), -mass * p.c_n * v.y(), kRoundOff * (1.0 + std::abs(F.y())));
  }
}

// Isotropic viscous (c_t = c_n) is truly isotropic: antiparallel to v and
// the same in any axes.
TEST(ViscousFriction, EqualCoefficientsAreIsotropic) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  const ViscousFriction p{2.5, 2.5};
  for (int k = 0; k < kSamples; ++k) {
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    const Vec2 F = viscousFriction_L(v, p, 0.3);
    EXPECT_NEAR(F.x() * v.y() - F.y() * v.x(), 0.0, kRoundOff * F.norm() * v.norm());
    const Transform2 R = Transform2::make(ang(rng), Vec2::Zero());
    EXPECT_LE((viscousFriction_L(R.rotate(v), p, 0.3) - R.rotate(F)).norm(), kRoundOff * (1.0 + F.norm()));
  }
}

// ---- Coulomb with a velocity threshold, paper 002 eq 15 -------------------------

TEST(CoulombFriction, OpposesSlidingAndNeverExceedsMuN) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> mu(0.0, 1.0), vc(1e-5, 1e-1), N(0.01, 20.0);
  for (int k = 0; k < kSamples; ++k) {
    const CoulombFriction p{mu(rng), mu(rng), vc(rng)};
    const double load = N(rng);
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    const Vec2 F = coulombFriction_L(v, p, load);
    EXPECT_LE(F.dot(v), 0.0);
    EXPECT_LE(F.x() * v.x(), 0.0);
    EXPECT_LE(F.y() * v.y(), 0.0);
    // per direction |f_e| <= mu_e m g (paper 002 eq 15), with equality once sliding
    EXPECT_LE(std::abs(F.x()), p.mu_t * load * (1.0 + kRoundOff));
    EXPECT_LE(std::abs(F.y()), p.mu_n * load * (1.0 + kRoundOff));
    if (std::abs(v.x()) >= p.v_c) {
      EXPECT_NEAR(std::abs(F.x()), p.mu_t * load, kRoundOff * load);
    } else {
      // below the threshold the law is linear in v: -v m g mu / v_c
      EXPECT_NEAR(F.x(), -v.x() * load * p.mu_t / p.v_c, kRoundOff * load);
    }
    if (std::abs(v.y()) >= p.v_c) {
      EXPECT_NEAR(std::abs(F.y()), p.mu_n * load, kRoundOff * load);
    } else {
      EXPECT_NEAR(F.y(), -v.y() * load * p.mu_n / p.v_c, kRoundOff * load);
    }
  }
}

// The direction-consistent form (per_component = false): eq 15 applied to
// the slip speed |v|, f_e = -mu_e N v_e / max(|v|, v_c). It opposes sliding,
// |f_e| <= mu_e N per direction and |f| <= max(mu_t, mu_n) N; once |v| >= v_c
// with equal coefficients |f| = mu N exactly; below v_c it is linear in v.
TEST(CoulombFriction, DirectionConsistentFormOpposesAndIsBounded) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> mu(0.0, 1.0), vc(1e-5, 1e-1), N(0.01, 20.0);
  for (int k = 0; k < kSamples; ++k) {
    const CoulombFriction p{mu(rng), mu(rng), vc(rng), /*per_component=*/false};
    const double load = N(rng);
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    const Vec2 F = coulombFriction_L(v, p, load);
    EXPECT_LE(F.dot(v), 0.0);
    EXPECT_LE(F.x() * v.x(), 0.0);
    EXPECT_LE(F.y() * v.y(), 0.0);
    EXPECT_LE(std::abs(F.x()), p.mu_t * load * (1.0 + kRoundOff));
    EXPECT_LE(std::abs(F.y()), p.mu_n * load * (1.0 + kRoundOff));
    EXPECT_LE(F.norm(), std::max(p.mu_t, p.mu_n) * load * (1.0 + kRoundOff));
    if (v.norm() < p.v_c) {
      EXPECT_LE((F + load / p.v_c * Vec2(p.mu_t * v.x(), p.mu_n * v.y())).norm(), kRoundOff * load);
    }
    const CoulombFriction iso{p.mu_t, p.mu_t, p.v_c, false};
    if (v.norm() >= p.v_c) {
      EXPECT_NEAR(coulombFriction_L(v, iso, load).norm(), p.mu_t * load, kRoundOff * load);
    }
  }
}

// Paper 002 eq 15 is continuous: the linear branch meets the constant one at
// v = +-v_c, and it passes through 0 at v = 0. The law is Lipschitz with
// constant mu N / v_c.
TEST(CoulombFriction, ContinuousAtThresholdAndAtZero) {
  const CoulombFriction p{0.2, 0.55, 1e-3};
  constexpr double kLoad = 0.981;
  for (double v0 : {-p.v_c, 0.0, p.v_c}) {
    for (int dir = 0; dir < 2; ++dir) {
      const double mu = dir == 0 ? p.mu_t : p.mu_n;
      const double L = mu * kLoad / p.v_c;
      Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
      lo[dir] = v0 - kProbe;
      hi[dir] = v0 + kProbe;
      const double jump = std::abs(coulombFriction_L(hi, p, kLoad)[dir] - coulombFriction_L(lo, p, kLoad)[dir]);
      EXPECT_LE(jump, L * 2.0 * kProbe * kLipschitzSlack) << "v0 = " << v0 << " dir " << dir;
    }
  }
  // Lipschitz on random pairs across all regimes
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3e-3, 3e-3);
  for (int k = 0; k < kSamples; ++k) {
    const double a = u(rng), b = u(rng);
    const double fa = coulombFriction_L(Vec2(a, 0.0), p, kLoad).x(), fb = coulombFriction_L(Vec2(b, 0.0), p, kLoad).x();
    EXPECT_LE(std::abs(fa - fb), p.mu_t * kLoad / p.v_c * std::abs(a - b) * kLipschitzSlack + kRoundOff);
  }
}

// The direction-consistent form is continuous too: across the circle
// |v| = v_c (probed along random directions) and at v = 0.
TEST(CoulombFriction, DirectionConsistentFormIsContinuous) {
  const CoulombFriction p{0.2, 0.55, 1e-3, /*per_component=*/false};
  constexpr double kLoad = 0.981;
  // Lipschitz constant of v -> mu N v / max(|v|, v_c): at most 2 max(mu) N / v_c
  const double L = 2.0 * p.mu_n * kLoad / p.v_c;
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  for (int k = 0; k < 1000; ++k) {
    const Vec2 e(std::cos(ang(rng)), std::sin(ang(rng)));
    for (double r : {0.0, p.v_c}) {
      const Vec2 lo = (r - kProbe) * e, hi = (r + kProbe) * e;
      EXPECT_LE((coulombFriction_L(hi, p, kLoad) - coulombFriction_L(lo, p, kLoad)).norm(),
                L * 2.0 * kProbe * kLipschitzSlack)
          << "r = " << r;
    }
  }
}

TEST(CoulombFriction, RegularisedSignIsSignAboveThreshold) {
  EXPECT_EQ(regularisedSign(2e-3, 1e-3), 1.0);
  EXPECT_EQ(regularisedSign(-1e-3, 1e-3), -1.0);
  EXPECT_EQ(regularisedSign(0.0, 1e-3), 0.0);
  EXPECT_DOUBLE_EQ(regularisedSign(0.25e-3, 1e-3), 0.25);
}

// Issue 2 item 4: isotropic friction is the equal-coefficient case, and its
// magnitude never exceeds mu m g. Paper 002 eq 15 per component is not
// isotropic (v_L = (1, 1), mu = 0.3, N = 1 gives |F| = 0.424), so the
// isotropic case is the direction-consistent form (per_component = false).
TEST(CoulombFriction, EqualCoefficientsAreIsotropicAndBoundedByMuN) {
  std::mt19937 rng(5);
  const CoulombFriction p{0.3, 0.3, 1e-3, /*per_component=*/false};
  constexpr double kLoad = 1.0;
  for (int k = 0; k < kSamples; ++k) {
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    const Vec2 F = coulombFriction_L(v, p, kLoad);
    EXPECT_LE(F.norm(), p.mu_t * kLoad * (1.0 + kRoundOff)) << "v = " << v.transpose();
    EXPECT_NEAR(F.x() * v.y() - F.y() * v.x(), 0.0, kRoundOff * kLoad * v.norm()) << "not antiparallel";
  }
}

// ---- static/dynamic Coulomb, paper 004 eq 4 -------------------------------------

StaticCoulombFriction randomStatic(std::mt19937& rng, bool damped) {
  std::uniform_real_distribution<double> mu(0.0, 1.0), fs(0.0, 10.0), l(1e-6, 1e-3), cs(0.0, 5.0), vr(1e-5, 1e-2);
  StaticCoulombFriction p;
  p.mu_t = mu(rng);
  p.mu_n = mu(rng);
  p.f_s_t = fs(rng);
  p.f_s_n = fs(rng);
  p.l_t = l(rng);
  p.l_n = l(rng);
  p.c_s_t = damped ? cs(rng) : 0.0;
  p.c_s_n = damped ? cs(rng) : 0.0;
  p.v_reg = vr(rng);
  return p;
}

TEST(StaticCoulombFriction, SlidingRegimeOpposesAndIsBounded) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> N(0.01, 20.0), over(1.0, 3.0), s(-1.0, 1.0);
  for (int k = 0; k < kSamples; ++k) {
    const StaticCoulombFriction p = randomStatic(rng, true);
    const double load = N(rng);
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    // displacement at or beyond the transition value: sliding
    const Vec2 z((s(rng) < 0 ? -1.0 : 1.0) * over(rng) * p.l_t, (s(rng) < 0 ? -1.0 : 1.0) * over(rng) * p.l_n);
    const Vec2 F = staticCoulombFriction_L(z, v, p, load);
    EXPECT_LE(F.x() * v.x(), 0.0);
    EXPECT_LE(F.y() * v.y(), 0.0);
    EXPECT_LE(std::abs(F.x()), p.mu_t * load * (1.0 + kRoundOff));
    EXPECT_LE(std::abs(F.y()), p.mu_n * load * (1.0 + kRoundOff));
  }
}

// Elastic (sticking) regime |z| < l: the force is -(f_s / l) z - c_s zdot, a
// spring of stiffness f_s / l that stores at most f_s l / 2 and a damper, so
// F . v + d/dt(stored) = -c_s v^2 <= 0 with zdot = v from the rate law.
TEST(StaticCoulombFriction, ElasticRegimeStoresAtMostHalfFsLAndIsPassive) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(-1.0, 1.0), N(0.01, 20.0);
  for (int k = 0; k < kSamples; ++k) {
    const bool damped = k % 2 == 1;
    const StaticCoulombFriction p = randomStatic(rng, damped);
    const double load = N(rng);
    const Vec2 z(inside(rng) * p.l_t * (1.0 - 1e-9), inside(rng) * p.l_n * (1.0 - 1e-9));
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    const Vec2 F = staticCoulombFriction_L(z, v, p, load);
    const Vec2 zdot = staticCoulombFrictionRate(z, v, p);
    // sticking: the displacement follows the body
    EXPECT_EQ(zdot, v);
    const double k_t = p.f_s_t / p.l_t, k_n = p.f_s_n / p.l_n;
    const double stored = 0.5 * k_t * z.x() * z.x() + 0.5 * k_n * z.y() * z.y();
    EXPECT_LE(stored, 0.5 * (p.f_s_t * p.l_t + p.f_s_n * p.l_n) * (1.0 + kRoundOff));
    const double stored_rate = k_t * z.x() * zdot.x() + k_n * z.y() * zdot.y();
    const double scale = std::abs(F.dot(v)) + std::abs(stored_rate) + 1e-300;
    EXPECT_LE(F.dot(v) + stored_rate, kRoundOff * scale);
    if (!damped) {
      // magnitude per direction never beyond the static maximum
      EXPECT_LE(std::abs(F.x()), p.f_s_t * (1.0 + kRoundOff));
      EXPECT_LE(std::abs(F.y()), p.f_s_n * (1.0 + kRoundOff));
    }
  }
}

// Without damping, per direction |f_e| <= max(f_s,e, mu_e N) in every regime.
TEST(StaticCoulombFriction, MagnitudeNeverExceedsMaxOfStaticAndDynamic) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> zz(-2.0, 2.0), N(0.01, 20.0);
  for (int k = 0; k < kSamples; ++k) {
    const StaticCoulombFriction p = randomStatic(rng, false);
    const double load = N(rng);
    const Vec2 z(zz(rng) * p.l_t, zz(rng) * p.l_n);
    const Vec2 F = staticCoulombFriction_L(z, Vec2(randomSpeed(rng), randomSpeed(rng)), p, load);
    EXPECT_LE(std::abs(F.x()), std::max(p.f_s_t, p.mu_t * load) * (1.0 + kRoundOff));
    EXPECT_LE(std::abs(F.y()), std::max(p.f_s_n, p.mu_n * load) * (1.0 + kRoundOff));
  }
}

// Continuity where paper 004's law is continuous: in v across +-v_reg and 0
// while sliding; in z inside the elastic range. At |z| = l the law switches
// from the static maximum f_s to the dynamic mu N: a jump of |f_s - mu N| by
// design (static friction exceeding dynamic friction is the law's point).
TEST(StaticCoulombFriction, ContinuousWhereThePaperLawIs) {
  StaticCoulombFriction p;
  p.mu_t = 0.2;
  p.f_s_t = 0.5;
  p.l_t = 1e-5;
  p.v_reg = 1e-3;
  constexpr double kLoad = 0.981;
  const double L_v = p.mu_t * kLoad / p.v_reg;
  const Vec2 z_slide(p.l_t, 0.0);
  for (double v0 : {-p.v_reg, 0.0, p.v_reg}) {
    const double jump = std::abs(staticCoulombFriction_L(z_slide, Vec2(v0 + kProbe, 0.0), p, kLoad).x() -
                                 staticCoulombFriction_L(z_slide, Vec2(v0 - kProbe, 0.0), p, kLoad).x());
    EXPECT_LE(jump, L_v * 2.0 * kProbe * kLipschitzSlack) << "v0 = " << v0;
  }
  const double L_z = p.f_s_t / p.l_t;
  for (double z0 : {-0.5 * p.l_t, 0.0, 0.9 * p.l_t}) {
    const double dz = 1e-3 * p.l_t;
    const double jump = std::abs(staticCoulombFriction_L(Vec2(z0 + dz, 0.0), Vec2(0.01, 0.0), p, kLoad).x() -
                                 staticCoulombFriction_L(Vec2(z0 - dz, 0.0), Vec2(0.01, 0.0), p, kLoad).x());
    EXPECT_LE(jump, L_z * 2.0 * dz * kLipschitzSlack) << "z0 = " << z0;
  }
  // the designed jump at the static-to-dynamic transition
  const double below = staticCoulombFriction_L(Vec2(p.l_t * (1.0 - 1e-12), 0.0), Vec2(0.01, 0.0), p, kLoad).x();
  const double at = staticCoulombFriction_L(Vec2(p.l_t, 0.0), Vec2(0.01, 0.0), p, kLoad).x();
  EXPECT_NEAR(std::abs(below - at), std::abs(p.f_s_t - p.mu_t * kLoad), kRoundOff);
}

TEST(StaticCoulombFriction, DisplacementRateSticksSlidesAndReverses) {
  StaticCoulombFriction p;
  p.l_t = 1e-5;
  p.l_n = 0.0;
  const Vec2 v(0.02, -0.03);
  // sticking: z follows v
  EXPECT_EQ(staticCoulombFrictionRate(Vec2(0.3e-5, 0.0), v, p).x(), v.x());
  // sliding onward at the boundary: z held
  EXPECT_EQ(staticCoulombFrictionRate(Vec2(1e-5, 0.0), v, p).x(), 0.0);
  // motion reversed at the boundary: z follows v back inward
  EXPECT_EQ(staticCoulombFrictionRate(Vec2(-1e-5, 0.0), v, p).x(), v.x());
  // l = 0: no state (pure dynamic Coulomb in that direction)
  EXPECT_EQ(staticCoulombFrictionRate(Vec2(0.0, 0.0), v, p).y(), 0.0);
}

// l = 0 in both directions is plain Coulomb: the same as paper 002 eq 15 with v_c = v_reg.
TEST(StaticCoulombFriction, ZeroTransitionLengthIsDynamicCoulomb) {
  std::mt19937 rng(9);
  StaticCoulombFriction p;
  p.mu_t = 0.1;
  p.mu_n = 0.6;
  p.l_t = p.l_n = 0.0;
  p.v_reg = 2e-3;
  const CoulombFriction c{p.mu_t, p.mu_n, p.v_reg};
  for (int k = 0; k < 1000; ++k) {
    const Vec2 v(randomSpeed(rng), randomSpeed(rng));
    EXPECT_EQ(staticCoulombFriction_L(Vec2::Zero(), v, p, 2.0), coulombFriction_L(v, c, 2.0));
  }
}

// ---- the GroundFriction element: generalised force does negative power ----------

// Generalised friction force Q = J^T f from RNEA: rnea gives M a + b - J^T f_ext.
Eigen::VectorXd generalisedFriction(const Model& model, Data& data, const GroundFriction& element) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
  Eigen::VectorXd without(model.nv), with(model.nv);
  for (auto& f : data.f_ext) f.setZero();
  rnea(model, data, zero, without);
  element.apply(model, data, 0);
  rnea(model, data, zero, with);
  return without - with;
}

TEST(GroundFrictionElement, GeneralisedForceDoesNegativePower) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StaticCoulombFriction stat;
  stat.f_s_n = 2.0;
  stat.l_n = 1e-5;
  stat.c_s_t = stat.c_s_n = 0.5;
  const std::vector<GroundFrictionLaw> laws = {ViscousFriction{1.0, 5.5},
                                               CoulombFriction{0.01, 0.55, 1e-3},
                                               CoulombFriction{0.3, 0.3, 1e-3},
                                               CoulombFriction{0.01, 0.55, 1e-3, /*per_component=*/false},
                                               CoulombFriction{0.3, 0.3, 1e-3, /*per_component=*/false},
                                               stat};
  for (const GroundFrictionLaw& law : laws) {
    const GroundFriction element(law);
    for (int trial = 0; trial < 200; ++trial) {
      const Model model = testutil::randomChain(1 + trial % 12, rng, Plane::kHorizontal);
      Data data(model);
      testutil::randomState(model, data, rng);
      // some states nearly at rest so the threshold regimes are sampled too
      if (trial % 3 == 0) data.v *= 1e-3;
      data.resizeAct(element.numStates(model));
      // static law: displacement at the boundary (sliding) or zero (damped elastic)
      for (int i = 0; i < data.act.size(); ++i) {
        const double l = i % 2 == 0 ? stat.l_t : stat.l_n;
        data.act[i] = trial % 2 == 0 ? 0.0 : (u(rng) < 0 ? -l : l);
      }
      forwardKinematics(model, data);
      const Eigen::VectorXd Q = generalisedFriction(model, data, element);
      const double power = Q.dot(data.v);
      // the same power from the link forces and CoM velocities
      double power_links = 0.0, scale = 0.0;
      for (int i = 0; i < model.nlink; ++i) {
        const Vec2 F = element.linkForce_L(model, data, i, 0);
        const Vec2 v = comVelocityBody(model, data, model.link_body[i]);
        power_links += F.dot(v);
        scale += F.norm() * v.norm();
      }
      EXPECT_LE(power, kRoundOff * (1.0 + scale)) << "trial " << trial;
      EXPECT_NEAR(power, power_links, kRoundOff * (1.0 + scale));
    }
  }
}

}  // namespace
}  // namespace snakesim

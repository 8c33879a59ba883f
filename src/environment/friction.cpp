#include "snakesim/environment/friction.hpp"

#include <optional>
#include <string>

#include <algorithm>
#include <cmath>

namespace snakesim {

double regularisedSign(double v, double v_c) {
  // paper 002 eq 15: linear below the threshold, sign(v) above it
  if (std::abs(v) >= v_c) return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  return v / v_c;
}

Vec2 viscousFriction_L(const Vec2& v_L, const ViscousFriction& p, double m) {
  // paper 002 eq 16: f_e = -m_i C_e v_i^e, e = t, n
  return Vec2(-m * p.c_t * v_L.x(), -m * p.c_n * v_L.y());
}

Vec2 coulombFriction_L(const Vec2& v_L, const CoulombFriction& p, double N) {
  if (p.per_component) {
    // paper 002 eq 15, per direction: -m g mu_e sign(v_e), linear below v_c
    return Vec2(-N * p.mu_t * regularisedSign(v_L.x(), p.v_c), -N * p.mu_n * regularisedSign(v_L.y(), p.v_c));
  }
  // paper 002 eq 15 applied to the slip speed |v|: the direction of v, linear below v_c
  const double scale = N / std::max(v_L.norm(), p.v_c);
  return Vec2(-p.mu_t * scale * v_L.x(), -p.mu_n * scale * v_L.y());
}

namespace {

// One direction of paper 004 eq 4: elastic while |z| < l (static, up to
// f_s), dynamic Coulomb mu N once the displacement reaches l.
double staticDynamic(double z, double v, double mu, double f_s, double l, double c_s, double v_reg, double N) {
  if (l > 0.0 && std::abs(z) < l) return -(f_s / l) * z - c_s * v;
  return -mu * N * regularisedSign(v, v_reg);
}

double staticRate(double z, double v, double l) {
  if (!(l > 0.0)) return 0.0;
  // sticking, or sliding back inward: the friction point follows the body
  if (std::abs(z) < l || z * v < 0.0) return v;
  // sliding onward: the displacement stays at the transition value
  return 0.0;
}

}  // namespace

Vec2 staticCoulombFriction_L(const Vec2& z, const Vec2& v_L, const StaticCoulombFriction& p, double N) {
  // paper 004 eq 4, e = t, n
  return Vec2(staticDynamic(z.x(), v_L.x(), p.mu_t, p.f_s_t, p.l_t, p.c_s_t, p.v_reg, N),
              staticDynamic(z.y(), v_L.y(), p.mu_n, p.f_s_n, p.l_n, p.c_s_n, p.v_reg, N));
}

Vec2 staticCoulombFrictionRate(const Vec2& z, const Vec2& v_L, const StaticCoulombFriction& p) {
  return Vec2(staticRate(z.x(), v_L.x(), p.l_t), staticRate(z.y(), v_L.y(), p.l_n));
}

namespace {

// `isotropic: x` sets both coefficients (t, n); giving it with either is an error.
std::optional<double> isotropic(Archive& a, const char* key_t, const char* key_n, const char* unit) {
  if (!a.has("isotropic")) {
    a.shorthand("isotropic", Bound::kNonNegative, {unit, "sets both coefficients at once; not with either of them", ""});
    return std::nullopt;
  }
  for (const char* k : {key_t, key_n})
    if (a.has(k)) a.fail("isotropic", std::string("sets both ") + key_t + " and " + key_n + "; give either isotropic or " + k);
  return a.shorthand("isotropic", Bound::kNonNegative, {unit, "sets both coefficients at once; not with either of them", ""});
}

}  // namespace

void describe(Archive& a, ViscousFriction& p) {
  if (const auto iso = isotropic(a, "c_t", "c_n", "1/s")) p.c_t = p.c_n = *iso;
  a.number("c_t", p.c_t, Bound::kNonNegative,
           {"1/s", "tangential coefficient per unit mass, f_t = -m C_t v_t (paper 002: 1)", "paper 002 eq 16"});
  a.number("c_n", p.c_n, Bound::kNonNegative,
           {"1/s", "normal coefficient per unit mass, f_n = -m C_n v_n (paper 002: 5.5)", "paper 002 eq 16"});
}

void describe(Archive& a, CoulombFriction& p) {
  const auto iso = isotropic(a, "mu_t", "mu_n", "");
  if (iso) p.mu_t = p.mu_n = *iso;
  a.number("mu_t", p.mu_t, Bound::kNonNegative, {"", "tangential coefficient (paper 002: 0.01)", "paper 002 eq 15"});
  a.number("mu_n", p.mu_n, Bound::kNonNegative, {"", "normal coefficient (paper 002: 0.55)", "paper 002 eq 15"});
  a.number("v_threshold", p.v_c, Bound::kPositive,
           {"m/s", "v_c: below it the force is linear in v (no value in the paper)", "paper 002 eq 15"});
  // per_component: paper 002 eq 15 axis by axis; vector: the same law on the
  // slip speed |v|, whose equal-coefficient case is isotropic Coulomb friction
  // (friction.hpp). 'isotropic' defaults to the vector form.
  std::string form = iso ? "vector" : (p.per_component ? "per_component" : "vector");
  a.choice("form", form, {"per_component", "vector"},
           {"", "per_component: eq 15 axis by axis; vector: f_e = -mu_e m g v_e / max(|v|, v_c), isotropic when "
                "mu_t = mu_n (default vector when isotropic is given)",
            "paper 002 eq 15"});
  p.per_component = form == "per_component";
}

void describe(Archive& a, StaticCoulombFriction& p) {
  if (const auto iso = isotropic(a, "mu_t", "mu_n", "")) p.mu_t = p.mu_n = *iso;
  a.number("mu_t", p.mu_t, Bound::kNonNegative, {"", "dynamic tangential coefficient (paper 004 case one)", "paper 004 eq 4"});
  a.number("mu_n", p.mu_n, Bound::kNonNegative, {"", "dynamic normal coefficient", "paper 004 eq 4"});
  a.number("f_static_t", p.f_s_t, Bound::kNonNegative, {"N", "maximum static force, tangential", "paper 004 eq 4"});
  a.number("f_static_n", p.f_s_n, Bound::kNonNegative, {"N", "maximum static force, normal", "paper 004 eq 4"});
  a.number("l_t", p.l_t, Bound::kNonNegative,
           {"m", "displacement at which static friction turns dynamic, tangential; 0 = purely dynamic", "paper 004 eq 4"});
  a.number("l_n", p.l_n, Bound::kNonNegative, {"m", "the same, normal", "paper 004 eq 4"});
  a.number("damping_t", p.c_s_t, Bound::kNonNegative, {"N s/m", "damping of the sticking phase (paper 004: none)", ""});
  a.number("damping_n", p.c_s_n, Bound::kNonNegative, {"N s/m", "the same, normal", ""});
  a.number("v_threshold", p.v_reg, Bound::kPositive,
           {"m/s", "regularisation of sign(v) while sliding, as in paper 002 eq 15", ""});
}

}  // namespace snakesim

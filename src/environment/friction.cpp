#include "snakesim/environment/friction.hpp"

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

}  // namespace snakesim

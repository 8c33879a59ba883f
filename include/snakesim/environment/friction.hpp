#pragma once
/// Ground friction laws for one link, in the link's (tangential, normal) axes
/// at its centre of mass. Pure functions: local kinematics and a parameter
/// struct in, a force out (STYLE.md sec. 3). N is the normal load (m g on
/// flat horizontal ground).
#include "snakesim/schema/schema.hpp"
#include "snakesim/spatial/spatial.hpp"

namespace snakesim {

/// Anisotropic viscous friction, coefficients per unit mass (1/s).
struct ViscousFriction {
  static constexpr const char* kTag = "viscous";
  double c_t = 1.0;  ///< tangential, paper 002: C_t = 1
  double c_n = 5.5;  ///< normal, paper 002: C_n = 5.5
};

/// Anisotropic Coulomb friction with a velocity threshold (paper 002 eq 15).
///
/// per_component = true is paper 002 eq 15 as written: each axis saturates on
/// its own, |f_e| <= mu_e N. With equal coefficients that law is not
/// isotropic (a diagonal slip meets sqrt(2) mu N), so per_component = false
/// gives the direction-consistent form f_e = -mu_e N v_e / max(|v|, v_c):
/// with mu_t = mu_n it is isotropic Coulomb friction, |f| <= mu N, opposite
/// to v; along either axis alone both forms agree.
struct CoulombFriction {
  static constexpr const char* kTag = "coulomb";
  double mu_t = 0.01;  ///< tangential coefficient
  double mu_n = 0.55;  ///< normal coefficient
  double v_c = 1e-3;   ///< m/s; below it the force is linear in v (paper 002 eq 15)
  bool per_component = true;
};

/// Coulomb friction with a static-to-dynamic transition by displacement
/// (paper 004 eq 4). Per direction e = t, n: while the friction point has
/// moved less than l_e since it stuck, the force is elastic,
/// -(f_s,e / l_e) z_e - c_s,e zdot_e, up to the static maximum f_s,e; beyond
/// l_e it slides with dynamic force -mu_e N sign(v_e). l_e = 0 gives pure
/// dynamic Coulomb in that direction. The sign is regularised linearly
/// below v_reg (as paper 002 eq 15) so the law is continuous in v.
struct StaticCoulombFriction {
  static constexpr const char* kTag = "coulomb_static";
  double mu_t = 0.001, mu_n = 0.5;  ///< dynamic coefficients (paper 004 case one)
  double f_s_t = 5.0, f_s_n = 0.0;  ///< maximum static forces, N
  double l_t = 1e-5, l_n = 0.0;     ///< displacement at which static turns dynamic, m
  double c_s_t = 0.0, c_s_n = 0.0;  ///< damping of the elastic static phase, N s/m (paper: none)
  double v_reg = 1e-3;              ///< m/s, regularisation of sign(v) while sliding
};

/// Scenario keys of each law (environment.ground; schema/schema.hpp).
/// `isotropic` sets the tangential and normal coefficient at once.
void describe(Archive& a, ViscousFriction& p);
void describe(Archive& a, CoulombFriction& p);
void describe(Archive& a, StaticCoulombFriction& p);

/// paper 002 eq 16: f_e = -m C_e v_e. v_L: CoM velocity in link axes (m/s),
/// m: link mass (kg). Returns N in link axes.
Vec2 viscousFriction_L(const Vec2& v_L, const ViscousFriction& p, double m);

/// paper 002 eq 15, each direction separately. Returns N in link axes.
Vec2 coulombFriction_L(const Vec2& v_L, const CoulombFriction& p, double N);

/// Regularised sign of paper 002 eq 15: sign(v) for |v| >= v_c, v / v_c below.
double regularisedSign(double v, double v_c);

/// paper 004 eq 4 (static/dynamic transition), force for displacement state
/// z (m, per direction) and velocity v_L. Returns N in link axes.
Vec2 staticCoulombFriction_L(const Vec2& z, const Vec2& v_L, const StaticCoulombFriction& p, double N);

/// Rate of the displacement state z of paper 004 eq 4: z grows with v while
/// |z| < l_e (sticking), is held at the boundary while sliding onward, and
/// follows v back inward when the motion reverses.
Vec2 staticCoulombFrictionRate(const Vec2& z, const Vec2& v_L, const StaticCoulombFriction& p);

}  // namespace snakesim

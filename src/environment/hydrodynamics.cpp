#include "snakesim/environment/hydrodynamics.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

namespace {

void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{} must be > 0, got {}", what, v));
}
void requireNonNegative(double v, const char* what) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{} must be >= 0, got {}", what, v));
}

}  // namespace

void validateHydroCoefficients(const HydroCoefficients& c) {
  requireNonNegative(c.c_t, "c_t");
  requireNonNegative(c.c_n, "c_n");
  requireNonNegative(c.c_t2, "c_t2");
  requireNonNegative(c.c_n2, "c_n2");
  requireNonNegative(c.mu_n, "mu_n");
  requireNonNegative(c.lambda1, "lambda1");
  requireNonNegative(c.lambda2, "lambda2");
  requireNonNegative(c.lambda3, "lambda3");
}

HydroCoefficients hydroCoefficientsFromGeometry(const FluidGeometry& g) {
  requirePositive(g.a, "a");
  requirePositive(g.b, "b");
  requirePositive(g.half_length, "half_length");
  requirePositive(g.rho, "rho");
  requireNonNegative(g.C_f, "C_f");
  requireNonNegative(g.C_D, "C_D");
  requireNonNegative(g.C_A, "C_A");
  requireNonNegative(g.C_M, "C_M");
  constexpr double pi = std::numbers::pi;
  const double l = g.half_length;
  const double l3 = l * l * l;
  HydroCoefficients c;
  // Kelasidi et al., ICRA 2014 (paper 001 ref. [2]); l is the half link length:
  // c_t = 1/2 rho pi C_f (a + b)/2 (2l): skin friction over the perimeter
  c.c_t = 0.5 * g.rho * pi * g.C_f * 0.5 * (g.a + g.b) * 2.0 * l;
  // c_n = 1/2 rho C_D (2a) (2l): pressure drag on the projected area
  c.c_n = 0.5 * g.rho * g.C_D * 2.0 * g.a * 2.0 * l;
  // mu_n = rho pi C_A a^2 (2l): added mass of the elliptic section
  c.mu_n = g.rho * pi * g.C_A * g.a * g.a * 2.0 * l;
  // lambda_1 = 1/12 rho pi C_M (a^2 - b^2)^2 l^3: added moment of inertia
  const double d = g.a * g.a - g.b * g.b;
  c.lambda1 = g.rho * pi * g.C_M * d * d * l3 / 12.0;
  // lambda_2 = 1/6 rho pi C_f (a + b) l^3, lambda_3 = 1/8 rho pi C_f (a + b) l^4
  c.lambda2 = g.rho * pi * g.C_f * (g.a + g.b) * l3 / 6.0;
  c.lambda3 = g.rho * pi * g.C_f * (g.a + g.b) * l3 * l / 8.0;
  // paper 001 eqs 7-8 carry the same c_t, c_n for linear and nonlinear drag
  c.c_t2 = c.c_t;
  c.c_n2 = c.c_n;
  return c;
}

Vec2 fluidDrag_L(const Vec2& v_r_L, const HydroCoefficients& c) {
  const double u = v_r_L.x(), w = v_r_L.y();
  // paper 001 eq 7 (linear) + eq 8 (nonlinear, sign(v) v^2 = v |v|), in link axes
  return Vec2(-c.c_t * u - c.c_t2 * u * std::abs(u), -c.c_n * w - c.c_n2 * w * std::abs(w));
}

double fluidDragTorque(double w, const HydroCoefficients& c) {
  // paper 001 eq 10 without its inertial term: -lambda_2 w - lambda_3 w |w|
  return -c.lambda2 * w - c.lambda3 * w * std::abs(w);
}

Vec2 addedMassBias_L(const Vec2& v_L, double w, const Vec2& V_c_L, const HydroCoefficients& c,
                     bool current_term) {
  // paper 001 eq 6 in link axes: f_A = -M_A (v_L' + w x v_L) - mu_n w (t . V_c) e_n;
  // w x v_L = (-w v_y, w v_x) and M_A = diag(0, mu_n) leave only the normal part
  const double tV = current_term ? V_c_L.x() : 0.0;
  return Vec2(0.0, -c.mu_n * w * (v_L.x() + tV));
}

Mat3 hydroAddedInertiaAtCom(const HydroCoefficients& c) {
  Mat3 I = Mat3::Zero();
  // paper 001 eq 10 (lambda_1 theta'') and eq 6 (mu_n, normal only: mu_t = 0)
  I(0, 0) = c.lambda1;
  I(2, 2) = c.mu_n;
  return I;
}

Hydrodynamics::Hydrodynamics(HydroParams params) : p_(std::move(params)) {
  if (p_.coefficients.empty()) throw std::invalid_argument("hydrodynamics: no coefficients given");
  for (const auto& c : p_.coefficients) validateHydroCoefficients(c);
  if (!p_.current.allFinite()) throw std::invalid_argument("hydrodynamics: current must be finite");
}

void Hydrodynamics::addInertia(Model& model) const {
  if (p_.coefficients.size() != 1 && static_cast<int>(p_.coefficients.size()) != model.nlink)
    throw std::invalid_argument(fmt::format("hydrodynamics: expected 1 or {} coefficient sets, got {}", model.nlink,
                                            p_.coefficients.size()));
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    // exact added inertia: diag(lambda_1, 0, mu_n) at the CoM, shifted to the body origin
    model.inertia_added[b] += shiftInertiaToOrigin(hydroAddedInertiaAtCom(link(i)), model.com[b]);
  }
}

void Hydrodynamics::apply(const Model& model, Data& data, int /*act_offset*/) const {
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    const HydroCoefficients& c = link(i);
    const double w = data.V[b][0];
    const Vec2 v_L = comVelocityBody(model, data, b);
    // paper 001 eq 9: velocity relative to the current, in link axes
    const Vec2 V_c_L = data.X_world[b].rotateInverse(p_.current);
    const Vec2 v_r = v_L - V_c_L;
    // paper 001 eqs 7-8 (drag) and the velocity part of eq 6 (added mass)
    const Vec2 F = fluidDrag_L(v_r, c) + addedMassBias_L(v_L, w, V_c_L, c, p_.added_mass_current_term);
    // paper 001 eq 10 (the lambda_1 part is inertia)
    const double tau = fluidDragTorque(w, c);
    data.f_ext[b] += wrenchAtOrigin(model.com[b], F, tau);
  }
}

double Hydrodynamics::dissipation(const Model& model, const Data& data) const {
  double p = 0.0;
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    const double w = data.V[b][0];
    const Vec2 v_r = comVelocityBody(model, data, b) - data.X_world[b].rotateInverse(p_.current);
    // power taken from the relative motion by drag and drag torque
    p -= fluidDrag_L(v_r, link(i)).dot(v_r) + fluidDragTorque(w, link(i)) * w;
  }
  return p;
}

void Hydrodynamics::outputColumns(const Model& /*model*/, std::vector<std::string>& names) const {
  names.push_back("fluid_dissipation_W");
}

void Hydrodynamics::outputValues(const Model& model, const Data& data, int /*act_offset*/,
                                 std::vector<double>& out) const {
  out.push_back(dissipation(model, data));
}

void describe(Archive& a, HydroCoefficients& c) {
  a.number("c_t", c.c_t, Bound::kNonNegative, {"N s/m", "linear drag, tangential (paper 001: 0.2639)", "paper 001 eq 7"});
  a.number("c_n", c.c_n, Bound::kNonNegative, {"N s/m", "linear drag, normal (paper 001: 4.2)", "paper 001 eq 7"});
  if (!a.has("c_t2")) c.c_t2 = c.c_t;
  if (!a.has("c_n2")) c.c_n2 = c.c_n;
  a.number("c_t2", c.c_t2, Bound::kNonNegative, {"N s^2/m^2", "nonlinear drag, tangential (default c_t)", "paper 001 eq 8"});
  a.number("c_n2", c.c_n2, Bound::kNonNegative, {"N s^2/m^2", "nonlinear drag, normal (default c_n)", "paper 001 eq 8"});
  a.number("mu_n", c.mu_n, Bound::kNonNegative, {"kg", "added mass, normal (paper 001: 0.3957)", "paper 001 eq 6"});
  a.number("lambda1", c.lambda1, Bound::kNonNegative, {"kg m^2", "rotational added inertia", "paper 001 eq 10"});
  a.number("lambda2", c.lambda2, Bound::kNonNegative, {"N m s", "linear drag torque", "paper 001 eq 10"});
  a.number("lambda3", c.lambda3, Bound::kNonNegative, {"N m s^2", "nonlinear drag torque", "paper 001 eq 10"});
}

void describe(Archive& a, FluidGeometry& g) {
  a.number("a", g.a, Bound::kPositive, {"m", "half width of the elliptic cross-section", "paper 001 ref. [2]"});
  a.number("b", g.b, Bound::kPositive, {"m", "half height of the cross-section", "paper 001 ref. [2]"});
  a.number("rho", g.rho, Bound::kPositive, {"kg/m^3", "fluid density", "paper 001 ref. [2]"});
  a.number("C_f", g.C_f, Bound::kNonNegative, {"", "skin friction coefficient", "paper 001 ref. [2]"});
  a.number("C_D", g.C_D, Bound::kNonNegative, {"", "drag coefficient", "paper 001 ref. [2]"});
  a.number("C_A", g.C_A, Bound::kNonNegative, {"", "added mass coefficient", "paper 001 ref. [2]"});
  a.number("C_M", g.C_M, Bound::kNonNegative, {"", "added inertia coefficient", "paper 001 ref. [2]"});
}

}  // namespace snakesim

#pragma once
/// Hydrodynamics of a fully immersed planar snake (paper 001 eqs 5-10, the
/// "complex model" of its ref. [2]: Kelasidi, Pettersen, Gravdahl, Liljebaeck,
/// "Modeling of underwater snake robots", ICRA 2014).
///
/// Per link, in the link's (tangential x, normal y) axes at its centre of mass:
///  - added mass (eq 6): f_A = -M_A (R^T a) - mu_n theta' (t . V_c) e_n, with
///    M_A = diag(0, mu_n) and a the CoM's world acceleration. Since
///    R^T a = d/dt(v_L) + w x v_L, this is an extra inertia M_A (entered
///    exactly into the mass matrix by addInertia, never lagged) plus the
///    velocity-product force -M_A (w x v_L) and the current term, both
///    applied as forces by apply();
///  - linear drag (eq 7) -diag(c_t, c_n) v_r and nonlinear drag (eq 8)
///    -diag(c_t2, c_n2) sign(v_r) v_r^2, with v_r the velocity relative to a
///    constant current V_c (eq 9);
///  - fluid torque (eq 10) -lambda_1 theta'' - lambda_2 theta' - lambda_3 theta'|theta'|,
///    whose lambda_1 part is again inertia (rotational added inertia).
/// Pure functions first (STYLE.md sec. 3), then the ForceElement.
#include <string>
#include <vector>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

/// Fluid coefficients of one link (paper 001 eqs 6-8, 10). Units as marked.
struct HydroCoefficients {
  double c_t = 0.0;      ///< linear drag, tangential (N s/m), eq 7
  double c_n = 0.0;      ///< linear drag, normal (N s/m), eq 7
  double c_t2 = 0.0;     ///< nonlinear drag, tangential (N s^2/m^2), eq 8
  double c_n2 = 0.0;     ///< nonlinear drag, normal (N s^2/m^2), eq 8
  double mu_n = 0.0;     ///< added mass in the normal direction (kg), eq 6 (mu_t = 0)
  double lambda1 = 0.0;  ///< rotational added inertia (kg m^2), eq 10
  double lambda2 = 0.0;  ///< linear drag torque (N m s), eq 10
  double lambda3 = 0.0;  ///< nonlinear drag torque (N m s^2), eq 10
};

/// Link geometry and fluid constants from which paper 001's ref. [2]
/// computes the coefficients: an elliptic cross-section with half-axes a
/// (the one facing the normal flow: projected width 2a) and b, half link
/// length l, density rho, skin-friction, drag, added-mass and added-moment
/// coefficients.
struct FluidGeometry {
  double a = 0.03;            ///< m
  double b = 0.05;            ///< m
  double half_length = 0.07;  ///< l (m): HALF the link length
  double rho = 1000.0;        ///< kg/m^3
  double C_f = 0.03;
  double C_D = 1.0;
  double C_A = 1.0;
  double C_M = 1.0;
};

/// Coefficients of ref. [2] (Kelasidi et al., ICRA 2014), with 2l the link
/// length:
///   c_t = 1/2 rho pi C_f (a + b)/2 (2l)     c_n = 1/2 rho C_D (2a) (2l)
///   mu_n = rho pi C_A a^2 (2l)             lambda_1 = 1/12 rho pi C_M (a^2 - b^2)^2 l^3
///   lambda_2 = 1/6 rho pi C_f (a + b) l^3   lambda_3 = 1/8 rho pi C_f (a + b) l^4
/// Paper 001 eqs 7 and 8 use the same c_t, c_n for the linear and the
/// nonlinear drag, so c_t2 = c_t and c_n2 = c_n here. Throws
/// std::invalid_argument naming the field if a size or rho is <= 0 or a
/// coefficient is < 0.
HydroCoefficients hydroCoefficientsFromGeometry(const FluidGeometry& g);

/// Scenario keys of the coefficients (environment.water, model full) and of
/// the geometry they can be computed from (environment.water.geometry; the
/// half length comes from the links, not a key).
void describe(Archive& a, HydroCoefficients& c);
void describe(Archive& a, FluidGeometry& g);

/// Throws std::invalid_argument naming the first negative coefficient.
void validateHydroCoefficients(const HydroCoefficients& c);

/// paper 001 eqs 7-8: drag on one link (N, link axes at the CoM) for its CoM
/// velocity relative to the fluid v_r (m/s, link axes, eq 9).
Vec2 fluidDrag_L(const Vec2& v_r_L, const HydroCoefficients& c);

/// paper 001 eq 10 without the inertial lambda_1 term: -lambda_2 w - lambda_3 w|w|
/// (N m) for the link's angular rate w (rad/s).
double fluidDragTorque(double w, const HydroCoefficients& c);

/// paper 001 eq 6, velocity-product part (N, link axes at the CoM): the
/// normal force -mu_n w (v_L,x + current_term * (t . V_c)), with v_L the CoM
/// velocity and V_c_L the current, both in link axes. The acceleration part
/// -M_A (R^T a) is inertia (hydroAddedInertiaAtCom).
Vec2 addedMassBias_L(const Vec2& v_L, double w, const Vec2& V_c_L, const HydroCoefficients& c,
                     bool current_term);

/// The inertia that paper 001 eqs 6 and 10 add, as a planar spatial inertia
/// at the CoM in link axes, order (w, x, y): diag(lambda_1, 0, mu_n).
Mat3 hydroAddedInertiaAtCom(const HydroCoefficients& c);

struct HydroParams {
  /// One set for all links, or one per link (size nlink).
  std::vector<HydroCoefficients> coefficients = {HydroCoefficients{}};
  Vec2 current = Vec2::Zero();  ///< (V_x, V_y), constant, world axes (m/s), eq 9
  /// Keep eq 6's current term -mu_n theta' (t . V_c) e_n (the paper's model).
  /// Without it the added-mass force is -M_A (R^T a), which is the same as
  /// -M_A (d/dt v_r + w x v_r) in relative velocities for a constant current.
  bool added_mass_current_term = true;
};

/// All links of the snake immersed in the fluid (paper 001 eqs 5-10).
class Hydrodynamics final : public ForceElement {
 public:
  /// Throws std::invalid_argument on negative coefficients.
  explicit Hydrodynamics(HydroParams params);
  std::string name() const override { return "hydrodynamics"; }
  /// Adds diag(lambda_1, 0, mu_n) at each link's CoM to model.inertia_added.
  /// Throws if the per-link list does not match model.nlink.
  void addInertia(Model& model) const override;
  /// Adds drag, fluid torque and the velocity-product part of added mass to
  /// data.f_ext. Needs forwardKinematics. Allocates nothing.
  void apply(const Model& model, Data& data, int act_offset) const override;
  /// "fluid_dissipation_W": power the drag forces and torques take from the
  /// relative motion, -sum_i (f_D,i . v_r,i + tau_D,i w_i) >= 0.
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;

  const HydroParams& params() const { return p_; }
  /// Coefficients of link i.
  const HydroCoefficients& link(int i) const { return p_.coefficients.size() == 1 ? p_.coefficients[0] : p_.coefficients[i]; }
  /// Power dissipated by drag and drag torques at data's state (W), >= 0.
  double dissipation(const Model& model, const Data& data) const;

 private:
  HydroParams p_;
};

}  // namespace snakesim

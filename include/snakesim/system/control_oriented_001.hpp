#pragma once
/// The control-oriented model of an underwater snake robot (paper 001
/// eqs 14-21, from its ref. [44]: Kelasidi, Pettersen, Gravdahl, "A
/// control-oriented model of underwater snake robots", ROBIO 2014), which
/// extends Liljebaeck's simplified land model (Snake Robots, 2013, ch. 6):
/// the links do not rotate relative to the body frame t-n, they translate in
/// its normal direction, and phi_i is the normal distance between the CoMs
/// of links i and i+1 (m), not an angle.
///
/// State (eq 18), size 2N + 4: x = (phi (N-1), theta, p_x, p_y, v_phi (N-1),
/// v_theta, v_t, v_n). The joints run under the feedback-linearising
/// control of eq 20, so v_phi' = u_bar (eq 21), with u_bar from the PD law of
/// eq 23 on the gait of eq 22 (SinusoidGait).
///
/// Extraction notes (derived here, see docs/water.md): eq 15's
/// "D_bar phi'" in the added-mass force must be the joint acceleration
/// D_bar v_phi' (an added-mass force is proportional to acceleration); with
/// that reading, summing eqs 15-16 over the links and solving the 2x2
/// system N m v_t' = e^T f_t, N m v_n' = e^T f_n reproduces eqs 19g-19h
/// term by term (the extraction garbled eq 19h's left side), and the
/// per-link normal balance reproduces eq 19e.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "snakesim/control/joint_control.hpp"
#include "snakesim/gaits/gait.hpp"
#include "snakesim/system/ode_system.hpp"

namespace snakesim {

/// Parameters of the control-oriented model (paper 001 Table 2, eqs 15-19).
struct ControlOrientedParams {
  int links = 10;          ///< N
  double l = 0.07;         ///< l of eqs 16, 19 (m): c_p = (c_n - c_t)/(2l), k_1 = mu_n/l
  double m = 0.6597;       ///< link mass (kg)
  double c_t = 0.45;       ///< tangential drag (N s/m), eq 16
  double c_n = 5.0;        ///< normal drag (N s/m), eq 16
  double mu_n = 0.4;       ///< added mass (kg), eq 15
  double lambda1 = 0.5;    ///< lambda~_1, rotational drag (1/s), eqs 17, 19f
  double lambda2 = 20.0;   ///< lambda~_2, joint-to-turning gain (1/m^2 with phi in m), eq 19f
  double lambda3 = 0.01;   ///< lambda~_3, rotational added mass (-), eqs 17, 19f
  /// Metres of joint coordinate per unit of the gait's phi* (eq 22). The
  /// paper applies eq 22 to phi unchanged: 1.
  double gait_scale = 1.0;
  double g = 9.81;         ///< for the cost of transport only (m/s^2)
  /// How the scenario sets l from robot.link_length (key l_reading): half the
  /// link length (Table 1's l, the complex model's) or the link length (Table
  /// 2 defines l as "the length of a link" for the control-oriented model).
  enum class LReading { kHalfLength, kLinkLength };
  LReading l_reading = LReading::kHalfLength;
};

/// Scenario keys (environment.water for model control_oriented); links, l,
/// m come from the robot, gait_scale defaults to l.
void describe(Archive& a, ControlOrientedParams& p);

/// The model with its constant matrices (A, D, D_bar = D^T (D D^T)^-1, ...).
class ControlOrientedModel {
 public:
  /// Throws std::invalid_argument naming the field on N < 2, l, m <= 0, or a
  /// negative coefficient.
  explicit ControlOrientedModel(const ControlOrientedParams& p);
  const ControlOrientedParams& params() const { return p_; }
  int N() const { return p_.links; }
  int size() const { return 2 * p_.links + 4; }
  /// Indices into the state.
  int iPhi() const { return 0; }
  int iTheta() const { return N() - 1; }
  int iPx() const { return N(); }
  int iPy() const { return N() + 1; }
  int iVphi() const { return N() + 2; }
  int iVtheta() const { return 2 * N() + 1; }
  int iVt() const { return 2 * N() + 2; }
  int iVn() const { return 2 * N() + 3; }
  /// c_p = (c_n - c_t) / (2 l), eq 16.
  double cp() const { return (p_.c_n - p_.c_t) / (2.0 * p_.l); }

  /// Closed-loop right-hand side (eqs 19a-d, 19f-h with v_phi' = u_bar,
  /// eq 21). u_bar (N-1): commanded joint accelerations (m/s^2). Writes
  /// xdot (2N + 4) and, if u is given, the actuator forces of eq 20 (N-1, N).
  void rates(const Eigen::VectorXd& x, const Eigen::VectorXd& u_bar, Eigen::VectorXd& xdot,
             Eigen::VectorXd* u = nullptr) const;
  /// eq 19e: joint accelerations (N-1) for actuator forces u (N-1) at state x,
  /// given the forward acceleration v_t'.
  Eigen::VectorXd jointAcceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double v_t_dot) const;
  /// Normal velocities of the link CoMs, v_n e - D_bar v_phi (N).
  Eigen::VectorXd linkNormalVelocities(const Eigen::VectorXd& x) const;

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& D() const { return D_; }
  const Eigen::MatrixXd& Dbar() const { return Dbar_; }

 private:
  ControlOrientedParams p_;
  Eigen::MatrixXd A_, D_, Dbar_, ADbar_, ADt_, DDt_inv_;
};

/// A run of the control-oriented model.
struct ControlOrientedRun {
  SinusoidGait gait;                 ///< eq 22 (alpha etc. as phi*; scaled by gait_scale)
  ComputedTorqueControl controller;  ///< kp, kd of eq 23 (always eqs 20-21)
  Vec3 initial_pose = Vec3::Zero();  ///< p_x, p_y (m), theta (rad)
  bool joints_on_reference = true;   ///< start on phi*(0), phi*'(0); else straight at rest
};

/// Trajectory columns of the control-oriented model: those of
/// standardTrajectoryColumns() (base = the CoM, heading = theta; phi_i are
/// the model's linear joint coordinates in m although named _rad; tau_i are
/// the actuator forces u_i of eq 20 in N although named _Nm; kinetic energy
/// of the link translations incl. added mass; potential energy 0), then
/// v_t_m_per_s, v_n_m_per_s, v_theta_rad_per_s.
std::vector<std::string> controlOrientedColumns(const ControlOrientedModel& model);

/// The closed loop (gait eq 22, PD command eq 23, rates eqs 19-21) as an ODE
/// system that simulate() runs with the shared integrators and metrics.
/// Its state in a Data: q = (phi (N-1), theta, p_x, p_y) and
/// v = (v_phi (N-1), v_theta, V_x, V_y), with the CoM velocity in world axes
/// (V_x, V_y) = R(theta) (v_t, v_n), so that q' = v holds as the integrators
/// assume; the rates of (v_t, v_n) of eqs 19g-19h map to (V_x, V_y)' by the
/// product rule. Metrics: power sum |u_i v_phi,i| (eqs 27-28), slip from
/// the link normal velocities, cost of transport with weight N m g.
class ControlOrientedSystem final : public OdeSystem {
 public:
  ControlOrientedSystem(const ControlOrientedParams& params, const ControlOrientedRun& run);
  const ControlOrientedModel& model() const { return model_; }
  /// The state of eq 18 from a Data (x = (phi, theta, p_x, p_y, v_phi, v_theta, v_t, v_n)).
  Eigen::VectorXd stateOf(const Data& data) const;
  /// The initial state of the run at t = 0 (on the reference or straight, at rest).
  void setInitialState(Data& data) const;

  int nv() const override { return model_.N() + 2; }
  int na() const override { return 0; }
  Data makeData() const override;
  void forward(Data& data) const override;
  std::vector<std::string> trajectoryColumns() const override { return controlOrientedColumns(model_); }
  void appendRow(const Data& data, const Vec2& forward, std::vector<double>& out) const override;
  std::string firstBadQuantity(const Data& data) const override;
  LocomotionSample sample(const Data& data) const override;
  Vec2 initialForward(const Data& data) const override;
  std::optional<double> gaitPeriod() const override { return snakesim::gaitPeriod(run_.gait); }
  double weight() const override { return model_.N() * model_.params().m * model_.params().g; }

 private:
  ControlOrientedModel model_;
  ControlOrientedRun run_;
};

}  // namespace snakesim

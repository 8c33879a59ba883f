#pragma once
/// Joint-space controllers: the parameter structs of computed torque
/// (paper 001 eq 23 as an acceleration command), torque PD, open loop
/// (paper 004 eq 14's torques) and motor-side PD (paper 000 eq 33), and
/// their control laws as pure functions. The classes live in src/control/.
#include "snakesim/schema/schema.hpp"

namespace snakesim {

/// paper 001 eqs 20-21, 23: u = phi*'' + k_d (phi*' - phi') + k_p (phi* - phi)
/// is imposed as the joint acceleration; the torque that realises it on the
/// floating-base chain comes from hybrid dynamics (collocated partial
/// feedback linearisation). With the state on the reference this is paper
/// 004's shape-to-motion (eq 11).
struct ComputedTorqueControl {
  static constexpr const char* kTag = "computed_torque";
  double kp = 20.0;        ///< 1/s^2 (paper 001: 20)
  double kd = 5.0;         ///< 1/s (paper 001: 5)
  double tau_limit = 0.0;  ///< symmetric torque limit (N m); 0 = none
};

/// Plain torque PD: tau = k_p (phi* - phi) + k_d (phi*' - phi').
struct PdTorqueControl {
  static constexpr const char* kTag = "pd_torque";
  double kp = 20.0;        ///< N m/rad
  double kd = 5.0;         ///< N m s/rad
  double tau_limit = 0.0;  ///< N m; 0 = none
};

/// Open-loop torques from the gait (paper 004 eq 14).
struct OpenLoopControl {
  static constexpr const char* kTag = "open_loop";
  double tau_limit = 0.0;  ///< N m; 0 = none
};

/// paper 000 eq 33, motor side of series elastic actuators: the generalised
/// force on each rotor coordinate beta_j (the output-side torque U = n tau_m,
/// see actuators/series_elastic.hpp) is U = -k_p (beta - phi*) - k_d (beta' - phi*'),
/// with the joint reference phi* as feedforward. Needs a rotor on every joint.
struct MotorPdControl {
  static constexpr const char* kTag = "motor_pd";
  double kp = 20.0;        ///< N m/rad on the output side (paper 000: 30)
  double kd = 5.0;         ///< N m s/rad (paper 000: 15)
  double tau_limit = 0.0;  ///< N m; 0 = none
};

/// Scenario keys (schema/schema.hpp).
void describe(Archive& a, ComputedTorqueControl& c);
void describe(Archive& a, PdTorqueControl& c);
void describe(Archive& a, OpenLoopControl& c);
void describe(Archive& a, MotorPdControl& c);

/// paper 001 eq 23: the commanded joint acceleration.
inline double pdAccelerationCommand(double phi_ref, double phi_dot_ref, double phi_ddot_ref, double phi,
                                    double phi_dot, double kp, double kd) {
  return phi_ddot_ref + kd * (phi_dot_ref - phi_dot) + kp * (phi_ref - phi);
}

/// paper 000 eq 33: U = -K_p (beta - alpha^d) - K_d (beta' - alpha^d'), the
/// generalised force on the motor output coordinate (N m).
inline double motorPdTorque(double beta_ref, double beta_dot_ref, double beta, double beta_dot, double kp, double kd) {
  return -kp * (beta - beta_ref) - kd * (beta_dot - beta_dot_ref);
}

/// Torque PD on the joint error.
inline double pdTorque(double phi_ref, double phi_dot_ref, double phi, double phi_dot, double kp, double kd) {
  return kp * (phi_ref - phi) + kd * (phi_dot_ref - phi_dot);
}

}  // namespace snakesim

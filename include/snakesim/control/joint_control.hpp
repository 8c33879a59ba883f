#pragma once
/// Joint controllers. Which one runs is named in the scenario
/// (controller.type), because the papers' PD (paper 001 eq 23) is an
/// acceleration command, not a torque.
#include "snakesim/control/adaptive_gait.hpp"

namespace snakesim {

struct JointController {
  enum class Type {
    /// paper 001 eqs 20-21, 23: u = phi*'' + k_d (phi*' - phi') + k_p (phi* - phi)
    /// is imposed as the joint acceleration; the torque that realises it on the
    /// floating-base chain comes from hybrid dynamics (collocated partial
    /// feedback linearisation). With the state on the reference this is
    /// paper 004's shape-to-motion (eq 11).
    kComputedTorque,
    /// Plain torque PD: tau = k_p (phi* - phi) + k_d (phi*' - phi') (N m, k_p in N m/rad).
    kPdTorque,
    /// Open-loop torques from the gait (paper 004 eq 14).
    kOpenLoopTorque,
    /// paper 000 eq 33, motor side of series elastic actuators: the
    /// generalised force on each rotor coordinate beta_j (the output-side
    /// torque U = n tau_m, see actuators/series_elastic.hpp) is
    /// U = -k_p (beta - phi*) - k_d (beta' - phi*'), with the joint reference
    /// phi* as feedforward. Needs a rotor on every joint.
    kMotorPd,
    /// paper 000 eqs 33-35: kMotorPd tracking the pedal wave of eq 34 whose
    /// spatial frequencies follow the admittance of eq 35 driven by the
    /// measured spring torques. Needs a pedal_wave gait and a
    /// SeriesElasticSpring element. States (2 (N-1) in data.act after the
    /// force elements'): Pi, then Pi'.
    kAdaptivePedal,
  };
  Type type = Type::kComputedTorque;
  double kp = 20.0;  ///< 1/s^2 for computed torque, N m/rad for PD torque
  double kd = 5.0;   ///< 1/s for computed torque, N m s/rad for PD torque
  /// Optional symmetric torque limit (N m); 0 = none.
  double tau_limit = 0.0;
  /// kAdaptivePedal only: paper 000 eq 35.
  AdaptiveGaitParams adaptive;
};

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

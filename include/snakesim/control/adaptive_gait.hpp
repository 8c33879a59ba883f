#pragma once
/// Adaptive gait control in gait-parameter space (paper 000 eq 35, Fig. 8):
/// the spatial frequencies Pi = (eta_1..eta_{N-1}) obey the admittance
///   M_d (Pi'' - Pi_n'') + D_d (Pi' - Pi_n') + K_d (Pi - Pi_n) = k_c Q_e,
/// Q_e the spring torques of the series elastic actuators (N m). Pi_n is
/// constant here, so Pi_n' = Pi_n'' = 0. With k_c = 0 and Pi(0) = Pi_n,
/// Pi(0)' = 0 the solution is Pi = Pi_n exactly: the open-loop gait.
#include <vector>

namespace snakesim {

struct AdaptiveGaitParams {
  double M_d = 1.0;    ///< N m s^2/rad, paper 000
  double D_d = 10.0;   ///< N m s/rad, paper 000
  double K_d = 17.5;   ///< N m/rad, paper 000
  double k_c = 0.0;    ///< feedback gain (paper 000's best: 10.1)
  /// Nominal spatial frequencies Pi_n (rad); one value for all, one per
  /// joint, or empty = the pedal wave gait's eta.
  std::vector<double> Pi_n;
};

/// paper 000 eq 35 solved for Pi'' (rad/s^2), one joint.
inline double admittanceAcceleration(double Pi, double Pi_dot, double Pi_n, double Q_e, const AdaptiveGaitParams& p) {
  return (p.k_c * Q_e - p.D_d * Pi_dot - p.K_d * (Pi - Pi_n)) / p.M_d;
}

}  // namespace snakesim

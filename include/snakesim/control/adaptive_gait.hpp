#pragma once
/// Adaptive gait control in gait-parameter space (paper 000 eq 35, Fig. 8):
/// the spatial frequencies Pi = (eta_1..eta_{N-1}) obey the admittance
///   M_d (Pi'' - Pi_n'') + D_d (Pi' - Pi_n') + K_d (Pi - Pi_n) = k_c Q_e,
/// Q_e the spring torques of the series elastic actuators (N m). Pi_n is
/// constant here, so Pi_n' = Pi_n'' = 0. With k_c = 0 and Pi(0) = Pi_n,
/// Pi(0)' = 0 the solution is Pi = Pi_n exactly: the open-loop gait.
#include <vector>

#include "snakesim/control/controller.hpp"
#include "snakesim/control/joint_control.hpp"
#include "snakesim/gaits/pedal_wave.hpp"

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

/// paper 000 eqs 33-35: motor-side PD tracking the pedal wave of eq 34 whose
/// spatial frequencies follow the admittance of eq 35, driven by the
/// measured spring torques (the sensor "spring_torque"). Needs a pedal_wave
/// gait and series elastic actuators.
struct AdaptivePedalControl {
  static constexpr const char* kTag = "adaptive_pedal";
  MotorPdControl motor;          ///< kp, kd, tau_limit of eq 33
  AdaptiveGaitParams adaptive;   ///< eq 35
};

void describe(Archive& a, AdaptivePedalControl& c);

/// The adaptive controller. States (2 (N-1)): Pi, then Pi'. Its adapted
/// reference (eq 34 with the current Pi) goes to data.ref_ctl; data.ref
/// keeps the gait's own.
class AdaptivePedalController final : public Controller {
 public:
  /// Throws std::invalid_argument when the gait is not a pedal wave, no
  /// element provides "spring_torque", or the parameters are out of range.
  AdaptivePedalController(const AdaptivePedalControl& params, const ControlSetup& setup);
  std::string type() const override { return AdaptivePedalControl::kTag; }
  int numStates() const override { return 2 * njoint_; }
  void initialState(const Model& model, double t, double* act) const override;
  bool apply(const Model& model, Data& data, int act_offset) const override;
  /// Pi_<j>_rad (paper 000 eq 35's adapted spatial frequency eta_j of joint
  /// j = 1..N-1) and Pi_dev_<j>_rad = Pi_j - Pi_n_j (the correction the law makes).
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;
  /// Nominal spatial frequency Pi_n of joint j (rad).
  double nominalSpatialFrequency(int j) const;

 private:
  AdaptivePedalControl p_;
  PedalWaveGait gait_;  // its own copy, adapted through Pi
  SensorRef spring_;
  int njoint_;
};

}  // namespace snakesim

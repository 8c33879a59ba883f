#pragma once
/// Locomotion metrics accumulated along a run, on every integrator step (not
/// the decimated output), by the trapezoidal rule.
#include <optional>

#include "snakesim/sim/system.hpp"

namespace snakesim {

struct Metrics {
  double duration_s = 0.0;
  Vec2 com_start_m = Vec2::Zero();
  Vec2 com_end_m = Vec2::Zero();
  double com_displacement_m = 0.0;        ///< |p(T) - p(0)|
  Vec2 forward_direction = Vec2::UnitX(); ///< unit vector
  double forward_distance_m = 0.0;        ///< (p(T) - p(0)) . e_forward
  /// paper 001 eq 24: |p_CM(T) - p_CM(0)| / T.
  double average_speed_m_per_s = 0.0;
  /// Forward velocity: (p(T) - p(0)) . e_forward / T.
  double forward_velocity_m_per_s = 0.0;
  /// paper 001 eq 27: integral of sum_i |u_i phi_i'| over the run (J).
  double energy_abs_J = 0.0;
  /// Net joint work, integral of sum_i u_i phi_i' (J).
  double energy_net_J = 0.0;
  /// paper 001 eq 28 over the run (W).
  double average_power_W = 0.0;
  /// paper 001 eq 28 over the largest whole number of gait cycles (W), if periodic.
  std::optional<double> average_power_cycles_W;
  int gait_cycles = 0;
  /// paper 002 eq 14: joint energy over distance travelled (J/m), absolute power.
  double energy_per_distance_J_per_m = 0.0;
  /// Cost of transport: energy_abs / (total mass * g * distance), dimensionless.
  double cost_of_transport = 0.0;
  /// (1/T) integral of sum_i tau_i^2 (N^2 m^2), paper 004 eq 13.
  double mean_square_torque_N2m2 = 0.0;
  /// (1/T) integral of mean over links of |v_normal| (m/s): normal-direction slip rate.
  double mean_normal_slip_m_per_s = 0.0;
  /// Normal-direction slip distance per link: integral of mean |v_normal| (m).
  double normal_slip_distance_m = 0.0;
  /// paper 004 eq 13 (as derived): S / (slip distance * mean square torque).
  double locomotive_efficiency = 0.0;
};

class MetricsAccumulator {
 public:
  /// forward: unit direction; empty = the initial tail-to-head direction.
  MetricsAccumulator(const System& system, const Data& data0, std::optional<Vec2> forward);
  /// Call after every accepted step with forward() evaluated at data's state
  /// (so data.qfrc_actuator holds the torques at that state).
  void update(const Data& data);
  Metrics finish(const Data& data) const;

 private:
  struct Sample { double power_abs, power_net, tau_sq, slip; };
  Sample sample(const Data& data) const;
  const System& system_;
  Metrics m_;
  double t0_ = 0.0;      ///< start of the run (s)
  double t_prev_ = 0.0;
  Sample prev_{};
  double e_abs_ = 0.0, e_net_ = 0.0, tau_sq_int_ = 0.0, slip_int_ = 0.0;
  std::optional<double> period_;
  double cycle_energy_ = 0.0, cycle_time_ = 0.0;  ///< energy and time (since t0) at the last whole cycle
  int cycles_ = 0;
};

}  // namespace snakesim

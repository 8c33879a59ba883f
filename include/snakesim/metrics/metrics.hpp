#pragma once
/// Locomotion metrics accumulated along a run, on every integrator step (not
/// the decimated output), by the trapezoidal rule. The accumulator takes
/// what it measures (a LocomotionSample per step, the gait period), not the
/// system: the multibody sample comes from (model, data), the
/// control-oriented model makes its own.
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/model/data.hpp"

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
  /// paper 001 eq 28 over the last whole gait cycle only (W), if periodic: the
  /// steady-state single-cycle power, free of the start-up transient that the
  /// whole-cycle average above still contains.
  std::optional<double> power_last_cycle_W;
  int gait_cycles = 0;
  /// paper 002 eq 14: joint energy over distance travelled (J/m), absolute power.
  double energy_per_distance_J_per_m = 0.0;
  /// paper 002 eq 14 as printed: integral of sum_i tau_i omega_i, tau_i the
  /// torque of joint i and omega_i the absolute angular rate of link i (the
  /// joint's proximal link, same index), signed, over the distance (J/m).
  double energy_per_distance_printed_J_per_m = 0.0;
  /// paper 002 eq 14 read as net joint work: energy_net over the distance (J/m).
  double energy_per_distance_net_J_per_m = 0.0;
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
  /// Energy the joint end stops took from the chain over the run (J):
  /// robot.joint_limit (environment/joint_limit.hpp), the muscles' stops
  /// included; 0 without stops.
  double joint_limit_energy_J = 0.0;
  /// Self-intersection (metrics/self_intersection.hpp), checked at every
  /// trajectory row: times the body went from not crossing itself to crossing
  /// (a run that starts crossed counts one), and the time spent crossed
  /// (trapezoidal rule over the checks, s). Empty when the system has no link
  /// geometry to check (the control-oriented model).
  std::optional<int> self_intersection_events;
  std::optional<double> self_intersection_time_s;
  /// Stair runs (paper 000 sec. 4.2; stairCrossing below): 1 when the robot
  /// got over the stair, 0 when not; NaN when the terrain has no stair.
  double climbed = std::nan("");
  /// When the tail passed the stair's far edge (s); NaN when it did not.
  double climb_time_s = std::nan("");
  /// Start of the first stall (s, stairCrossing's rule); NaN when it never stalled.
  double stuck_time_s = std::nan("");
  /// forward_velocity_m_per_s of a run that climbed; NaN (no climbing speed) otherwise.
  double climbing_speed_m_per_s = std::nan("");
};

/// paper 000 sec. 4.2's question, "did it get over the stair": the rule.
/// climbed: the tail tip (base x) passes the stair's far edge x_far before
/// the run ends. stuck: the robot stalls at t_s when its CoM x stays below
/// x_com(t_s) + stall_advance_m for stall_window_s seconds, where the
/// anchors t_s are the first sample and every sample at which the CoM x
/// first exceeds the last anchor's value by more than stall_advance_m.
struct StairRule {
  double x_far = 0.0;              ///< m, the stair's far edge (x0 + width)
  double stall_window_s = 10.0;    ///< s, five gait cycles of paper 000's pedal wave (omega = pi)
  double stall_advance_m = 0.01;   ///< m: 1 mm/s over the window, a twentieth of the paper's 2 cm/s
};
struct StairCrossing {
  bool climbed = false;
  double climb_time_s = std::nan("");  ///< NaN when not climbed
  double stuck_time_s = std::nan("");  ///< NaN when it never stalled
};
/// The rule above on samples t (s, rising), com_x and tail_x (m), of equal length.
StairCrossing stairCrossing(const std::vector<double>& t, const std::vector<double>& com_x,
                            const std::vector<double>& tail_x, const StairRule& rule);

/// The metrics as (name with SI unit, value) pairs, in summary.json's order:
/// the one list summary.json and a sweep's results.csv are written from. An
/// absent optional is NaN; gait_cycles is a count.
std::vector<std::pair<std::string, double>> metricValues(const Metrics& metrics);

/// What the metrics integrate at one instant.
struct LocomotionSample {
  Vec2 com = Vec2::Zero();  ///< centre of mass (m)
  double power_abs = 0.0;   ///< sum_i |u_i phi_i'| (W), paper 001 eq 27 integrand
  double power_net = 0.0;   ///< sum_i u_i phi_i' (W)
  double power_printed = 0.0;  ///< sum_i u_i omega_i, omega_i absolute rate of link i (W), paper 002 eq 14 as printed
  double tau_sq = 0.0;      ///< sum_i u_i^2 (N^2 m^2), paper 004 eq 13
  double slip = 0.0;        ///< mean over links of |v_normal| at the CoM (m/s)
};

/// The sample of a multibody chain at data's state (stage outputs of
/// forward(): qfrc_actuator holds the torques). Actuator power on the dof
/// each actuator drives (the rotor of a series elastic actuator, else the joint).
LocomotionSample locomotionSample(const Model& model, const Data& data);

/// A force element that actuates the joints (ForceElement::actuatesJoints)
/// and the offset of its states in data.act.
struct JointActuatorRef {
  const ForceElement* element = nullptr;
  int act_offset = 0;
};

/// The sample with the joint moments of actuator force elements (muscles)
/// counted beside qfrc_actuator: per joint, torque u_i = qfrc_actuator +
/// sum of actuatorTorque, power = qfrc_actuator v_actuatorDof +
/// actuatorTorque phi_i'. With no actuators it is locomotionSample(model,
/// data), bit for bit.
LocomotionSample locomotionSample(const Model& model, const Data& data, std::span<const JointActuatorRef> actuators);

/// The tail-to-head direction of the chain: from the tail end of link 1 to
/// the head tip (unit vector; x if they coincide). Needs forwardKinematics.
Vec2 tailToHead(const Model& model, const Data& data);

class MetricsAccumulator {
 public:
  /// s0: the sample at the start time t0; forward: unit direction; period:
  /// the gait's, for the whole-cycle power.
  MetricsAccumulator(const LocomotionSample& s0, double t0, const Vec2& forward, std::optional<double> period);
  /// The multibody form: s0 = locomotionSample(model, data0); forward empty =
  /// tailToHead at data0.
  MetricsAccumulator(const Model& model, const Data& data0, std::optional<Vec2> forward, std::optional<double> period);
  /// Call after every accepted step with the sample at its end time t.
  void update(double t, const LocomotionSample& s);
  void update(const Model& model, const Data& data) { update(data.time, locomotionSample(model, data)); }
  /// The metrics at time t with the sample there; weight m g (N) for the cost of transport.
  Metrics finish(double t, const LocomotionSample& s, double weight) const;
  Metrics finish(const Model& model, const Data& data) const {
    return finish(data.time, locomotionSample(model, data), model.totalMass() * model.g);
  }
  const Vec2& forwardDirection() const { return m_.forward_direction; }
  /// A self-intersection check at time t: whether the body crosses itself.
  void selfIntersection(double t, bool crossing);
  /// The end stops' energy at the end of the run (J), set by the caller.
  void setJointLimitEnergy(double energy) { m_.joint_limit_energy_J = energy; }

 private:
  Metrics m_;
  double t0_ = 0.0;      ///< start of the run (s)
  double t_prev_ = 0.0;
  LocomotionSample prev_{};
  double e_abs_ = 0.0, e_net_ = 0.0, e_printed_ = 0.0, tau_sq_int_ = 0.0, slip_int_ = 0.0;
  std::optional<double> period_;
  double cycle_energy_ = 0.0, cycle_time_ = 0.0;  ///< energy and time (since t0) at the last whole cycle
  double prev_cycle_energy_ = 0.0, prev_cycle_time_ = 0.0;  ///< the same at the whole cycle before it
  int cycles_ = 0;
  std::optional<bool> crossing_prev_;  ///< the last self-intersection check, none yet
  double t_cross_prev_ = 0.0, cross_time_ = 0.0;
  int cross_events_ = 0;
};

}  // namespace snakesim

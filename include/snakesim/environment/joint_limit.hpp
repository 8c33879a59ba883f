#pragma once
/// Joint limits as a stiff spring-damper end stop (robot.joint_limit): past
/// its range [lo, hi] a joint feels tau = -k (q - q_lim) - c q' (q_lim the
/// bound it passed; the damping only while it is past the stop, and the stop
/// only pushes back, never pulls). Acts on the joint angle of every joint
/// type (rigid, series elastic: the link joint, not the rotor; pneumatic
/// muscle: the muscles' +-joint_limit of paper 003 sec. 6.1 is this same
/// element, built from the actuator's keys when robot.joint_limit is not
/// given, see scenario/build.cpp). Paper 004's torque wave (eq 14) needs
/// limits to creep (its joints otherwise turn without bound); the papers
/// give no stop law, so this one is snakesim's.
///
/// Static deflection: a joint pressed past a bound by a steady torque tau
/// settles at q_lim + tau / k (k in N m/rad).
#include <string>
#include <vector>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

struct JointLimitParams {
  /// Range [lo_j, hi_j] of each joint (rad), one for all joints or one per
  /// joint; empty = no limits.
  std::vector<Range> limit;
  double stiffness = 100.0;  ///< k of the stop (N m/rad)
  double damping = 1.0;      ///< c of the stop (N m s/rad)
};

/// Keys robot.joint_limit ("none", a number x for [-x, x], a pair [lo, hi]
/// for all joints or one pair per joint),
/// robot.joint_limit_stiffness, robot.joint_limit_damping.
void describe(Archive& a, JointLimitParams& p, int joints);

/// The end-stop torque at angle q (rad) and rate q_dot (rad/s) for the range
/// [lo, hi]: zero inside, -k (q - hi) - c q_dot above hi, -k (q - lo) - c q_dot
/// below lo (clamped so that it never pulls the joint further out). N m.
double jointLimitTorque(double q, double q_dot, double lo, double hi, double stiffness, double damping);

/// The end stops of all joints as a ForceElement. One state: the energy the
/// stops have taken from the chain, integral of -sum tau_j q_j' (J; the
/// spring's share comes back when the joint leaves the stop, the damper's
/// does not); output columns joint_limit_energy_J and joint_limit_engaged
/// (joints past a stop); endStopEnergy() gives it to summary.json's metrics.
class JointLimit final : public ForceElement {
 public:
  explicit JointLimit(JointLimitParams p) : p_(std::move(p)) {}
  std::string name() const override { return "joint_limit"; }
  int numStates(const Model&) const override { return 1; }
  void apply(const Model& model, Data& data, int act_offset) const override;
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;
  double endStopEnergy(const Model& model, const Data& data, int act_offset) const override;
  /// The range of joint j (rad).
  const Range& limit(int joint) const { return p_.limit.size() == 1 ? p_.limit[0] : p_.limit[joint]; }
  const JointLimitParams& params() const { return p_; }

 private:
  JointLimitParams p_;
};

}  // namespace snakesim

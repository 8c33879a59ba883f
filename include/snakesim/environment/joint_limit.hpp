#pragma once
/// Joint limits as a stiff spring-damper end stop (robot.joint_limit): beyond
/// its limit a joint feels tau = -k (q - q_lim) - c q' (the damping only while
/// it is past the stop, and the stop only pushes back, never pulls). Acts on
/// the joint angle of every joint type (rigid, series elastic, muscle: the
/// joint dof, not a rotor). Paper 004's torque wave (eq 14) needs limits to
/// creep (its joints otherwise turn without bound); the papers give no stop
/// law, so this one is snakesim's.
#include <string>
#include <vector>

#include "snakesim/environment/force_element.hpp"

namespace snakesim {

class Archive;

struct JointLimitParams {
  /// Symmetric limit |q_j| <= limit_j (rad), one for all joints or one per
  /// joint; empty = no limits.
  std::vector<double> limit;
  double stiffness = 100.0;  ///< k of the stop (N m/rad)
  double damping = 1.0;      ///< c of the stop (N m s/rad)
};

/// Keys robot.joint_limit ("none", one number or one per joint),
/// robot.joint_limit_stiffness, robot.joint_limit_damping.
void describe(Archive& a, JointLimitParams& p, int joints);

/// The end-stop torque at angle q (rad) and rate q_dot (rad/s) for the limit
/// [-limit, limit]: zero inside, -k (q - limit) - c q_dot beyond (clamped so
/// that it never pulls the joint further out). N m.
double jointLimitTorque(double q, double q_dot, double limit, double stiffness, double damping);

/// The end stops of all joints as a ForceElement. One state: the energy the
/// stops have taken from the chain, integral of -sum tau_j q_j' (J); output
/// columns joint_limit_energy_J and joint_limit_engaged (joints past a stop).
class JointLimit final : public ForceElement {
 public:
  explicit JointLimit(JointLimitParams p) : p_(std::move(p)) {}
  std::string name() const override { return "joint_limit"; }
  int numStates(const Model&) const override { return 1; }
  void apply(const Model& model, Data& data, int act_offset) const override;
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;
  double limit(int joint) const { return p_.limit.size() == 1 ? p_.limit[0] : p_.limit[joint]; }

 private:
  JointLimitParams p_;
};

}  // namespace snakesim

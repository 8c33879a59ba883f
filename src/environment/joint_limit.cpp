#include "snakesim/environment/joint_limit.hpp"

#include <algorithm>
#include <cmath>

#include "snakesim/model/model.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

void describe(Archive& a, JointLimitParams& p, int joints) {
  a.ranges("joint_limit", p.limit, joints, "joint", "none",
           {"rad",
            "joint range lo <= q_j <= hi, enforced by a stiff spring-damper end stop on every joint type; none = no "
            "limit (pneumatic_muscle: none = the actuator's +-joint_limit)",
            ""});
  a.number("joint_limit_stiffness", p.stiffness, Bound::kPositive,
           {"N m/rad",
            "stiffness k of the end stop (a steady torque tau holds a joint tau / k past its bound); pneumatic_muscle: "
            "its stop_stiffness instead",
            ""});
  a.number("joint_limit_damping", p.damping, Bound::kNonNegative,
           {"N m s/rad", "damping c of the end stop (only past the stop); pneumatic_muscle: its stop_damping instead",
            ""});
}

double jointLimitTorque(double q, double q_dot, double lo, double hi, double stiffness, double damping) {
  // end stop (snakesim's, no paper): tau = -k (q - q_lim) - c q' past the bound, never pulling outward
  if (q > hi) return std::min(0.0, -stiffness * (q - hi) - damping * q_dot);
  if (q < lo) return std::max(0.0, -stiffness * (q - lo) - damping * q_dot);
  return 0.0;
}

void JointLimit::apply(const Model& model, Data& data, int act_offset) const {
  double power = 0.0;
  for (int j = 0; j < model.njoint(); ++j) {
    const int d = model.joint_dof[j];
    const Range& r = limit(j);
    const double tau = jointLimitTorque(data.q[d], data.v[d], r.lo, r.hi, p_.stiffness, p_.damping);
    data.qfrc_passive[d] += tau;
    power += tau * data.v[d];
  }
  // the energy the stops take: -integral of their power
  data.act_dot[act_offset] = -power;
}

void JointLimit::outputColumns(const Model&, std::vector<std::string>& names) const {
  names.push_back("joint_limit_energy_J");
  names.push_back("joint_limit_engaged");
}

void JointLimit::outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const {
  int engaged = 0;
  for (int j = 0; j < model.njoint(); ++j) {
    const double q = data.q[model.joint_dof[j]];
    engaged += q > limit(j).hi || q < limit(j).lo ? 1 : 0;
  }
  out.push_back(data.act[act_offset]);
  out.push_back(engaged);
}

double JointLimit::endStopEnergy(const Model&, const Data& data, int act_offset) const { return data.act[act_offset]; }

}  // namespace snakesim

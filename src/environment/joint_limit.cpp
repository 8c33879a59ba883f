#include "snakesim/environment/joint_limit.hpp"

#include <algorithm>
#include <cmath>

#include "snakesim/model/model.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

void describe(Archive& a, JointLimitParams& p, int joints) {
  a.perItem("joint_limit", p.limit, joints, "joint", "none", Bound::kPositive,
            {"rad", "symmetric joint limit |q_j| <= limit, enforced by a stiff spring-damper end stop; none = no limit",
             ""});
  a.number("joint_limit_stiffness", p.stiffness, Bound::kPositive, {"N m/rad", "stiffness k of the end stop", ""});
  a.number("joint_limit_damping", p.damping, Bound::kNonNegative,
           {"N m s/rad", "damping c of the end stop (only past the stop)", ""});
}

double jointLimitTorque(double q, double q_dot, double limit, double stiffness, double damping) {
  // end stop: tau = -k (q - q_lim) - c q' past the limit, never pulling outward
  if (q > limit) return std::min(0.0, -stiffness * (q - limit) - damping * q_dot);
  if (q < -limit) return std::max(0.0, -stiffness * (q + limit) - damping * q_dot);
  return 0.0;
}

void JointLimit::apply(const Model& model, Data& data, int act_offset) const {
  double power = 0.0;
  for (int j = 0; j < model.njoint(); ++j) {
    const int d = model.joint_dof[j];
    const double tau = jointLimitTorque(data.q[d], data.v[d], limit(j), p_.stiffness, p_.damping);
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
  for (int j = 0; j < model.njoint(); ++j) engaged += std::abs(data.q[model.joint_dof[j]]) > limit(j) ? 1 : 0;
  out.push_back(data.act[act_offset]);
  out.push_back(engaged);
}

}  // namespace snakesim

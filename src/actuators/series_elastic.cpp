#include "snakesim/actuators/series_elastic.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

void addSeriesElasticActuators(Model& model, const SeriesElasticParams& p) {
  if (!(p.gear > 0.0)) throw std::invalid_argument(fmt::format("series elastic: gear ratio must be > 0, got {}", p.gear));
  if (p.rotor_mass < 0.0 || p.rotor_inertia < 0.0)
    throw std::invalid_argument("series elastic: rotor mass and inertia must be >= 0");
  if (p.stiffness <= 0.0) throw std::invalid_argument(fmt::format("series elastic: stiffness must be > 0, got {}", p.stiffness));
  if (p.damping < 0.0) throw std::invalid_argument(fmt::format("series elastic: damping must be >= 0, got {}", p.damping));
  for (int j = 0; j < model.njoint(); ++j)
    if (model.rotor_dof[j] >= 0) throw std::invalid_argument(fmt::format("series elastic: joint {} already has a rotor", j));
  // paper 000 eqs 11-17: rotor j at joint j, carried by link j, spinning at n beta_j'
  for (int j = 0; j < model.njoint(); ++j) addRotor(model, j, p.rotor_mass, p.rotor_inertia, p.gear);
}

double springTorque(const Model& model, const Data& data, int joint, double K) {
  const int r = model.rotor_dof[joint];
  const int d = model.joint_dof[joint];
  // paper 000 eq 23: Q^e = K (alpha - beta)_paper = K (beta - phi)_ours
  return K * (data.q[r] - data.q[d]);
}

namespace {
double perJoint(const std::vector<double>& v, int j) { return v.size() == 1 ? v[0] : v[j]; }
}  // namespace

SeriesElasticSpring::SeriesElasticSpring(std::vector<double> stiffness, std::vector<double> damping)
    : K_(std::move(stiffness)), c_(std::move(damping)) {
  if (K_.empty()) throw std::invalid_argument("series elastic spring: no stiffness given");
  if (c_.empty()) c_ = {0.0};
  for (double k : K_)
    if (!(k > 0.0)) throw std::invalid_argument(fmt::format("series elastic spring: stiffness must be > 0, got {}", k));
  for (double c : c_)
    if (c < 0.0) throw std::invalid_argument(fmt::format("series elastic spring: damping must be >= 0, got {}", c));
}

double SeriesElasticSpring::stiffness(int joint) const { return perJoint(K_, joint); }
double SeriesElasticSpring::damping(int joint) const { return perJoint(c_, joint); }

double SeriesElasticSpring::torque(const Model& model, const Data& data, int joint) const {
  return springTorque(model, data, joint, stiffness(joint));
}

void SeriesElasticSpring::apply(const Model& model, Data& data, int /*act_offset*/) const {
  for (int j = 0; j < model.njoint(); ++j) {
    const int r = model.rotor_dof[j];
    if (r < 0) continue;
    const int d = model.joint_dof[j];
    // paper 000 eq 22: V_1 = (beta - alpha)^T K (beta - alpha) / 2; -dV/dphi on the joint, -dV/dbeta on the rotor
    const double tau = stiffness(j) * (data.q[r] - data.q[d]) + damping(j) * (data.v[r] - data.v[d]);
    data.qfrc_passive[d] += tau;
    data.qfrc_passive[r] -= tau;
  }
}

void SeriesElasticSpring::outputColumns(const Model& model, std::vector<std::string>& names) const {
  for (int j = 1; j <= model.njoint(); ++j) names.push_back(fmt::format("spring_tau_{}_Nm", j));
  for (int j = 1; j <= model.njoint(); ++j) names.push_back(fmt::format("beta_{}_rad", j));
}

void SeriesElasticSpring::outputValues(const Model& model, const Data& data, int /*act_offset*/,
                                       std::vector<double>& out) const {
  for (int j = 0; j < model.njoint(); ++j) out.push_back(model.rotor_dof[j] >= 0 ? torque(model, data, j) : 0.0);
  for (int j = 0; j < model.njoint(); ++j) out.push_back(model.rotor_dof[j] >= 0 ? data.q[model.rotor_dof[j]] : 0.0);
}

double SeriesElasticSpring::potentialEnergy(const Model& model, const Data& data) const {
  double V = 0.0;
  for (int j = 0; j < model.njoint(); ++j) {
    if (model.rotor_dof[j] < 0) continue;
    const double dq = data.q[model.rotor_dof[j]] - data.q[model.joint_dof[j]];
    V += 0.5 * stiffness(j) * dq * dq;
  }
  return V;
}

void describe(Archive& a, SeriesElasticParams& p) {
  a.number("rotor_mass", p.rotor_mass, Bound::kNonNegative, {"kg", "rotor mass at the joint (paper 000: 0.02)", "paper 000 eq 17"});
  a.number("rotor_inertia", p.rotor_inertia, Bound::kNonNegative,
           {"kg m^2", "rotor inertia about its axis (paper 000 leaves it out; see experiments/)", "paper 000 eq 17"});
  a.number("gear", p.gear, Bound::kPositive, {"", "gear ratio n (paper 000: 255)", "paper 000 eq 17"});
  a.number("stiffness", p.stiffness, Bound::kPositive,
           {"N m/rad", "spring stiffness K (paper 000 leaves it out; see experiments/)", "paper 000 eq 21"});
  a.number("damping", p.damping, Bound::kNonNegative, {"N m s/rad", "spring damping (paper 000: none)", ""});
}

}  // namespace snakesim

// Adaptive pedal-wave control (paper 000 eqs 33-35).
#include <stdexcept>

#include <fmt/format.h>

#include "builtin.hpp"
#include "snakesim/control/adaptive_gait.hpp"

namespace snakesim {

void describe(Archive& a, AdaptivePedalControl& c) {
  describe(a, c.motor);
  AdaptiveGaitParams& p = c.adaptive;
  a.number("M_d", p.M_d, Bound::kPositive, {"N m s^2/rad", "desired inertia of the admittance", "paper 000 eq 35"});
  a.number("D_d", p.D_d, Bound::kNonNegative, {"N m s/rad", "desired damping", "paper 000 eq 35"});
  a.number("K_d", p.K_d, Bound::kNonNegative, {"N m/rad", "desired stiffness", "paper 000 eq 35"});
  a.number("k_c", p.k_c, Bound::kAny, {"", "gain on the measured spring torque (paper 000's best: 10.1)", "paper 000 eq 35"});
  a.perItem("Pi_n", p.Pi_n, a.links() - 1, "joint", "gait", Bound::kAny,
            {"rad", "nominal spatial frequencies; gait = the pedal wave's eta", "paper 000 eq 35"});
}

AdaptivePedalController::AdaptivePedalController(const AdaptivePedalControl& params, const ControlSetup& setup)
    : p_(params), njoint_(setup.model.njoint()) {
  for (int j = 0; j < njoint_; ++j)
    if (setup.model.rotor_dof[j] < 0)
      throw std::invalid_argument("motor-side control (paper 000 eq 33) needs a series elastic actuator on every joint");
  if (!setup.gait_spec.is<PedalWaveGait>())
    throw std::invalid_argument("the adaptive pedal controller (paper 000 eq 35) needs a pedal_wave gait");
  gait_ = setup.gait_spec.get<PedalWaveGait>();
  // the torque sensor of paper 000's controller: the springs of the SEAs
  spring_ = setup.sensor("spring_torque");
  if (!spring_) throw std::invalid_argument("the adaptive pedal controller needs series elastic springs (its torque sensor)");
  const auto& a = p_.adaptive;
  if (!(a.M_d > 0.0) || a.D_d < 0.0 || a.K_d < 0.0)
    throw std::invalid_argument("adaptive pedal controller: M_d must be > 0, D_d and K_d >= 0");
  if (!a.Pi_n.empty() && a.Pi_n.size() != 1 && static_cast<int>(a.Pi_n.size()) != njoint_)
    throw std::invalid_argument("adaptive pedal controller: Pi_n needs 1 or N-1 values");
}

double AdaptivePedalController::nominalSpatialFrequency(int j) const {
  const auto& pn = p_.adaptive.Pi_n;
  if (pn.size() == 1) return pn[0];
  if (!pn.empty()) return pn[j];
  return gait_.etaOf(j);
}

void AdaptivePedalController::initialState(const Model&, double, double* act) const {
  // paper 000 eq 35 starts on the nominal gait: Pi = Pi_n, Pi' = 0
  for (int j = 0; j < njoint_; ++j) {
    act[j] = nominalSpatialFrequency(j);
    act[njoint_ + j] = 0.0;
  }
}

bool AdaptivePedalController::apply(const Model& m, Data& data, int o) const {
  const int nj = njoint_;
  // paper 000 eq 35: Pi'' from the admittance driven by the spring torques Q_e
  for (int j = 0; j < nj; ++j) {
    const double Pi = data.act[o + j], Pi_dot = data.act[o + nj + j];
    const double Q_e = spring_.read(m, data, j);
    data.act_dot[o + j] = Pi_dot;
    data.act_dot[o + nj + j] = admittanceAcceleration(Pi, Pi_dot, nominalSpatialFrequency(j), Q_e, p_.adaptive);
  }
  // paper 000 eq 34 with the current Pi (and its rates): the controller's own reference
  pedalWaveReference(gait_, nj, data.time, data.act.data() + o, data.act.data() + o + nj, data.act_dot.data() + o + nj,
                     data.ref_ctl);
  // paper 000 eq 33 on the motor output coordinate beta_j, that reference as feedforward
  for (int j = 0; j < nj; ++j) {
    const int r = m.rotor_dof[j];
    data.qfrc_actuator[r] = limited(motorPdTorque(data.ref_ctl.phi[j], data.ref_ctl.phi_dot[j], data.q[r], data.v[r],
                                                  p_.motor.kp, p_.motor.kd),
                                    p_.motor.tau_limit);
  }
  return false;
}

void AdaptivePedalController::outputColumns(const Model& /*model*/, std::vector<std::string>& names) const {
  for (int j = 1; j <= njoint_; ++j) names.push_back(fmt::format("Pi_{}_rad", j));
  for (int j = 1; j <= njoint_; ++j) names.push_back(fmt::format("Pi_dev_{}_rad", j));
}

void AdaptivePedalController::outputValues(const Model& /*model*/, const Data& data, int o,
                                           std::vector<double>& out) const {
  // paper 000 eq 35's state Pi, then its deviation from the nominal Pi_n
  for (int j = 0; j < njoint_; ++j) out.push_back(data.act[o + j]);
  for (int j = 0; j < njoint_; ++j) out.push_back(data.act[o + j] - nominalSpatialFrequency(j));
}

ControllerEntry adaptivePedalEntry() {
  return makeControllerEntry<AdaptivePedalControl, AdaptivePedalController>(
      "paper 000 eqs 33-35: motor PD on a pedal wave adapted by the measured spring torques",
      [](const ControlUse& u) -> std::string {
        std::string why = drivesSeriesElastic(AdaptivePedalControl::kTag, u);
        if (!why.empty()) return why;
        if (u.gait_tag != PedalWaveGait::kTag)
          return "controller 'adaptive_pedal' adapts a pedal_wave gait (paper 000 eq 35): set gait.type: pedal_wave";
        return "";
      });
}

}  // namespace snakesim

// Torque PD on the joint error.
#include "builtin.hpp"
#include "snakesim/control/joint_control.hpp"

namespace snakesim {

void describe(Archive& a, PdTorqueControl& c) {
  describeGains(a, c.kp, c.kd, c.tau_limit, "N m/rad", "N m s/rad", "tau = kp (phi* - phi) + kd (phi*' - phi')");
}

namespace {

class PdTorque final : public Controller {
 public:
  PdTorque(const PdTorqueControl& p, const ControlSetup&) : p_(p) {}
  std::string type() const override { return PdTorqueControl::kTag; }
  bool apply(const Model& m, Data& data, int) const override {
    for (int j = 0; j < m.njoint(); ++j) {
      const int d = m.joint_dof[j];
      data.qfrc_actuator[d] =
          limited(pdTorque(data.ref.phi[j], data.ref.phi_dot[j], data.q[d], data.v[d], p_.kp, p_.kd), p_.tau_limit);
    }
    return false;
  }

 private:
  PdTorqueControl p_;
};

}  // namespace

ControllerEntry pdTorqueEntry() {
  return makeControllerEntry<PdTorqueControl, PdTorque>(
      "torque PD on the joint error", [](const ControlUse& u) { return tracksJointAngles(PdTorqueControl::kTag, u); });
}

}  // namespace snakesim

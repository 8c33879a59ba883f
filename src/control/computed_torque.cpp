// Computed torque: paper 001 eqs 20-21 and 23 through hybrid dynamics.
#include <algorithm>
#include <cmath>

#include "builtin.hpp"
#include "snakesim/control/joint_control.hpp"
#include "snakesim/dynamics/aba.hpp"

namespace snakesim {

void describe(Archive& a, ComputedTorqueControl& c) {
  describeGains(a, c.kp, c.kd, c.tau_limit, "1/s^2", "1/s", "paper 001 eq 23 (paper 001: 20, 5)");
}

namespace {

class ComputedTorque final : public Controller {
 public:
  ComputedTorque(const ComputedTorqueControl& p, const ControlSetup&) : p_(p) {}
  std::string type() const override { return ComputedTorqueControl::kTag; }
  // the joints' accelerations are prescribed; the base is free
  void configure(const Model& m, Data& data) const override {
    for (int dof : m.joint_dof) data.prescribed[dof] = 1;
  }
  bool apply(const Model& m, Data& data, int) const override {
    // paper 001 eqs 20-21, 23: joints obey phi'' = u_bar, base free
    const int nj = m.njoint();
    for (int j = 0; j < nj; ++j) {
      const int d = m.joint_dof[j];
      data.qacc_cmd[d] = pdAccelerationCommand(data.ref.phi[j], data.ref.phi_dot[j], data.ref.phi_ddot[j], data.q[d],
                                               data.v[d], p_.kp, p_.kd);
    }
    abaHybrid(m, data, data.qacc_cmd, data.tau_hybrid);
    bool clamped = false;
    for (int j = 0; j < nj; ++j) {
      const int d = m.joint_dof[j];
      const double tau = limited(data.tau_hybrid[d], p_.tau_limit);
      clamped = clamped || tau != data.tau_hybrid[d];
      data.qfrc_actuator[d] = tau;
    }
    // a saturated joint cannot impose its acceleration: the System solves with the torques
    return !clamped;
  }

 private:
  ComputedTorqueControl p_;
};

}  // namespace

ControllerEntry computedTorqueEntry() {
  return makeControllerEntry<ComputedTorqueControl, ComputedTorque>(
      "paper 001 eq 23 as a joint acceleration command realised by feedback linearisation (hybrid dynamics)",
      [](const ControlUse& u) { return tracksJointAngles(ComputedTorqueControl::kTag, u); });
}

}  // namespace snakesim

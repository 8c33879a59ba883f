// Motor-side PD of series elastic actuators (paper 000 eq 33).
#include "builtin.hpp"
#include "snakesim/control/joint_control.hpp"

namespace snakesim {

void describe(Archive& a, MotorPdControl& c) {
  describeGains(a, c.kp, c.kd, c.tau_limit, "N m/rad", "N m s/rad", "paper 000 eq 33 (paper 000: 30, 15)");
}

namespace {

class MotorPd final : public Controller {
 public:
  MotorPd(const MotorPdControl& p, const ControlSetup& s) : p_(p) {
    for (int j = 0; j < s.model.njoint(); ++j)
      if (s.model.rotor_dof[j] < 0)
        throw std::invalid_argument("motor-side control (paper 000 eq 33) needs a series elastic actuator on every joint");
  }
  std::string type() const override { return MotorPdControl::kTag; }
  bool apply(const Model& m, Data& data, int) const override {
    // paper 000 eq 33 on the motor output coordinate beta_j, reference as feedforward
    for (int j = 0; j < m.njoint(); ++j) {
      const int r = m.rotor_dof[j];
      data.qfrc_actuator[r] =
          limited(motorPdTorque(data.ref.phi[j], data.ref.phi_dot[j], data.q[r], data.v[r], p_.kp, p_.kd), p_.tau_limit);
    }
    return false;
  }

 private:
  MotorPdControl p_;
};

}  // namespace

ControllerEntry motorPdEntry() {
  return makeControllerEntry<MotorPdControl, MotorPd>(
      "paper 000 eq 33: PD on the motor output of series elastic actuators", [](const ControlUse& u) {
        std::string why = drivesSeriesElastic(MotorPdControl::kTag, u);
        return why.empty() ? tracksJointAngles(MotorPdControl::kTag, u) : why;
      });
}

}  // namespace snakesim

// Open-loop joint torques from a torque gait (paper 004 eq 14).
#include <fmt/format.h>

#include "builtin.hpp"
#include "snakesim/control/joint_control.hpp"

namespace snakesim {

void describe(Archive& a, OpenLoopControl& c) {
  a.number("tau_limit", c.tau_limit, Bound::kNonNegative, {"N m", "symmetric torque limit; 0 = none", ""});
}

namespace {

class OpenLoop final : public Controller {
 public:
  OpenLoop(const OpenLoopControl& p, const ControlSetup&) : p_(p) {}
  std::string type() const override { return OpenLoopControl::kTag; }
  bool apply(const Model& m, Data& data, int) const override {
    // paper 004 eq 14, on the dof each actuator drives (a series elastic actuator's rotor, else the joint)
    for (int j = 0; j < m.njoint(); ++j) data.qfrc_actuator[m.actuatorDof(j)] = limited(data.ref.tau[j], p_.tau_limit);
    return false;
  }

 private:
  OpenLoopControl p_;
};

}  // namespace

ControllerEntry openLoopEntry() {
  return makeControllerEntry<OpenLoopControl, OpenLoop>(
      "the gait's open-loop torques (paper 004 eq 14)", [](const ControlUse& u) -> std::string {
        if (u.gait_output == GaitOutput::kAngles)
          return fmt::format("open_loop applies a torque gait, but gait '{}' gives joint angles: use computed_torque "
                             "or pd_torque",
                             u.gait_tag);
        return "";
      });
}

}  // namespace snakesim

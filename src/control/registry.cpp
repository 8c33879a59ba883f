// The controllers scenario files can name (controller.type). Adding a
// controller: one file (its parameter struct, describe() and Controller
// class, as pd_torque.cpp) and one line here.
#include <fmt/format.h>

#include "builtin.hpp"
#include "snakesim/control/joint_control.hpp"

namespace snakesim {

Registry<ControllerEntry>& controllerRegistry() {
  static Registry<ControllerEntry> registry = [] {
    Registry<ControllerEntry> r("controller type");
    r.add(computedTorqueEntry());
    r.add(pdTorqueEntry());
    r.add(openLoopEntry());
    r.add(motorPdEntry());
    r.add(adaptivePedalEntry());
    return r;
  }();
  return registry;
}

std::string defaultControllerFor(GaitOutput gait_output) {
  return gait_output == GaitOutput::kTorques ? OpenLoopControl::kTag : ComputedTorqueControl::kTag;
}

std::string tracksJointAngles(const std::string& tag, const ControlUse& use) {
  if (use.gait_output == GaitOutput::kTorques)
    return fmt::format("gait '{}' gives open-loop torques, but controller '{}' tracks joint angles: use open_loop",
                       use.gait_tag, tag);
  return "";
}

std::string drivesSeriesElastic(const std::string& tag, const ControlUse& use) {
  if (!use.series_elastic)
    return fmt::format("controller '{}' drives series elastic actuators (paper 000 eq 33): set robot.actuators.type: "
                       "series_elastic",
                       tag);
  return "";
}

void describeGains(Archive& a, double& kp, double& kd, double& tau_limit, const char* kp_unit, const char* kd_unit,
                   const char* source) {
  a.number("kp", kp, Bound::kNonNegative, {kp_unit, "proportional gain", source});
  a.number("kd", kd, Bound::kNonNegative, {kd_unit, "derivative gain", source});
  a.number("tau_limit", tau_limit, Bound::kNonNegative, {"N m", "symmetric torque limit; 0 = none", ""});
}

}  // namespace snakesim

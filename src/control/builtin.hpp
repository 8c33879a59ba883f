#pragma once
// The built-in controllers' registry entries (private to src/control/): each
// is defined in its controller's own file and added in registry.cpp.
#include "snakesim/control/controller.hpp"

namespace snakesim {

ControllerEntry computedTorqueEntry();
ControllerEntry pdTorqueEntry();
ControllerEntry openLoopEntry();
ControllerEntry motorPdEntry();
ControllerEntry adaptivePedalEntry();

// The rules the built-in controllers share.
std::string tracksJointAngles(const std::string& tag, const ControlUse& use);
std::string drivesSeriesElastic(const std::string& tag, const ControlUse& use);
// Applies the symmetric limit (0 = none).
inline double limited(double tau, double limit) {
  return limit > 0.0 ? (tau > limit ? limit : (tau < -limit ? -limit : tau)) : tau;
}
// The gain and limit keys the joint controllers share.
void describeGains(Archive& a, double& kp, double& kd, double& tau_limit, const char* kp_unit, const char* kd_unit,
                   const char* source);

}  // namespace snakesim

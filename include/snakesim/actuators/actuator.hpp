#pragma once
/// Actuators of the joints (robot.actuators.type): rigid joints driven by
/// the controller's torques directly, or an actuator model that adds bodies
/// to the model (rotors) and force elements (springs, muscles). Registered
/// by tag in actuatorRegistry() (src/actuators/registry.cpp, one line each).
#include <any>
#include <functional>
#include <memory>
#include <vector>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/schema/registry.hpp"

namespace snakesim {

/// Ideal torque at every joint (no actuator dynamics).
struct RigidJoints {
  static constexpr const char* kTag = "rigid";
};
void describe(Archive& a, RigidJoints& p);

struct ActuatorEntry : RegistryEntryBase {
  /// True when it puts a rotor on every joint (motor-side controllers need it).
  bool rotors = false;
  /// Adds its bodies to the model and its force elements. Throws
  /// std::invalid_argument on parameters the model cannot take.
  std::function<void(const std::any& params, Model& model, std::vector<std::unique_ptr<ForceElement>>& elements)>
      install;
};

/// The actuator models by tag (filled on first use with the built-in ones).
Registry<ActuatorEntry>& actuatorRegistry();

}  // namespace snakesim

// From a read scenario to the System that runs it.
#include <stdexcept>

#include "snakesim/scenario/scenario.hpp"

namespace snakesim {

std::unique_ptr<System> buildSystem(const Scenario& sc) {
  Model model = buildSnake(sc.robot);
  std::vector<std::unique_ptr<ForceElement>> elements, actuator_elements;
  // the actuators' bodies (rotors) first: the model is compiled with them
  actuatorRegistry().at(sc.actuators.tag).install(sc.actuators.params, model, actuator_elements);
  // ground friction acts on a horizontal plane (validate() rejects it on a vertical one)
  if (sc.groundFriction() && sc.robot.plane != Plane::kHorizontal)
    throw InputError(sc.file, 0, "environment.ground.model",
                     "ground friction acts on a horizontal plane only (a vertical plane needs terrain contact)");
  if (auto g = groundRegistry().at(sc.ground.tag).build(sc.ground.params)) elements.push_back(std::move(g));
  if (sc.terrain.enabled)
    elements.push_back(std::make_unique<TerrainContact>(Terrain(terrainPolygons(sc.terrain)), sc.terrain.contact));
  for (auto& e : actuator_elements) elements.push_back(std::move(e));
  if (!sc.joint_limit.limit.empty()) elements.push_back(std::make_unique<JointLimit>(sc.joint_limit));
  if (sc.water.enabled && !sc.water.control_oriented) elements.push_back(std::make_unique<Hydrodynamics>(sc.water.hydro));
  ComponentSpec controller = sc.controller;
  controller.tag = controllerTag(sc);
  return std::make_unique<System>(std::move(model), std::move(elements), sc.gait, controller);
}

Data initialData(const Scenario& scenario, const System& system) {
  Data data = system.makeData();
  system.setInitialState(data, 0.0, scenario.initial.base_pose, scenario.initial.joints_on_reference,
                         scenario.initial.base_from_momentum);
  return data;
}

}  // namespace snakesim

// From a read scenario to the System that runs it.
#include <stdexcept>

#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/scenario/scenario.hpp"

namespace snakesim {

std::unique_ptr<System> buildSystem(const Scenario& sc) {
  Model model = buildSnake(sc.robot);
  std::vector<std::unique_ptr<ForceElement>> elements, actuator_elements;
  // one end-stop mechanism for every joint type (environment/joint_limit.hpp):
  // pneumatic muscles leave theirs (paper 003 sec. 6.1, +-joint_limit) to the
  // robot's JointLimit, built from the actuator's keys unless robot.joint_limit is given
  ComponentSpec actuators = sc.actuators;
  JointLimitParams limits = sc.joint_limit;
  // (the range robot.joint_limit when given, else +-joint_limit; stiffness and damping the actuator's
  // stop_stiffness and stop_damping: the resolved tree, run again, holds both sets of keys)
  if (auto* mp = std::any_cast<PneumaticMuscleParams>(&actuators.params)) {
    mp->end_stops = false;
    if (limits.limit.empty()) limits.limit = {Range{-mp->joint_limit, mp->joint_limit}};
    limits.stiffness = mp->stop_stiffness;
    limits.damping = mp->stop_damping;
  }
  // the actuators' bodies (rotors) first: the model is compiled with them
  actuatorRegistry().at(actuators.tag).install(actuators.params, model, actuator_elements);
  // ground friction acts on a horizontal plane (validate() rejects it on a vertical one)
  if (sc.groundFriction() && sc.robot.plane != Plane::kHorizontal)
    throw InputError(sc.file, 0, "environment.ground.model",
                     "ground friction acts on a horizontal plane only (a vertical plane needs terrain contact)");
  if (auto g = groundRegistry().at(sc.ground.tag).build(sc.ground.params)) elements.push_back(std::move(g));
  if (sc.terrain.enabled)
    elements.push_back(std::make_unique<TerrainContact>(Terrain(terrainPolygons(sc.terrain)), sc.terrain.contact));
  for (auto& e : actuator_elements) elements.push_back(std::move(e));
  if (!limits.limit.empty()) elements.push_back(std::make_unique<JointLimit>(limits));
  if (sc.water.enabled && !sc.water.control_oriented) elements.push_back(std::make_unique<Hydrodynamics>(sc.water.hydro));
  ComponentSpec controller = sc.controller;
  controller.tag = controllerTag(sc);
  return std::make_unique<System>(std::move(model), std::move(elements), sc.gait, controller);
}

Data initialData(const Scenario& scenario, const System& system) {
  Data data = system.makeData();
  system.setInitialState(data, 0.0, scenario.initial.base_pose, scenario.initial.joints_on_reference,
                         scenario.initial.base_from_momentum);
  checkInitialState(scenario, system, data);
  return data;
}

}  // namespace snakesim

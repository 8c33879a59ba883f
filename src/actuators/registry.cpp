// The actuator models scenario files can name (robot.actuators.type).
// Adding one: a file with its parameter struct, describe() and force
// element, and one entry here.
#include "snakesim/actuators/actuator.hpp"
#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/actuators/series_elastic.hpp"

namespace snakesim {

void describe(Archive&, RigidJoints&) {}

Registry<ActuatorEntry>& actuatorRegistry() {
  static Registry<ActuatorEntry> registry = [] {
    Registry<ActuatorEntry> r("actuators type");
    ActuatorEntry rigid;
    rigid.tag = RigidJoints::kTag;
    rigid.meaning = "ideal joint torques";
    describeWith<RigidJoints>(rigid);
    rigid.install = [](const std::any&, Model&, std::vector<std::unique_ptr<ForceElement>>&) {};
    r.add(std::move(rigid));
    ActuatorEntry sea;
    sea.tag = SeriesElasticParams::kTag;
    sea.meaning = "series elastic actuators: rotor, gear and spring per joint (paper 000 eqs 11-23)";
    sea.rotors = true;
    describeWith<SeriesElasticParams>(sea);
    sea.install = [](const std::any& p, Model& model, std::vector<std::unique_ptr<ForceElement>>& elements) {
      const auto& s = std::any_cast<const SeriesElasticParams&>(p);
      addSeriesElasticActuators(model, s);
      elements.push_back(
          std::make_unique<SeriesElasticSpring>(std::vector<double>{s.stiffness}, std::vector<double>{s.damping}));
    };
    r.add(std::move(sea));
    ActuatorEntry pam;
    pam.tag = PneumaticMuscleParams::kTag;
    pam.meaning = "antagonistic pneumatic muscle pairs on valves, point forces on the links (paper 003 eqs 1-6, 22-25, 34-37)";
    describeWith<PneumaticMuscleParams>(pam);
    pam.install = [](const std::any& p, Model& model, std::vector<std::unique_ptr<ForceElement>>& elements) {
      elements.push_back(
          std::make_unique<PneumaticMuscles>(std::any_cast<const PneumaticMuscleParams&>(p), model.njoint()));
    };
    r.add(std::move(pam));
    return r;
  }();
  return registry;
}

}  // namespace snakesim

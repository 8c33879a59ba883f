#pragma once
/// Scenario files (YAML): robot, environment, gait, controller, integrator,
/// duration and outputs. Every error names the file, line and key. The keys,
/// their units and defaults are listed in docs/scenario_format.md.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/io/scenario_terrain.hpp"
#include "snakesim/io/scenario_water.hpp"
#include "snakesim/model/model.hpp"
#include "snakesim/sim/simulate.hpp"
#include "snakesim/sim/system.hpp"

namespace snakesim {

/// Bad input. what() is "FILE:LINE: KEY: what is wrong" (LINE 1-based). When
/// the problem has no line (a missing file, a --set or --grid value) line() is
/// 0 and the message is "FILE: KEY: what is wrong"; with no key (a YAML
/// syntax error) it is "FILE:LINE: what is wrong". FILE is "--set" or
/// "--grid" for a command-line value.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  /// The part after "FILE:LINE: KEY: ".
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_, problem_;
  int line_;
};

/// Ground friction as named in a scenario: none, viscous (paper 002 eq 16),
/// coulomb (paper 002 eq 15) or coulomb_static (paper 004 eq 4). Isotropic is
/// the equal-coefficient case of any of them.
struct GroundSpec {
  bool enabled = true;
  GroundFrictionLaw law = CoulombFriction{};
};

struct InitialSpec {
  Vec3 base_pose = Vec3::Zero();   ///< x, y (m), heading of the tail link (rad)
  bool joints_on_reference = true; ///< start on the gait reference (else straight)
  bool base_from_momentum = true;  ///< base velocity making total momentum zero
};

struct Scenario {
  std::string name;
  std::string file;          ///< path it was read from ("" if from a string)
  std::string description;
  SnakeParams robot;
  GroundSpec ground;
  TerrainSpec terrain;       ///< environment.terrain (io/scenario_terrain.hpp)
  ActuatorSpec actuators;    ///< robot.actuators (io/scenario_terrain.hpp)
  WaterSpec water;           ///< model and environment.water (io/scenario_water.hpp)
  Gait gait;
  JointController controller;
  IntegratorParams integrator;
  InitialSpec initial;
  RunOptions run;            ///< forward, when set, is a unit vector
  /// The scenario after defaults and --set overrides: every key with its
  /// value, numbers as shortest round-trip text. Loading it again gives the
  /// same scenario.
  YAML::Node resolved;
};

/// A "--set key.path=value" override. value is parsed as YAML (so numbers,
/// lists [..] and strings all work).
struct Override {
  std::string key;
  std::string value;
  /// Where it came from, for messages: "--set", or "--grid" for sweep values.
  std::string source = "--set";
};
/// Parses "a.b.c=value"; throws InputError(file `source`) when malformed.
Override parseOverride(const std::string& text, const std::string& source = "--set");

/// Reads, applies overrides, validates (unknown keys, types, non-physical
/// values) and returns the scenario. Throws InputError. Nothing is run.
Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides = {});
/// The same from YAML text (`file` is used in messages).
Scenario parseScenario(const std::string& yaml_text, const std::string& file,
                       const std::vector<Override>& overrides = {});

/// Builds the System (model, force elements, gait, controller): buildSnake,
/// then a GroundFriction element unless ground.model is none.
std::unique_ptr<System> buildSystem(const Scenario& scenario);

/// Makes a Data for `system` and puts it in the scenario's initial state
/// (initial.pose, initial.joints, initial.base_velocity) at t = 0.
Data initialData(const Scenario& scenario, const System& system);

/// Resolved scenario as YAML text (for summary.json and reports).
std::string resolvedYaml(const Scenario& scenario);

/// One line for people: "NAME (16 links, horizontal, coulomb ground,
/// serpenoid gait, computed_torque control, rk4 dt 0.0001 s, 10 s)".
std::string describeScenario(const Scenario& scenario);

/// Names of the ground models, gaits and controllers as written in scenario
/// files (integrators: integratorName in integrators/integrator.hpp).
std::string groundModelName(const GroundSpec& ground);
std::string gaitName(const Gait& gait);
std::string controllerName(JointController::Type type);

}  // namespace snakesim

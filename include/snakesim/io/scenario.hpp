#pragma once
/// Scenario files (YAML): robot, environment, gait, controller, integrator,
/// duration and outputs. Every error names the file, line and key.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/model/model.hpp"
#include "snakesim/sim/simulate.hpp"
#include "snakesim/sim/system.hpp"

namespace snakesim {

/// Bad input: message is "FILE:LINE: KEY: what is wrong" (LINE 1-based; 0
/// when the problem has no line, e.g. a missing file or a --set override).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_, key_;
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
  Gait gait;
  JointController controller;
  IntegratorParams integrator;
  InitialSpec initial;
  RunOptions run;
  YAML::Node resolved;       ///< the scenario after defaults and --set overrides
};

/// A "--set key.path=value" override. value is parsed as YAML (so numbers,
/// lists [..] and strings all work).
struct Override {
  std::string key;
  std::string value;
};
/// Parses "a.b.c=value"; throws InputError(file "--set") when malformed.
Override parseOverride(const std::string& text);

/// Reads, applies overrides, validates (unknown keys, types, non-physical
/// values) and returns the scenario. Throws InputError. Nothing is run.
Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides = {});
/// The same from YAML text (`file` is used in messages).
Scenario parseScenario(const std::string& yaml_text, const std::string& file,
                       const std::vector<Override>& overrides = {});

/// Builds the System (model, force elements, gait, controller).
std::unique_ptr<System> buildSystem(const Scenario& scenario);

/// Resolved scenario as YAML text (for summary.json and reports).
std::string resolvedYaml(const Scenario& scenario);

}  // namespace snakesim

#pragma once
/// Scenario files (YAML): robot, environment, gait, controller, integrator,
/// duration and outputs. The keys are declared once, by the describe()
/// functions of the parameter structs (schema/schema.hpp); one reader walks
/// them, `snakesim keys` lists them (docs/scenario_format.md is generated
/// from it), and the rules that tie sections together live in validate().
/// Every error names the file, line and key.
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "snakesim/actuators/actuator.hpp"
#include "snakesim/environment/contact.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/environment/hydrodynamics.hpp"
#include "snakesim/environment/joint_limit.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/model/model.hpp"
#include "snakesim/scenario/run_options.hpp"
#include "snakesim/schema/schema.hpp"
#include "snakesim/system/control_oriented_001.hpp"
#include "snakesim/system/system.hpp"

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

/// Where the keys of a scenario were given: the file and line of each key in
/// the file, and the overrides. fail() reports a problem at a key path the
/// way the reader does: at the override that set it, else at its line (or
/// the line of the nearest map around it that is given), else the file.
struct KeySource {
  std::string file;
  std::vector<Override> overrides;
  std::map<std::string, int> lines;  ///< key path -> 1-based line in the file
  /// key path -> "integer MIN..MAX" for every key the schema read as an
  /// integer (Archive::integer): the searches refuse these keys
  std::map<std::string, std::string> integers;
  [[noreturn]] void fail(const std::string& key_path, const std::string& what) const;
  bool given(const std::string& key_path) const;
};

struct InitialSpec {
  Vec3 base_pose = Vec3::Zero();   ///< x, y (m), heading of the tail link (rad)
  bool joints_on_reference = true; ///< start on the gait reference (else straight)
  bool base_from_momentum = true;  ///< base velocity making total momentum zero
};
void describe(Archive& a, InitialSpec& p);

/// Paper 001's coefficients of its simulation study (Table 1; lambda_3 from
/// its ref. [2]'s formulas): the defaults of environment.water for model full.
inline HydroParams paper001Hydro() {
  HydroCoefficients c;
  c.c_t = c.c_t2 = 0.2639;
  c.c_n = c.c_n2 = 4.2;
  c.mu_n = 0.3957;
  c.lambda1 = 2.2988e-7;
  c.lambda2 = 4.3103e-4;
  c.lambda3 = 2.2629e-5;
  HydroParams h;
  h.coefficients = {c};
  return h;
}

/// Paper 001's swimming models: `model` (top level) and environment.water.
struct WaterSpec {
  bool control_oriented = false;  ///< model: control_oriented (paper 001 eqs 14-21)
  bool enabled = false;           ///< environment.water given (full model: the fluid element)
  HydroParams hydro = paper001Hydro();  ///< full model (paper 001 eqs 5-10)
  ControlOrientedParams co;       ///< control-oriented model (links, l, m from robot)
};

struct Scenario {
  std::string name;
  std::string file;          ///< path it was read from ("" if from a string)
  std::string description;
  SnakeParams robot;
  ComponentSpec actuators = RigidJoints{};         ///< robot.actuators (actuators/actuator.hpp)
  JointLimitParams joint_limit;                    ///< robot.joint_limit* (environment/joint_limit.hpp)
  ComponentSpec ground = CoulombFriction{};               ///< environment.ground (environment/ground.hpp)
  TerrainSpec terrain;                                    ///< environment.terrain
  WaterSpec water;                                        ///< model, environment.water
  ComponentSpec gait = SerpenoidGait{};                   ///< gait (gaits/gait.hpp)
  ComponentSpec controller;                               ///< controller (control/controller.hpp); tag "" = the gait's default
  IntegratorParams integrator;
  InitialSpec initial;
  RunOptions run;            ///< forward, when set, is a unit vector
  /// The scenario after defaults and --set overrides: every key with its
  /// value, numbers as shortest round-trip text. Loading it again gives the
  /// same scenario.
  YAML::Node resolved;
  /// Where each key was given, for messages.
  KeySource source;

  bool groundFriction() const { return ground.tag != "none"; }
};

/// The whole scenario's keys, top level first (the one schema walk).
void describe(Archive& a, Scenario& s);

/// The rules that tie sections together (ground friction needs a horizontal
/// plane, the controller's rule for its gait and actuators, the
/// control-oriented model's needs, the step against the run). Throws
/// InputError at the key to change. loadScenario calls it.
void validate(const Scenario& s);

/// Reads, applies overrides, validates (unknown keys, types, non-physical
/// values, validate()) and returns the scenario. Throws InputError. Nothing is run.
Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides = {});
/// The same from YAML text (`file` is used in messages).
Scenario parseScenario(const std::string& yaml_text, const std::string& file,
                       const std::vector<Override>& overrides = {});

/// Builds the multibody System: buildSnake, the actuators' bodies, then the
/// force elements (ground friction, terrain contact, the actuators' own,
/// water), the gait and the controller. For the control-oriented model this
/// is the chain the summary describes; runScenario (sim/run_scenario.hpp)
/// runs that model itself.
std::unique_ptr<System> buildSystem(const Scenario& scenario);

/// Makes a Data for `system` and puts it in the scenario's initial state
/// (initial.pose, initial.joints, initial.base_velocity) at t = 0. Refuses
/// (checkInitialState) a state that starts inside the terrain or with two
/// non-adjacent links crossing.
Data initialData(const Scenario& scenario, const System& system);

/// Throws InputError (the line of the key that places it) when the initial
/// state `data` penetrates the terrain deeper than
/// environment.terrain.max_initial_depth anywhere along a link's centre line
/// (the capsule of radius environment.terrain.contact.radius), or when two
/// non-adjacent links' centre lines cross. The message names the link, the
/// face, the depth and the keys that place them. Reads data.q only.
void checkInitialState(const Scenario& scenario, const System& system, const Data& data);

/// Resolved scenario as YAML text (for summary.json and reports).
std::string resolvedYaml(const Scenario& scenario);

/// One line for people: "NAME (16 links, horizontal plane, coulomb ground,
/// serpenoid gait, computed_torque control, rk4 dt 0.0001 s, 10 s)".
std::string describeScenario(const Scenario& scenario);

/// The controller tag a scenario runs (its own, or the gait's default).
std::string controllerTag(const Scenario& scenario);

/// One row per scenario key, from the schema (`snakesim keys`).
struct KeyRow {
  std::string key;      ///< dotted path, e.g. environment.ground.mu_t
  std::string when;     ///< the variant it belongs to, e.g. "model: coulomb" ("" = always)
  std::string type;     ///< e.g. "number >= 0", "integer 2..100000", "rk4 | bdf"
  std::string unit;
  std::string default_value;
  std::string meaning;
  std::string source;   ///< paper and equation
};
std::vector<KeyRow> scenarioKeys();
/// The key tables as Markdown (docs/scenario_format.md's generated part), or
/// as plain text (one key per line).
std::string scenarioKeysText(bool markdown);

}  // namespace snakesim

#pragma once
/// Scenario keys of paper 001's swimming snake (issue 4). io/scenario.cpp
/// calls these; every error goes through its `fail` (file, line and key).
///
///   model: full | control_oriented     (top level; default full)
///   environment.water, model full (paper 001 eqs 5-10, environment/hydrodynamics.hpp):
///     c_t, c_n: N s/m (linear drag, eq 7)    c_t2, c_n2: N s^2/m^2 (eq 8; default c_t, c_n)
///     mu_n: kg      lambda1: kg m^2     lambda2: N m s     lambda3: N m s^2
///     geometry: {a: m, b: m, rho: kg/m^3, C_f, C_D, C_A, C_M}  (instead of the
///               coefficients: ref. [2] formulas with l = link_length / 2)
///     current: [V_x, V_y] m/s        added_mass_current_term: true | false
///   environment.water, model control_oriented (eqs 14-21, dynamics/control_oriented_001.hpp):
///     c_t, c_n: N s/m   mu_n: kg   lambda1, lambda2, lambda3: the model's lambda~_1..3
///     gait_scale: m of joint coordinate per rad of the gait (default l = link_length / 2:
///                 a joint angle phi moves the next link's CoM sideways by about l phi;
///                 1 applies eq 22 to the linear coordinates unchanged, as the paper writes it)
///   Defaults are paper 001's values for the chosen model. The control-oriented
///   model needs a sinusoid gait, the computed_torque controller (eq 20), no
///   ground friction, and one link length and mass for all links (l = link_length / 2).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "snakesim/dynamics/control_oriented_001.hpp"
#include "snakesim/environment/hydrodynamics.hpp"
#include "snakesim/io/scenario_terrain.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {

struct Scenario;

struct WaterSpec {
  bool control_oriented = false;     ///< model: control_oriented
  bool enabled = false;              ///< environment.water given (full model)
  HydroParams hydro;                 ///< full model
  ControlOrientedParams co;          ///< control-oriented model (links, l, m from robot)
};

/// Reads the top-level `model` key and environment.water from the scenario
/// root, after the rest of the scenario is read (it checks the combination
/// with robot, ground, gait and controller). Writes resolved keys into
/// `resolved` (the scenario's resolved root) when they were given.
WaterSpec parseWaterSpec(const YAML::Node& root, YAML::Node resolved, const Scenario& sc, const ScenarioFail& fail);

/// The fluid element of the full model for buildSystem (none if not enabled).
void addWater(const WaterSpec& water, std::vector<std::unique_ptr<ForceElement>>& elements);

/// Runs the scenario: simulate() for the full model, simulateControlOriented()
/// for the control-oriented one (system is then only the chain the CLI
/// describes in summary.json; data is unused).
RunResult runScenario(const Scenario& sc, const System& system, Data& data,
                      const std::function<void(double)>& progress = {});

}  // namespace snakesim

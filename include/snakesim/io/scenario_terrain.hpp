#pragma once
/// Scenario keys of paper 000's pedal wave robot (issue 3): terrain and
/// contact, series elastic actuators, the pedal_wave gait and the motor_pd /
/// adaptive_pedal controllers. io/scenario.cpp calls these from its reader;
/// every error goes through its `fail` (file, line and key).
///
///   robot.actuators: {type: series_elastic, rotor_mass: kg, rotor_inertia: kg m^2,
///                     gear: > 0, stiffness: N m/rad > 0, damping: N m s/rad >= 0}
///   environment.terrain:
///     ground: flat | none           (flat: the surface y = ground_height)
///     ground_height: m
///     stair: {x0: m, height: m, width: m}   (a block on the ground, paper 000)
///     step: {x0: m, height: m}              (ground at height from x0 on)
///     polygons: [[[x, y], ..., [x, y]], ...] (closed: last vertex = first)
///     contact: {k: N/m, d: N s/m, mu: , v_reg: m/s, mode: points_2n1 | exact, radius: m}
///   gait: {type: pedal_wave, A_p: rad, omega: rad/s, eta: rad or [eta_1..eta_{N-1}]}
///   controller: {type: motor_pd | adaptive_pedal, kp, kd, tau_limit,
///                M_d, D_d, K_d, k_c, Pi_n: rad or list}   (the last five: adaptive_pedal)
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/control/adaptive_gait.hpp"
#include "snakesim/environment/contact.hpp"
#include "snakesim/gaits/pedal_wave.hpp"

namespace snakesim {

struct TerrainSpec {
  bool enabled = false;
  std::vector<std::vector<Vec2>> polygons;  ///< validated by Terrain's constructor
  ContactParams contact;
};

struct ActuatorSpec {
  bool series_elastic = false;
  SeriesElasticParams sea;
};

/// Reports an input error at key path / mark; must throw (InputError).
using ScenarioFail = std::function<void(const std::string& key_path, const YAML::Mark& mark, const std::string& what)>;

/// environment.terrain (node may be undefined: terrain off). Writes the
/// resolved keys into out.
TerrainSpec parseTerrainSpec(const YAML::Node& node, const std::string& path, YAML::Node out, const ScenarioFail& fail);
/// robot.actuators (undefined: rigid joints).
ActuatorSpec parseActuatorSpec(const YAML::Node& node, const std::string& path, YAML::Node out,
                               const ScenarioFail& fail);
/// The keys of a pedal_wave gait map (besides type).
PedalWaveGait parsePedalWaveGait(const YAML::Node& node, const std::string& path, YAML::Node out, int njoint,
                                 const ScenarioFail& fail);
/// Keys of the adaptive controller (M_d, D_d, K_d, k_c, Pi_n) in the
/// controller map; when `adaptive` is false giving any of them is an error.
AdaptiveGaitParams parseAdaptiveGait(const YAML::Node& node, const std::string& path, YAML::Node out, int njoint,
                                     bool adaptive, const ScenarioFail& fail);
/// The controller keys this file adds to the controller map.
const std::vector<std::string>& adaptiveGaitKeys();

/// Adds the SEA rotors to the model and the terrain contact and SEA spring
/// elements (in that order) for buildSystem.
void addTerrainAndActuators(const TerrainSpec& terrain, const ActuatorSpec& actuators, Model& model,
                            std::vector<std::unique_ptr<ForceElement>>& elements);

/// {"polygons": [[[x, y], ...], ...]} for summary.json (empty list when off).
nlohmann::ordered_json terrainJson(const TerrainSpec& terrain);

}  // namespace snakesim

#pragma once
/// Runs a scenario with the one simulate(): the multibody System, or, for
/// `model: control_oriented`, paper 001's control-oriented ODE system
/// (system/control_oriented_001.hpp) with the same integrators and metrics.
#include <functional>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {

/// system and data: buildSystem(scenario) and initialData(scenario, system);
/// for the control-oriented model they describe the chain only and data is
/// not advanced.
RunResult runScenario(const Scenario& scenario, const System& system, Data& data,
                      const std::function<void(double)>& progress = {});

/// The control-oriented system of a scenario with `model: control_oriented`.
ControlOrientedSystem controlOrientedSystem(const Scenario& scenario);

}  // namespace snakesim

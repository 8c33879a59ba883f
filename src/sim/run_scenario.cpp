#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {

ControlOrientedSystem controlOrientedSystem(const Scenario& sc) {
  ControlOrientedRun run;
  run.gait = sc.gait.get<SinusoidGait>();
  run.controller = sc.controller.params.has_value() ? sc.controller.get<ComputedTorqueControl>() : ComputedTorqueControl{};
  run.initial_pose = sc.initial.base_pose;
  run.joints_on_reference = sc.initial.joints_on_reference;
  return ControlOrientedSystem(sc.water.co, run);
}

RunResult runScenario(const Scenario& sc, const System& system, Data& data, const std::function<void(double)>& progress) {
  if (!sc.water.control_oriented) return simulate(system, data, sc.integrator, sc.run, progress);
  const ControlOrientedSystem co = controlOrientedSystem(sc);
  Data d = co.makeData();
  co.setInitialState(d);
  return simulate(co, d, sc.integrator, sc.run, progress);
}

}  // namespace snakesim

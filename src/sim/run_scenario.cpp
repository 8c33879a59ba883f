#include "snakesim/sim/run_scenario.hpp"

#include <cmath>
#include <vector>

namespace snakesim {

ControlOrientedSystem controlOrientedSystem(const Scenario& sc) {
  ControlOrientedRun run;
  run.gait = sc.gait.get<SinusoidGait>();
  run.controller = sc.controller.params.has_value() ? sc.controller.get<ComputedTorqueControl>() : ComputedTorqueControl{};
  run.initial_pose = sc.initial.base_pose;
  run.joints_on_reference = sc.initial.joints_on_reference;
  return ControlOrientedSystem(sc.water.co, run);
}

namespace {

// paper 000 sec. 4.2: whether the run got over the stair (metrics/metrics.hpp's rule, on the trajectory rows)
void addStairCrossing(const TerrainSpec& terrain, RunResult& rr) {
  const Table& tr = rr.trajectory;
  const int ct = tr.column("time_s"), cc = tr.column("com_x_m"), cb = tr.column("base_x_m");
  if (ct < 0 || cc < 0 || cb < 0) return;
  std::vector<double> t, com_x, tail_x;
  for (size_t r = 0; r < tr.rows(); ++r) {
    t.push_back(tr.at(r, ct));
    com_x.push_back(tr.at(r, cc));
    tail_x.push_back(tr.at(r, cb));
  }
  StairRule rule;
  rule.x_far = terrain.stair->x0 + terrain.stair->width;
  const StairCrossing c = stairCrossing(t, com_x, tail_x, rule);
  Metrics& m = rr.metrics;
  m.climbed = c.climbed ? 1.0 : 0.0;
  m.climb_time_s = c.climb_time_s;
  m.stuck_time_s = c.stuck_time_s;
  // a run that did not get over the stair has no climbing speed
  m.climbing_speed_m_per_s = c.climbed ? m.forward_velocity_m_per_s : std::nan("");
}

}  // namespace

RunResult runScenario(const Scenario& sc, const System& system, Data& data, const std::function<void(double)>& progress) {
  if (!sc.water.control_oriented) {
    RunResult rr = simulate(system, data, sc.integrator, sc.run, progress);
    if (sc.terrain.enabled && sc.terrain.stair) addStairCrossing(sc.terrain, rr);
    return rr;
  }
  const ControlOrientedSystem co = controlOrientedSystem(sc);
  Data d = co.makeData();
  co.setInitialState(d);
  return simulate(co, d, sc.integrator, sc.run, progress);
}

}  // namespace snakesim

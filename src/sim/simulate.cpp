#include "snakesim/sim/simulate.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "snakesim/metrics/self_intersection.hpp"
#include "snakesim/sim/run_size.hpp"

namespace snakesim {

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

// Rows reserved up front at most (more are appended as needed).
constexpr double kReserveRowsMax = 1.0e6;

}  // namespace

RunResult simulate(const OdeSystem& system, Data& data, const IntegratorParams& integrator_params,
                   const RunOptions& options, const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult result;
  // a Data of another system: refused before anything is written
  system.check(data);
  // a fixed step is honoured or refused, never cut to the output interval
  if (const auto problem = fixedStepGridProblem(integrator_params, options.duration, options.output_rate))
    throw std::invalid_argument(fmt::format("{}: {}", problem->key, problem->what));
  auto integrator = makeIntegrator(integrator_params, system);
  const double t0 = data.time;
  const double t_end = t0 + options.duration;
  // outputs at the initial state, which is the first accepted one (event
  // memory): always recomputed, whatever data.stage says
  prepareState(system, data, true);
  MetricsAccumulator metrics(system.sample(data), data.time,
                             options.forward ? *options.forward : system.initialForward(data), system.gaitPeriod());
  result.trajectory.columns = system.trajectoryColumns();
  const double out_dt = options.output_rate > 0.0 ? 1.0 / options.output_rate : 0.0;
  // sizes in floating point, bounded before anything is allocated (sim/run_size.hpp)
  const size_t ncol = result.trajectory.columns.size();
  if (const auto problem = checkRunSize(options, integrator_params, ncol))
    throw std::invalid_argument(fmt::format("{}: {}", problem->key, problem->what));
  const RunSize size = estimateRunSize(options, integrator_params, ncol);
  // an adaptive method at output.rate 0 writes a row per accepted step: reserve a guess, grow if needed
  result.trajectory.values.reserve(static_cast<size_t>(std::min(size.rows, kReserveRowsMax)) * ncol);
  // forward direction used in the velocity column: the metrics' one
  const Vec2 fwd = metrics.forwardDirection();
  system.appendRow(data, fwd, result.trajectory.values);
  // self-intersection, checked with every trajectory row (metrics/self_intersection.hpp)
  SelfIntersectionCheck self_check;
  std::vector<Vec2> chain;
  auto checkSelf = [&] {
    if (system.chainPoints(data, chain)) metrics.selfIntersection(data.time, self_check.crossingPairs(chain) > 0);
  };
  checkSelf();
  std::string bad = system.firstBadQuantity(data);
  // the last finite state (time, q, v, act), restored on divergence so that
  // the trajectory ends on it and the metrics are taken there (preallocated)
  double t_good = data.time;
  Eigen::VectorXd q_good = data.q, v_good = data.v, act_good = data.act;
  long k_out = 1;
  double next_progress = 0.01;
  // a time within this of a target counts as reached (round-off of sums of steps)
  const double eps = 1e-9 * std::max(1.0, std::abs(t_end));
  while (bad.empty() && data.time < t_end - eps) {
    // land exactly on output times and on the end
    double limit = t_end - data.time;
    if (out_dt > 0.0) limit = std::min(limit, t0 + k_out * out_dt - data.time);
    if (limit <= eps) limit = std::min(t_end - data.time, out_dt > 0.0 ? out_dt : t_end - data.time);
    const double t_step = data.time;
    try {
      integrator->step(system, data, limit);
    } catch (const std::exception& e) {
      bad = e.what();
      break;
    }
    ++result.steps;
    // a step that lands within round-off of an output time or the end takes its exact value
    if (std::abs(data.time - t_end) <= eps) data.time = t_end;
    else if (out_dt > 0.0 && std::abs(data.time - (t0 + k_out * out_dt)) <= eps) data.time = t0 + k_out * out_dt;
    bad = system.firstBadQuantity(data);
    if (!bad.empty()) break;
    system.acceptStep(data);  // event updates (data.memory) at the accepted state
    // the steps actually taken (summary.json: integrator.step_min_s, step_max_s)
    const double h = data.time - t_step;
    result.step_min_s = result.steps == 1 ? h : std::min(result.step_min_s, h);
    result.step_max_s = std::max(result.step_max_s, h);
    t_good = data.time;
    q_good = data.q;
    v_good = data.v;
    act_good = data.act;
    metrics.update(data.time, system.sample(data));
    const bool at_end = data.time >= t_end - eps;
    if (out_dt == 0.0 || data.time >= t0 + k_out * out_dt - eps || at_end) {
      system.appendRow(data, fwd, result.trajectory.values);
      checkSelf();
      while (out_dt > 0.0 && t0 + k_out * out_dt <= data.time + eps) ++k_out;
    }
    // the fraction done about every 1 %, and exactly 1 at the end (a sum of hundredths is not)
    if (progress && (at_end || (data.time - t0) / options.duration >= next_progress)) {
      const double f = at_end ? 1.0 : (data.time - t0) / options.duration;
      progress(f);
      next_progress = (std::floor(100.0 * f + 1e-6) + 1.0) / 100.0;  // the next whole percent (0.29 is 28.999... %)
    }
  }
  if (!bad.empty()) {
    result.completed = false;
    result.failure_time = data.time;
    result.failure = fmt::format("run diverged at t = {:.6g} s: {}", data.time, bad);
    // back to the last finite state: its row ends the trajectory (unless it is
    // already the last row) and the metrics below are taken there
    data.time = t_good;
    data.q = q_good;
    data.v = v_good;
    data.act = act_good;
    // (the stage outputs, e.g. qacc, still hold the failed step's: recomputed)
    bool outputs_ok = true;
    try {
      system.forward(data);
    } catch (const std::exception&) {
      outputs_ok = false;  // outputs of the last state cannot be evaluated: the rows so far stand
    }
    const std::vector<double>& vals = result.trajectory.values;
    const bool last_row_is_it = !vals.empty() && vals[vals.size() - ncol] == t_good;
    if (outputs_ok && !last_row_is_it) system.appendRow(data, fwd, result.trajectory.values);
  } else {
    result.completed = true;
  }
  // the last step's outputs were made before its time was rounded onto an
  // output time: a step() after the run recomputes them
  data.stage.valid = false;
  metrics.setJointLimitEnergy(system.endStopEnergy(data));
  result.metrics = metrics.finish(data.time, system.sample(data), system.weight());
  result.evaluations = integrator->evaluations();
  result.rejected = integrator->rejected();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace snakesim

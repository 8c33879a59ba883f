#include "snakesim/sim/simulate.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>


namespace snakesim {

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

RunResult simulate(const OdeSystem& system, Data& data, const IntegratorParams& integrator_params,
                   const RunOptions& options, const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult result;
  auto integrator = makeIntegrator(integrator_params, system);
  const double t0 = data.time;
  const double t_end = t0 + options.duration;
  // outputs at the initial state
  system.forward(data);
  MetricsAccumulator metrics(system.sample(data), data.time,
                             options.forward ? *options.forward : system.initialForward(data), system.gaitPeriod());
  result.trajectory.columns = system.trajectoryColumns();
  const double out_dt = options.output_rate > 0.0 ? 1.0 / options.output_rate : 0.0;
  const size_t expected_rows =
      out_dt > 0.0 ? static_cast<size_t>(options.duration / out_dt) + 2
                   : static_cast<size_t>(options.duration / integrator_params.dt) + 2;
  result.trajectory.values.reserve(expected_rows * result.trajectory.columns.size());
  // forward direction used in the velocity column: the metrics' one
  const Vec2 fwd = metrics.forwardDirection();
  system.appendRow(data, fwd, result.trajectory.values);
  std::string bad = system.firstBadQuantity(data);
  long k_out = 1;
  double next_progress = 0.01;
  // a time within this of a target counts as reached (round-off of sums of steps)
  const double eps = 1e-9 * std::max(1.0, std::abs(t_end));
  while (bad.empty() && data.time < t_end - eps) {
    // land exactly on output times and on the end
    double limit = t_end - data.time;
    if (out_dt > 0.0) limit = std::min(limit, t0 + k_out * out_dt - data.time);
    if (limit <= eps) limit = std::min(t_end - data.time, out_dt > 0.0 ? out_dt : t_end - data.time);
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
    metrics.update(data.time, system.sample(data));
    const bool at_end = data.time >= t_end - eps;
    if (out_dt == 0.0 || data.time >= t0 + k_out * out_dt - eps || at_end) {
      system.appendRow(data, fwd, result.trajectory.values);
      while (out_dt > 0.0 && t0 + k_out * out_dt <= data.time + eps) ++k_out;
    }
    if (progress && (data.time - t0) / options.duration >= next_progress) {
      progress((data.time - t0) / options.duration);
      next_progress += 0.01;
    }
  }
  if (!bad.empty()) {
    result.completed = false;
    result.failure_time = data.time;
    result.failure = fmt::format("run diverged at t = {:.6g} s: {}", data.time, bad);
  } else {
    result.completed = true;
  }
  result.metrics = metrics.finish(data.time, system.sample(data), system.weight());
  result.evaluations = integrator->evaluations();
  result.rejected = integrator->rejected();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace snakesim

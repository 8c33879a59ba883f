#include "snakesim/sim/simulate.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/sim/run_size.hpp"

namespace snakesim {

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> standardTrajectoryColumns(int nj) {
  std::vector<std::string> c = {"time_s",   "base_x_m",       "base_y_m",       "base_heading_rad",
                                "com_x_m",  "com_y_m",        "com_vx_m_per_s", "com_vy_m_per_s",
                                "forward_velocity_m_per_s"};
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("phi_{}_rad", i));
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("phi_dot_{}_rad_per_s", i));
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("tau_{}_Nm", i));
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("phi_ref_{}_rad", i));
  c.push_back("power_abs_W");
  c.push_back("kinetic_energy_J");
  c.push_back("potential_energy_J");
  return c;
}

std::vector<std::string> trajectoryColumns(const System& system) {
  std::vector<std::string> c = standardTrajectoryColumns(system.model().njoint());
  // columns the force elements report (contact, springs, fluid, ...)
  for (const auto& e : system.elements()) e->outputColumns(system.model(), c);
  return c;
}

namespace {

// Rows reserved up front at most (more are appended as needed).
constexpr double kReserveRowsMax = 1.0e6;

// One trajectory row at data's current state (outputs of forward() valid).
void appendRow(const System& system, const Data& data, const Vec2& forward, std::vector<double>& out) {
  const Model& m = system.model();
  const Vec2 com = centerOfMass(m, data);
  const Vec2 vcom = centerOfMassVelocity(m, data);
  out.push_back(data.time);
  out.push_back(data.q[0]);
  out.push_back(data.q[1]);
  out.push_back(data.q[2]);
  out.push_back(com.x());
  out.push_back(com.y());
  out.push_back(vcom.x());
  out.push_back(vcom.y());
  out.push_back(vcom.dot(forward));
  for (int d : m.joint_dof) out.push_back(data.q[d]);
  for (int d : m.joint_dof) out.push_back(data.v[d]);
  // actuator torques and power on the dof each actuator drives (the rotor of
  // a series elastic actuator, else the joint)
  for (int j = 0; j < m.njoint(); ++j) out.push_back(data.qfrc_actuator[m.actuatorDof(j)]);
  for (int j = 0; j < m.njoint(); ++j) out.push_back(data.ref.phi[j]);
  double p = 0.0;
  for (int j = 0; j < m.njoint(); ++j) {
    const int d = m.actuatorDof(j);
    p += std::abs(data.qfrc_actuator[d] * data.v[d]);
  }
  out.push_back(p);
  out.push_back(kineticEnergy(m, data));
  out.push_back(potentialEnergy(m, data));
  for (size_t k = 0; k < system.elements().size(); ++k)
    system.elements()[k]->outputValues(m, data, system.actOffset(static_cast<int>(k)), out);
}

// Name of the first non-finite state entry, or "" if all are finite.
std::string firstBadQuantity(const System& system, const Data& data) {
  const Model& m = system.model();
  for (int i = 0; i < m.nv; ++i)
    if (!std::isfinite(data.q[i])) return fmt::format("q of {} = {}", m.body_name[i], data.q[i]);
  for (int i = 0; i < m.nv; ++i)
    if (!std::isfinite(data.v[i])) return fmt::format("velocity of {} = {}", m.body_name[i], data.v[i]);
  for (int i = 0; i < data.act.size(); ++i)
    if (!std::isfinite(data.act[i])) return fmt::format("force-law state act[{}] = {}", i, data.act[i]);
  for (int i = 0; i < m.nv; ++i)
    if (!std::isfinite(data.qacc[i])) return fmt::format("acceleration of {} = {}", m.body_name[i], data.qacc[i]);
  return "";
}

}  // namespace

RunResult simulate(const System& system, Data& data, const IntegratorParams& integrator_params,
                   const RunOptions& options, const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult result;
  auto integrator = makeIntegrator(integrator_params, system);
  const double t0 = data.time;
  const double t_end = t0 + options.duration;
  // outputs at the initial state
  system.forward(data);
  MetricsAccumulator metrics(system, data, options.forward);
  result.trajectory.columns = trajectoryColumns(system);
  const double out_dt = options.output_rate > 0.0 ? 1.0 / options.output_rate : 0.0;
  // sizes in floating point, bounded before anything is allocated (sim/run_size.hpp)
  const size_t ncol = result.trajectory.columns.size();
  if (const auto problem = checkRunSize(options, integrator_params, ncol))
    throw std::invalid_argument(fmt::format("{}: {}", problem->key, problem->what));
  const RunSize size = estimateRunSize(options, integrator_params, ncol);
  // an adaptive method at output.rate 0 writes a row per accepted step: reserve a guess, grow if needed
  result.trajectory.values.reserve(static_cast<size_t>(std::min(size.rows, kReserveRowsMax)) * ncol);
  // forward direction used in the velocity column: the metrics' one
  const Vec2 fwd = metrics.finish(data).forward_direction;
  appendRow(system, data, fwd, result.trajectory.values);
  std::string bad = firstBadQuantity(system, data);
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
    bad = firstBadQuantity(system, data);
    if (!bad.empty()) break;
    t_good = data.time;
    q_good = data.q;
    v_good = data.v;
    act_good = data.act;
    metrics.update(data);
    const bool at_end = data.time >= t_end - eps;
    if (out_dt == 0.0 || data.time >= t0 + k_out * out_dt - eps || at_end) {
      appendRow(system, data, fwd, result.trajectory.values);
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
    if (outputs_ok && !last_row_is_it) appendRow(system, data, fwd, result.trajectory.values);
  } else {
    result.completed = true;
  }
  result.metrics = metrics.finish(data);
  result.evaluations = integrator->evaluations();
  result.rejected = integrator->rejected();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace snakesim

#pragma once
/// Runs a System over time with an integrator, records a decimated
/// trajectory, accumulates metrics and stops at once on divergence.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "snakesim/integrators/integrator.hpp"
#include "snakesim/metrics/metrics.hpp"

namespace snakesim {

struct RunOptions {
  double duration = 10.0;            ///< s
  double output_rate = 100.0;        ///< rows per second of simulated time (Hz); 0 = every step
  std::optional<Vec2> forward;       ///< forward direction; empty = initial tail-to-head
};

/// A table of named columns, row-major.
struct Table {
  std::vector<std::string> columns;
  std::vector<double> values;
  size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double at(size_t row, size_t col) const { return values[row * columns.size() + col]; }
  int column(const std::string& name) const;  ///< -1 if absent
};

struct RunResult {
  bool completed = false;
  std::string failure;       ///< why the run stopped early (empty when completed)
  double failure_time = 0.0;
  Table trajectory;
  Metrics metrics;
  long steps = 0;
  long evaluations = 0;
  long rejected = 0;
  double wall_time_s = 0.0;
};

/// Columns of the trajectory: time; base pose x, y, heading; CoM x, y, vx, vy;
/// phi_i, phi_dot_i, tau_i per joint; phi_ref_i; kinetic and potential energy.
std::vector<std::string> trajectoryColumns(const System& system);
/// The columns every model writes (docs/output_formats.md) for njoint joints,
/// before any force element's own columns.
std::vector<std::string> standardTrajectoryColumns(int njoint);

/// Simulates from `data` (initial state set by the caller). progress, if set,
/// is called now and then with the fraction done. Divergence (NaN/Inf in the
/// state) stops at once with result.completed = false and a message naming
/// the time and the first bad quantity; the rows so far are kept.
RunResult simulate(const System& system, Data& data, const IntegratorParams& integrator,
                   const RunOptions& options, const std::function<void(double)>& progress = {});

}  // namespace snakesim

#pragma once
/// Runs an OdeSystem (the multibody System or paper 001's control-oriented
/// model) over time with an integrator, records a decimated trajectory,
/// accumulates metrics and stops at once on divergence: the one run loop.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "snakesim/integrators/integrator.hpp"
#include "snakesim/metrics/metrics.hpp"
#include "snakesim/scenario/run_options.hpp"
#include "snakesim/system/ode_system.hpp"
#include "snakesim/system/system.hpp"

namespace snakesim {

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
  double step_min_s = 0.0;   ///< smallest accepted step (s; 0 before the first)
  double step_max_s = 0.0;   ///< largest accepted step (s)
  long evaluations = 0;
  long rejected = 0;
  double wall_time_s = 0.0;
};

/// Columns of the trajectory (system.trajectoryColumns(); the standard ones
/// are in system/ode_system.hpp).
inline std::vector<std::string> trajectoryColumns(const OdeSystem& system) { return system.trajectoryColumns(); }

/// Simulates from `data` (initial state set by the caller). progress, if set,
/// is called about every 1 % of the run with the fraction done, the last time
/// with exactly 1.0 when the run completes. Divergence (NaN/Inf in the
/// state) stops at once with result.completed = false and a message naming
/// the time and the first bad quantity; the rows so far are kept. Throws
/// std::invalid_argument for a Data of another system (system.check). The
/// first step starts from prepareState(system, data, always = true), and
/// data.stage is left invalid (a later step recomputes the outputs).
RunResult simulate(const OdeSystem& system, Data& data, const IntegratorParams& integrator,
                   const RunOptions& options, const std::function<void(double)>& progress = {});

}  // namespace snakesim

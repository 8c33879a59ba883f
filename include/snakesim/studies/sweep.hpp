#pragma once
/// Parameter sweeps: the cartesian product of grids over scenario keys, every
/// case validated before any runs, then run in parallel (one System and Data
/// per case). Writes DIR/results.csv and DIR/sweep.json
/// (docs/output_formats.md). Later studies (Taguchi arrays, searches) call
/// runCases with their own list of scenarios.
#include <functional>
#include <string>
#include <vector>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/metrics/metrics.hpp"
#include "snakesim/sim/simulate.hpp"

namespace snakesim {

/// One swept key and its values, each as YAML text (as a --set value).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

/// Parses "key=start:stop:step" (stop included when it lies on the grid
/// within 1e-9 of a step; values rounded to 12 significant digits so that
/// 0.1:0.3:0.1 gives 0.1, 0.2, 0.3) or "key=[v1, v2, ...]" (any YAML values).
/// Throws InputError (file "--grid") when malformed.
GridAxis parseGrid(const std::string& text);

/// The cartesian product of the axes, in nested-loop order (the last axis
/// varies fastest). Each case is its list of overrides (source "--grid").
std::vector<std::vector<Override>> expandGrid(const std::vector<GridAxis>& grid);

/// What one case gave. Metrics are meaningful only when completed.
struct CaseResult {
  int index = 0;
  bool completed = false;
  std::string failure;        ///< why it stopped (divergence or an error), "" if completed
  double failure_time_s = 0.0;
  Metrics metrics;
  long steps = 0;
  double wall_time_s = 0.0;
};

/// Called from a worker thread after each case, before its trajectory is
/// dropped (for --keep-cases). Must be thread-safe across different cases.
using CaseCallback =
    std::function<void(int index, const Scenario& scenario, const System& system, const RunResult& result)>;

/// Runs the scenarios on `jobs` threads (0 = all cores). A case that diverges
/// or throws is a failed case; the others still run. progress: a line on
/// stderr, updated a few times a second.
std::vector<CaseResult> runCases(const std::vector<Scenario>& scenarios, int jobs, bool progress = false,
                                 const CaseCallback& after_case = {});

struct SweepOptions {
  std::vector<Override> overrides;  ///< --set, applied before the grid values
  std::vector<GridAxis> grid;
  std::string out_dir;              ///< results.csv, sweep.json (and cases/) go here; "" = write nothing
  int jobs = 0;                     ///< threads; 0 = all cores
  bool keep_cases = false;          ///< DIR/cases/case_NNNN/{trajectory.csv, summary.json}
  bool progress = false;            ///< progress line on stderr (the CLI sets it when stderr is a terminal)
};

struct SweepResult {
  std::vector<std::vector<Override>> case_values;  ///< (cases) the grid values of each case
  std::vector<CaseResult> cases;
  int completed = 0;
  int failed() const { return static_cast<int>(cases.size()) - completed; }
  double wall_time_s = 0.0;
};

/// Expands the grid, loads and validates every case (throws InputError
/// before running any), runs them, and writes the files when out_dir is set.
SweepResult runSweep(const std::string& scenario_file, const SweepOptions& options);

/// Column names of results.csv for this grid.
std::vector<std::string> resultsColumns(const std::vector<GridAxis>& grid);

}  // namespace snakesim

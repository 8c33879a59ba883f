#pragma once
/// Parameter sweeps: the cartesian product of grids over scenario keys, every
/// grid value checked before any case runs, then the cases loaded and run in
/// parallel as workers take them (one System and Data per case). Writes DIR/results.csv and DIR/sweep.json
/// (docs/output_formats.md) through a StudyTable (studies/study_table.hpp):
/// each finished case is in DIR/journal.csv at once, --resume continues a
/// killed sweep, and results.csv is bitwise the same for any --jobs. The
/// other studies (Taguchi arrays, searches) call runStudyCases with their own
/// list of scenarios.
#include <functional>
#include <string>
#include <vector>

#include "snakesim/io/progress.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/metrics/metrics.hpp"
#include "snakesim/sim/simulate.hpp"
#include "snakesim/studies/study_table.hpp"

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
  bool cancelled = false;     ///< stopped by SIGINT/SIGTERM: not finished, not recorded
  Metrics metrics;            ///< only for cases run in this process (not read back by --resume)
  std::vector<double> metric_values;  ///< numericMetrics order (metricNames()); NaN when not completed
  long steps = 0;
  double wall_time_s = 0.0;
};

/// Names of the metric columns of study tables (numericMetrics order).
const std::vector<std::string>& metricNames();
/// Position of a metric in metricNames(); throws InputError(option, 0, name,
/// "unknown metric; one of ...") when there is none.
int metricIndex(const std::string& name, const std::string& option);

/// Called from a worker thread after each case, before its trajectory is
/// dropped (for --keep-cases). Must be thread-safe across different cases.
using CaseCallback =
    std::function<void(int index, const Scenario& scenario, const System& system, const RunResult& result)>;

/// The cases of a study, made one at a time by the worker that runs them, so
/// that a large grid is never held as scenarios all at once (a Scenario is
/// tens of kB). make(i) may throw (an InputError for a combination of values
/// that validate() refuses): that case fails with the message, the others run.
struct CaseSource {
  size_t count = 0;
  std::function<Scenario(size_t index)> make;
  /// The scenarios of a list (held by reference: it must outlive the source).
  static CaseSource of(const std::vector<Scenario>& scenarios);
};

/// Runs the scenarios on `jobs` threads (0 = all cores). A case that diverges
/// or throws is a failed case; the others still run. progress: a line on
/// stderr redrawn a few times a second (a terminal's progress).
std::vector<CaseResult> runCases(const std::vector<Scenario>& scenarios, int jobs, bool progress = false,
                                 const CaseCallback& after_case = {});

struct RunCasesOptions {
  int jobs = 0;                 ///< threads; 0 = all cores
  ProgressOutput progress;      ///< progress on stderr (io/progress.hpp); none by default
  CaseCallback after_case;      ///< see CaseCallback
  /// Called from a worker thread when a case finished (completed or failed;
  /// not when cancelled). Must be thread-safe.
  std::function<void(const CaseResult&)> on_finished;
  std::vector<bool> skip;       ///< (cases) true: not run (finished earlier); empty = run all
};
/// The same with options. Once studyInterruptSignal() is set no case starts
/// and running cases are cancelled (CaseResult::cancelled).
std::vector<CaseResult> runCases(const std::vector<Scenario>& scenarios, const RunCasesOptions& options);
/// The same over cases made on demand.
std::vector<CaseResult> runCases(const CaseSource& source, const RunCasesOptions& options);

/// A study's table columns: id column, parameter columns, then "completed",
/// every metric (metricNames()), and "failure" (why a case did not complete).
std::vector<std::string> studyColumns(const std::string& id_column, const std::vector<std::string>& parameters);

/// The table row of a finished case: [id, params..., completed, metrics..., failure].
std::vector<std::string> studyRowFields(const std::string& id, const std::vector<std::string>& params,
                                        const CaseResult& case_result);
/// A case read back from its row (completed, metric_values, failure); n_params
/// parameter columns follow the id.
CaseResult caseFromStudyRow(const std::vector<std::string>& row, size_t n_params);

/// What runStudyCases gives: every case, read back from the table for the
/// cases an earlier run finished.
struct StudyRun {
  std::vector<CaseResult> cases;  ///< (cases) in case order; cancelled ones are not finished
  int completed = 0, failed = 0, resumed = 0, cancelled = 0;
  bool interrupted = false;       ///< a signal stopped it (the table is still consistent)
};

/// Runs the cases that `table` does not hold (all when table is null),
/// appending each finished one at once as the row [ids[i], params[i]...,
/// completed, metrics..., failure]. Cases are independent and bitwise
/// reproducible, so the table does not depend on `jobs`.
StudyRun runStudyCases(const std::vector<Scenario>& scenarios, const std::vector<std::string>& ids,
                       const std::vector<std::vector<std::string>>& params, StudyTable* table,
                       const RunCasesOptions& options);
/// The same over cases made on demand (source.count == ids.size()).
StudyRun runStudyCases(const CaseSource& source, const std::vector<std::string>& ids,
                       const std::vector<std::vector<std::string>>& params, StudyTable* table,
                       const RunCasesOptions& options);

struct SweepOptions {
  std::vector<Override> overrides;  ///< --set, applied before the grid values
  std::vector<GridAxis> grid;
  std::string out_dir;              ///< results.csv, sweep.json (and cases/) go here; "" = write nothing
  int jobs = 0;                     ///< threads; 0 = all cores
  bool keep_cases = false;          ///< DIR/cases/case_NNNN/{trajectory.csv, summary.json}
  ProgressOutput progress;          ///< progress on stderr (the CLI's --progress; io/progress.hpp)
  FolderMode folder_mode = FolderMode::Fresh;  ///< a used out_dir: refuse, --resume or --force
};

struct SweepResult {
  std::vector<std::vector<Override>> case_values;  ///< (cases) the grid values of each case
  std::vector<CaseResult> cases;
  int completed = 0;
  int resumed = 0;                                 ///< cases read back from an earlier run (--resume)
  int failed() const { return static_cast<int>(cases.size()) - completed; }
  double wall_time_s = 0.0;
};

/// Checks the grid before running any case (throws InputError): its size
/// against kMaxCases and the memory the results need (studyMemoryCheck), and
/// every value of every axis, each in a scenario with the other axes at their
/// first value (sum, not product, of the axis lengths). Then checks the
/// output folder, runs the cases, each loaded and validated by the worker
/// that runs it (a combination that validate() refuses is a failed case), and
/// writes the files when out_dir is set. Throws StudyInterrupted (studies/interrupt.hpp)
/// after writing the finished cases when SIGINT/SIGTERM stopped it.
SweepResult runSweep(const std::string& scenario_file, const SweepOptions& options);
/// The same for a scenario given as YAML text (the Python binding's Scenario
/// objects): `file` names it in messages and in sweep.json / the identity.
SweepResult runSweepText(const std::string& yaml_text, const std::string& file, const SweepOptions& options);

/// The most cases a sweep takes (the grid is refused beyond it).
inline constexpr size_t kMaxCases = 1000000;
/// Bytes of results a study holds per case while it runs (CaseResult, its
/// table row and parameters; measured with bench/sweep_memory.sh).
inline constexpr double kStudyBytesPerCase = 4096.0;
/// Throws InputError(option, 0, "", ...) when `cases` cases would need more
/// than half the memory this machine has available (/proc/meminfo
/// MemAvailable; no check where that cannot be read).
void studyMemoryCheck(size_t cases, const std::string& option);

/// Column names of results.csv for this grid: case, the keys, completed,
/// the metrics, failure (no wall time: that is in timings.csv).
std::vector<std::string> resultsColumns(const std::vector<GridAxis>& grid);

}  // namespace snakesim

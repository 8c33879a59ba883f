#pragma once
/// Convergence studies (issue 23): one scenario run on a ladder of steps
/// (fixed-step methods: dt, dt/2, dt/4, ...) or of tolerances (adaptive
/// methods: rtol, rtol/10, ...; atol keeps its ratio to rtol), through the
/// studies engine (runStudyCases, a StudyTable: journal.csv, --resume,
/// results independent of --jobs). For each metric it reports the value on
/// each rung, the difference to the reference (the finest rung, or the finest
/// rung of another convergence folder given as --reference), the observed
/// order from three successive rungs, and the cheapest rung from which on
/// every checked rung has every metric within tol of the reference. The
/// reference itself is not checked: its error is estimated (Richardson, from
/// the last difference and the observed order) and reported as an estimate.
/// Writes DIR/runs.csv (the study table), DIR/rungs/rung_N.json (steps,
/// evaluations, CPU and wall time of each rung), DIR/convergence.csv and
/// DIR/convergence.json (docs/studies.md).
#include <optional>
#include <string>
#include <vector>

#include "snakesim/io/progress.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/study_table.hpp"

namespace snakesim {

/// What a ladder varies.
enum class LadderKind {
  kStep,      ///< integrator.dt of a fixed-step method, halved per rung
  kTolerance  ///< integrator.rtol (and atol with it) of an adaptive method, divided by 10 per rung
};

/// "dt" or "rtol".
std::string ladderName(LadderKind kind);

/// The metrics a convergence study checks when --metrics is not given.
const std::vector<std::string>& defaultConvergenceMetrics();

/// Denominator floor of the relative difference |v - v_ref| / max(|v_ref|, floor)
/// (in the metric's own unit), for metrics whose reference is near zero.
inline constexpr double kDefaultConvergenceFloor = 1e-9;

/// The analysis of one metric over the ladder (all vectors: one entry per rung).
struct MetricConvergence {
  std::string name;
  std::vector<double> values;      ///< NaN where the rung did not complete or the metric is undefined
  std::vector<double> difference;  ///< v - v_ref (metric unit); NaN where either is NaN
  std::vector<double> relative;    ///< |v - v_ref| / max(|v_ref|, floor); NaN where either is NaN
  /// Observed order at rung k from rungs k, k+1, k+2:
  /// log(|v_k - v_k+1| / |v_k+1 - v_k+2|) / log(ratio); NaN for the last two
  /// rungs and where a difference is 0 or NaN.
  std::vector<double> order;
  double observed_order = 0.0;  ///< order[n-3] (the finest triple); NaN when it is not defined
  /// Richardson estimate of the finest rung's own relative error,
  /// |v_n-2 - v_n-1| / (ratio^p - 1) / max(|v_n-1|, floor), with p the
  /// observed order; NaN when p is not defined or not positive.
  double finest_error_estimate = 0.0;
};

/// What analyseLadder gives.
struct LadderAnalysis {
  std::vector<MetricConvergence> metrics;
  std::vector<double> max_relative;  ///< (rungs) largest relative difference over the metrics; NaN if any is NaN
  std::vector<bool> passes;          ///< (rungs) checked and every metric within tol
  std::vector<bool> checked;         ///< (rungs) compared with a reference other than itself
  int cheapest = -1;                 ///< first rung from which on every checked rung passes; -1: none
};

/// The analysis of a ladder. values[rung][metric], rungs coarsest first;
/// ratio > 1 is the factor between successive settings (2 or 10). Without
/// `reference` (one value per metric) the finest rung is the reference and
/// is not itself checked; with it every rung is checked against it. A NaN
/// value fails its rung. Throws std::invalid_argument on inconsistent sizes.
LadderAnalysis analyseLadder(const std::vector<std::string>& metric_names,
                             const std::vector<std::vector<double>>& values, double ratio, double tol, double floor,
                             const std::optional<std::vector<double>>& reference = std::nullopt);

struct ConvergenceOptions {
  std::vector<Override> overrides;    ///< --set, applied before the rung's setting
  std::vector<std::string> metrics;   ///< empty: defaultConvergenceMetrics() (those undefined on every rung are left out)
  std::optional<LadderKind> ladder;   ///< empty: dt for fixed-step methods, rtol for adaptive ones
  std::string ladder_option = "--ladder";  ///< the option that chose `ladder`, for messages (--ladder, --dt, --rtol)
  std::optional<double> start;        ///< the coarsest rung's dt (s) or rtol; empty: the scenario's
  int rungs = 4;                      ///< 3 to 10
  double tol = 1e-4;                  ///< relative tolerance of the pass test, in (0, 1)
  double floor = kDefaultConvergenceFloor;
  std::string reference_dir;          ///< a convergence folder whose finest rung is the reference; "" = this ladder's finest
  std::string out_dir;                ///< required
  int jobs = 1;                       ///< threads; 0 = all cores (1 by default: CPU times are then not shared)
  ProgressOutput progress;            ///< progress on stderr (--progress; io/progress.hpp)
  FolderMode folder_mode = FolderMode::Fresh;
};

/// One rung as run.
struct ConvergenceRung {
  double setting = 0.0;   ///< dt (s) or rtol
  double atol = 0.0;      ///< the rung's atol (tolerance ladders; 0 for dt ladders)
  bool completed = false;
  std::string failure;    ///< why it did not complete ("" if it did)
  long steps = -1;        ///< -1 when unknown (the case failed before running)
  long evaluations = -1;
  double cpu_time_s = -1.0;   ///< CPU time of the thread that built and ran it; -1 when unknown
  double wall_time_s = -1.0;  ///< wall time of the simulation; -1 when unknown
};

struct ConvergenceResult {
  std::string method;          ///< integrator.method of the rungs
  LadderKind ladder = LadderKind::kStep;
  double ratio = 2.0;
  std::vector<ConvergenceRung> rungs;
  LadderAnalysis analysis;
  std::vector<std::string> metrics_undefined;  ///< default metrics left out: undefined on every completed rung
  std::string reference_source;                ///< "finest rung" or the --reference folder
  std::vector<double> reference_values;        ///< (metrics) NaN when the reference did not complete
  std::vector<double> reference_error_estimate;  ///< (metrics) relative, NaN when not estimated
  int resumed = 0;
  std::string note;            ///< one sentence on what the result means and its limits
};

/// Checks the options, the scenario and every rung's scenario before running
/// anything (InputError naming the option: --ladder, --metrics, --tol,
/// --rungs, --dt/--rtol, --reference, --floor), then runs the rungs and writes
/// the files. A rung that diverges or is refused is a failed row. Throws
/// StudyInterrupted after writing the finished rungs when a signal stopped it.
ConvergenceResult runConvergence(const std::string& scenario_file, const ConvergenceOptions& options);
/// The same for a scenario given as YAML text (`file` names it in messages).
ConvergenceResult runConvergenceText(const std::string& yaml_text, const std::string& file,
                                     const ConvergenceOptions& options);

/// Parses "a,b,c" into metric names, each checked (InputError naming --metrics).
std::vector<std::string> parseMetricList(const std::string& text);

}  // namespace snakesim

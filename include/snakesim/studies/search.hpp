#pragma once
/// Searches over scenario keys: golden-section search on one key (as paper
/// 004 uses it for the winding angle) and NLopt's derivative-free
/// optimisers over several keys with bounds (BOBYQA, Nelder-Mead, COBYLA,
/// CRS2 with local mutation, ISRES), with inequality constraints on other
/// metrics. Every evaluation is one case of a study (studies/study_table.hpp):
/// appended to DIR/runs.csv's journal at once, read back by --resume (the
/// searches are deterministic, so a resumed search replays the same
/// sequence). The best case is written as a runnable scenario, DIR/best.yaml.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/study_table.hpp"
#include "snakesim/studies/sweep.hpp"

namespace snakesim {

// ---- the algorithms, on plain functions --------------------------------------------

struct GoldenSectionResult {
  double x = 0.0;         ///< the best point evaluated
  double fx = 0.0;        ///< f there
  int evaluations = 0;
  double final_width = 0.0;  ///< width of the last bracket
  bool bracketed = false;    ///< an interior point beat both ends at the start
};

/// Golden-section search for the maximum (maximise) or minimum of f on
/// [a, b], until the bracket is narrower than tol. The first four
/// evaluations are a, b and the two interior points; when neither interior
/// point beats both ends the bracket does not bracket an interior optimum:
/// bracketed is false and the search stops there. A NaN f counts as the
/// worst value.
GoldenSectionResult goldenSectionSearch(const std::function<double(double)>& f, double a, double b, double tol,
                                        bool maximise);

enum class OptimiseMethod { Bobyqa, NelderMead, Cobyla, Crs2Lm, Isres };
/// "bobyqa", "neldermead", "cobyla", "crs2", "isres"; nullopt for another name.
std::optional<OptimiseMethod> optimiseMethodByName(const std::string& name);
std::string optimiseMethodName(OptimiseMethod method);
/// COBYLA and ISRES take inequality constraints.
bool methodTakesConstraints(OptimiseMethod method);

struct OptimiseProblem {
  std::vector<double> lower, upper;  ///< bounds of each variable
  std::vector<double> start;         ///< inside the bounds
  /// the objective (minimised); NaN when the point could not be evaluated
  std::function<double(const std::vector<double>&)> objective;
  /// constraints c(x) <= 0
  std::vector<std::function<double(const std::vector<double>&)>> constraints;
  int budget = 100;                  ///< evaluations of the objective at most
  unsigned long seed = 1;            ///< for CRS2 and ISRES (NLopt's generator)
  double xtol_fraction = 1e-4;       ///< stop when a step is below this fraction of each bound width
};

struct OptimiseOutcome {
  std::vector<double> x;  ///< NLopt's answer
  double f = 0.0;
  int evaluations = 0;
  std::string stop_reason;  ///< NLopt's result code as text
};

/// Runs an NLopt method on the problem. Throws std::invalid_argument for
/// constraints on a method that takes none.
OptimiseOutcome optimise(OptimiseMethod method, const OptimiseProblem& problem);

// ---- searches over scenario keys ----------------------------------------------------

/// "metric<=value" or "metric>=value".
struct MetricConstraint {
  std::string metric;
  bool upper = true;  ///< true: metric <= value
  double value = 0.0;
};
/// Parses a --constraint; throws InputError (file "--constraint").
MetricConstraint parseConstraint(const std::string& text);

/// "key=lo:hi" for --key of optimise; throws InputError (file "--key") when
/// malformed or lo >= hi.
struct KeyBounds {
  std::string key;
  double lower = 0.0, upper = 0.0;
};
KeyBounds parseKeyBounds(const std::string& text);

struct SearchOptions {
  std::vector<Override> overrides;  ///< --set
  std::string metric;               ///< the metric maximised or minimised
  bool maximise = true;
  std::string out_dir;              ///< "" = write nothing
  FolderMode folder_mode = FolderMode::Fresh;
  ProgressOutput progress;          ///< a line after evaluations (the CLI's --progress; io/progress.hpp)
  // golden-section (snakesim search)
  std::string key;
  double bracket_lo = 0.0, bracket_hi = 0.0, tol = 1e-3;
  // NLopt (snakesim optimise)
  std::vector<KeyBounds> keys;
  OptimiseMethod method = OptimiseMethod::Bobyqa;
  std::vector<MetricConstraint> constraints;
  int budget = 0;
  unsigned long seed = 1;
};

struct SearchResult {
  std::vector<std::vector<double>> points;  ///< (evaluations) the key values of each case
  std::vector<CaseResult> cases;            ///< (evaluations)
  int best = -1;                            ///< index of the best feasible completed case, -1 if none
  int resumed = 0;
  int failed = 0;                           ///< evaluations that did not complete
  bool bracketed = true;                    ///< golden-section: see GoldenSectionResult
  std::string stop_reason;
};

/// Golden-section search on options.key over [bracket_lo, bracket_hi].
/// Checks the input first (throws InputError: nothing run or written); a
/// key the schema reads as an integer is refused (the search picks
/// fractional points).
/// Writes DIR/runs.csv, DIR/search.json and DIR/best.yaml.
SearchResult runGoldenSectionSearch(const std::string& scenario_file, const SearchOptions& options);

/// An NLopt method over options.keys. Checks the input first (throws
/// InputError; integer keys are refused, as by the golden-section search).
/// Writes DIR/runs.csv, DIR/optimise.json and DIR/best.yaml.
SearchResult runOptimisation(const std::string& scenario_file, const SearchOptions& options);

}  // namespace snakesim

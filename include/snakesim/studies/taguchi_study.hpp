#pragma once
/// A Taguchi study over scenario keys (paper 002 sec. III): the factors on
/// the columns of an orthogonal array (studies/orthogonal_array.hpp), one
/// case per distinct parameter set through runStudyCases (resumable, bitwise
/// the same for any --jobs; a run with the parameter set of an earlier run
/// reuses its case and is not simulated again), then S/N ratios, main
/// effects, ANOVA on the S/N and on the raw response over the distinct cases
/// (studies/taguchi.hpp; deterministic repeats are not replicates), the
/// additive-model optimum and its confirmation run. Files in DIR: design.csv, runs.csv, anova.csv,
/// main_effects.csv, optimum.json (docs/studies.md).
#include <optional>
#include <string>
#include <vector>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/study_table.hpp"
#include "snakesim/studies/sweep.hpp"
#include "snakesim/studies/taguchi.hpp"

namespace snakesim {

/// One factor: a scenario key and its levels (each a YAML value as text).
struct TaguchiFactor {
  std::string key;
  std::vector<std::string> values;
};

/// Parses "key.path=v1,v2,..." (or key.path=[v1, v2, ...]); numbers are
/// normalised to their shortest text. Throws InputError (file "--factor")
/// when malformed, with one level, more than 4 levels, or a level twice.
TaguchiFactor parseFactor(const std::string& text);

struct TaguchiOptions {
  std::vector<Override> overrides;     ///< --set, applied before the factor levels
  std::vector<TaguchiFactor> factors;  ///< in the order they take the array's columns
  std::string array;                   ///< --array name; "" = the smallest that holds the factors
  std::vector<std::string> pool;       ///< --pool: factor keys pooled into the ANOVA error (Taguchi pooling)
  std::string response;                ///< a metric name (metricNames())
  SnGoal goal = SnGoal::Smaller;
  std::optional<double> target;        ///< nominal-the-best target (required for Nominal)
  std::string out_dir;                 ///< "" = write nothing
  int jobs = 0;
  ProgressOutput progress;  ///< progress on stderr (the CLI's --progress; io/progress.hpp)
  FolderMode folder_mode = FolderMode::Fresh;
};

struct TaguchiResult {
  OrthogonalArray array;
  std::vector<int> columns;            ///< (factors) 0-based array column of each factor
  TaguchiDesign design;                ///< the runs' factor levels and the distinct cases
  StudyRun run;                        ///< the simulated cases (one per distinct parameter set)
  std::vector<double> response, sn;    ///< (cases) the response and its S/N (dB); empty if a case failed
  std::vector<MainEffect> effects;
  AnovaTable anova_sn, anova_response;
  TaguchiPrediction prediction;
  CaseResult confirmation;             ///< the optimum run
  double confirmed_response = 0.0, confirmed_sn = 0.0;
  bool analysed = false;               ///< false when a run did not complete (no ANOVA then)
  std::string analysis_note;           ///< why there is no analysis, when analysed is false
};

/// Checks everything (throws InputError before any run), runs the design,
/// analyses it, runs the confirmation, and writes the files when out_dir is
/// set. Throws StudyInterrupted after writing what finished when a signal
/// stopped it.
TaguchiResult runTaguchi(const std::string& scenario_file, const TaguchiOptions& options);

}  // namespace snakesim

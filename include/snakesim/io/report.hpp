#pragma once
/// The HTML report: one self-contained file DIR/report.html (scripts, styles
/// and data inlined; nothing is fetched when it is opened) that animates a run
/// and plots it, or plots a sweep's metrics against its swept parameters.
///
/// The page itself is a template bundled from report/src/ at build time (see
/// report/CMakeLists.txt) and compiled into the library; these functions read
/// the output files described in docs/output_formats.md, decimate them for
/// display and inline them into that template as JSON.
///
/// The data sit in <script type="application/json" id="snakesim-data">:
/// {"kind": "run", "summary": <summary.json>, "trajectory": {"file_rows",
/// "columns", "t_first", "t_last", "plot": {"decimation", "time", "series"},
/// "anim": {"time", "series"}, "path": {"time", "series"}}, "notes"} or
/// {"kind": "sweep", "sweep": <sweep.json>, "results": {"columns", "rows"},
/// "cases": [{"case", "report"}], "notes"} or {"kind": "taguchi", "study":
/// <study.json>, "design", "runs", "anova", "main_effects" (each a CSV file
/// as {"columns", "rows"}, null when missing), "optimum": <optimum.json>,
/// "notes"} or {"kind": "search", "study", "runs", "summary": <search.json or
/// optimise.json>, "best_yaml", "notes"}. Each series is a string
/// "f32:<base64>" of little-endian float32 values ("f64:" for times; NaN for
/// missing), e.g. numpy.frombuffer(base64.b64decode(s[4:]), "<f4").
#include <stdexcept>
#include <string>

namespace snakesim {

/// A run's trajectory.csv that was cut short or damaged (a row with another
/// number of fields than the header, no newline at the end, or fewer rows
/// than summary.json's trajectory_rows): what() is "FILE:LINE: what". The
/// report is not written; the command line exits 2 (bad input).
class TruncatedFile : public std::runtime_error {
 public:
  TruncatedFile(const std::string& file, int line, const std::string& what)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + what), file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

/// Writes DIR/report.html for a run directory (DIR/summary.json, and
/// DIR/trajectory.csv when present). Columns are looked up by name, so extra
/// or missing optional columns are fine. Long trajectories are decimated for
/// display: plotted series keep the minimum and maximum of every bucket of
/// rows (so peaks survive), the animation keeps evenly spaced frames; the
/// total stays a few MB however long the run. A summary with
/// "completed": false gives a report that says so at the top.
/// Throws std::runtime_error naming the file when a file is missing or bad,
/// TruncatedFile when trajectory.csv is cut short.
void writeRunReport(const std::string& dir);

/// Writes DIR/report.html for a sweep directory (DIR/results.csv and
/// DIR/sweep.json): every metric against every swept parameter, heat maps for
/// two-parameter grids, the best case marked, and links to the per-case
/// reports. Kept cases (DIR/cases/case_NNNN/summary.json) get their own
/// report.html first, unless an up-to-date one is already there.
/// Throws std::runtime_error naming the file when a file is missing or bad.
void writeSweepReport(const std::string& dir);

/// Writes DIR/report.html for a Taguchi study (DIR/study.json of kind
/// "taguchi", DIR/runs.csv; design.csv, anova.csv, main_effects.csv and
/// optimum.json when the analysis was written): main-effect plots of the
/// mean S/N and of the mean response per level (one panel per factor), the
/// ANOVA tables with the pooled error named, the optimum (predicted against
/// the confirmation run) and the runs. Throws std::runtime_error naming the
/// file when study.json or runs.csv is missing or bad.
void writeTaguchiReport(const std::string& dir);

/// Writes DIR/report.html for a search or optimise study (DIR/study.json of
/// kind "search" or "optimise", DIR/runs.csv, DIR/search.json or
/// optimise.json): the objective against the evaluation (with the best so
/// far), the objective against each key, the best point and the table of
/// evaluations. Throws std::runtime_error naming a missing or bad file.
void writeSearchReport(const std::string& dir);

/// Writes DIR/report.html for a convergence study (DIR/study.json of kind
/// "convergence", DIR/runs.csv, DIR/convergence.json): each metric's
/// relative difference to the reference against the step or tolerance
/// (log10 of both, with the tolerance drawn), each metric's value against
/// the setting, and the table of rungs (cost, verdict, failure). Throws
/// std::runtime_error naming a missing or bad file.
void writeConvergenceReport(const std::string& dir);

/// Writes DIR/report.html for a run (DIR/summary.json), a sweep
/// (DIR/results.csv + DIR/sweep.json) or a taguchi, search or optimise study
/// (DIR/study.json naming its kind), whichever DIR holds. Throws
/// std::runtime_error naming the missing file(s) when it is none of them.
void writeReport(const std::string& dir);

}  // namespace snakesim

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
/// "cases": [{"case", "report"}], "notes"}. Each series is a string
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

/// Writes DIR/report.html for a run (DIR/summary.json) or a sweep
/// (DIR/results.csv + DIR/sweep.json), whichever DIR holds. Throws
/// std::runtime_error naming the missing file(s) when it is neither.
void writeReport(const std::string& dir);

}  // namespace snakesim

#pragma once
/// Progress of a long job (a run, a study) on stderr, as `--progress` asks
/// (docs/studies.md, "Progress"):
///  - never: nothing;
///  - auto (the default): on a terminal, one line redrawn in place; when
///    stderr is not a terminal (a file, a pipe, nohup), a plain line every
///    interval of wall time (10 s; `--progress-interval`) and the last state
///    when the job ends, if a line was printed before (a short job stays
///    quiet in a log);
///  - always: plain lines at the interval wherever stderr goes, and always
///    one at the start and one at the end.
#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

namespace snakesim {

enum class ProgressMode { Auto, Always, Never };
/// "auto", "always", "never"; nullopt for another name.
std::optional<ProgressMode> progressModeByName(const std::string& name);

/// The seconds between plain progress lines unless --progress-interval says otherwise.
constexpr double kDefaultProgressIntervalS = 10.0;

/// How a job shows its progress.
struct ProgressOutput {
  enum class Style { None, Terminal, Lines };
  Style style = Style::None;
  double interval_s = kDefaultProgressIntervalS;  ///< Lines: wall time between lines (s)
  bool ends = false;                              ///< Lines: also a line at the start and at the end
  /// Also called, if set, with the share of a study's cases done (0..1]
  /// each time the line is looked at (every 0.25 s at most), the last call
  /// exactly 1.0 once every case has finished (none when a signal stopped
  /// the study); from the thread that runs the study (the Python callback).
  /// An exception from it stops new cases; it is rethrown once the running
  /// ones have finished.
  std::function<void(double)> fraction;
  bool enabled() const { return style != Style::None || static_cast<bool>(fraction); }
};

/// The output for a mode, given whether stderr is a terminal; interval_s > 0.
ProgressOutput progressOutput(ProgressMode mode, double interval_s, bool stderr_is_terminal);

/// Writes one job's progress in its style. One thread calls it.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(ProgressOutput output, std::FILE* to = stderr);
  /// The job's state now (one line of text, no line break): redrawn on a
  /// terminal; in Lines style printed when the interval has passed since the
  /// last line (the first call too, with `ends`).
  void update(const std::string& text);
  /// The job has ended in state `text`: in Lines style its last line (when
  /// a line was printed before, or with `ends`, and it is not the line
  /// printed last); on a terminal the last state is kept on its line
  /// (clear = false; printed even when no update was) or the line is wiped
  /// (clear = true). Later calls do nothing.
  void finish(const std::string& text, bool clear = false);

 private:
  void print(const std::string& text);
  ProgressOutput out_;
  std::FILE* to_;
  std::chrono::steady_clock::time_point last_;
  size_t shown_ = 0;  // terminal: length of the line on screen
  std::string last_text_;  // the line printed last
  bool printed_ = false, finished_ = false;
};

/// Seconds as "M:SS" or "H:MM:SS".
std::string clockText(double seconds);

}  // namespace snakesim

#pragma once
/// The output folder of a study (sweep, taguchi, search, optimise) and its
/// table, written so that a study loses nothing:
///  - DIR/journal.csv gets each finished case as one line the moment it
///    finishes (appended, then fsync), in the order cases finish, with its
///    wall time. A study killed by SIGKILL loses only the cases in flight.
///  - DIR/<table> (results.csv or runs.csv) and DIR/timings.csv are made from
///    the journal, sorted by case index, so the table is bitwise the same
///    whatever --jobs (or the number of MPI ranks) was; wall times live only
///    in timings.csv and journal.csv.
///  - DIR/study.json says what the study is (kind, scenario text, the
///    study's parameters) and how far it got; --resume compares it, the
///    parameters by value (--set run.duration=12 and 12.0, [1,2] and
///    [1.0,2.0] are the same study). While the study runs it says
///    "running" and names its process; a study whose process is gone reads
///    "interrupted" (studyStatus), and one whose process still runs on this
///    host is not resumed or forced.
/// A used folder (one that exists and is not empty) is refused unless the
/// study resumes (the same study) or is forced (the study's files are
/// removed first).
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "snakesim/io/study_status.hpp"

namespace snakesim {

/// What to do with an output folder that is already used.
enum class FolderMode {
  Fresh,   ///< refuse a used folder
  Resume,  ///< continue the same study there (refuse another study)
  Force    ///< remove the study files there and start over
};

/// What makes two studies the same for --resume.
struct StudyIdentity {
  std::string kind;                   ///< "sweep", "taguchi", "search", "optimise"
  std::string scenario_file;          ///< as given (not compared: the text is)
  std::string scenario_text;          ///< the file's bytes
  nlohmann::ordered_json parameters;  ///< --set values, grid, factors, method, ... (compared)
};

/// Reads a file's bytes; throws InputError(path, 0, "", ...) when it cannot.
std::string readFileText(const std::string& path);

/// Splits one CSV line (fields quoted as csvField writes them).
std::vector<std::string> splitCsvLine(const std::string& line);

class StudyTable {
 public:
  /// Checks DIR for the mode (throws InputError naming --out, --resume or
  /// --force; nothing is written then), then creates DIR, study.json and the
  /// journal, and reads the cases an earlier run of the same study finished.
  /// `columns` are the table's columns; `owned_files` are the names --force
  /// removes (the table, journal.csv, timings.csv, study.json and cases/ are
  /// always owned).
  StudyTable(const std::string& dir, const std::string& table_name, const std::vector<std::string>& columns,
             const StudyIdentity& identity, FolderMode mode, const std::vector<std::string>& owned_files = {});
  ~StudyTable();
  StudyTable(const StudyTable&) = delete;
  StudyTable& operator=(const StudyTable&) = delete;

  /// True when case `index` is finished (in this run or an earlier one).
  bool has(int index) const;
  /// The fields of a finished case (as in the table); nullptr when not finished.
  const std::vector<std::string>* row(int index) const;
  int finishedCount() const;
  /// Cases read back from an earlier run.
  int resumedCount() const { return resumed_; }

  /// Appends one finished case to the journal (written and fsynced when it
  /// returns). Thread-safe. fields has one entry per column.
  void append(int index, const std::vector<std::string>& fields, double wall_time_s);

  /// Writes the table (sorted by case index) and timings.csv atomically,
  /// and study.json with `status` ("finished", "interrupted", ...) and `extra`.
  void writeTable(const std::string& status, const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());

  const std::string& dir() const { return dir_; }
  std::string path(const std::string& name) const;

 private:
  void writeStudyJson(const std::string& status, const nlohmann::ordered_json& extra);

  std::string dir_, table_name_;
  std::vector<std::string> columns_;
  nlohmann::ordered_json identity_json_;
  std::map<int, std::vector<std::string>> rows_;
  std::map<int, double> wall_;
  int resumed_ = 0;
  int journal_fd_ = -1;
  mutable std::mutex mutex_;
};

/// The identity as JSON (the scenario text by its FNV-1a 64-bit hash).
nlohmann::ordered_json identityJson(const StudyIdentity& identity);

}  // namespace snakesim

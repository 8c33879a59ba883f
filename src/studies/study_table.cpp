#include "snakesim/studies/study_table.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/io/writers.hpp"

namespace snakesim {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

constexpr const char* kJournal = "journal.csv";
constexpr const char* kTimings = "timings.csv";
constexpr const char* kStudyJson = "study.json";

std::string fnv1a64(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string joinCsv(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) line.push_back(',');
    line += csvField(fields[i]);
  }
  return line;
}

// Writes all of `text` to fd, then fsync; throws naming the path.
void writeAllSync(int fd, const std::string& text, const std::string& path) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) throw std::runtime_error(fmt::format("cannot sync {}: {}", path, std::strerror(errno)));
}

// A plain scalar that is a finite number (a quoted one is text).
bool yamlNumber(const YAML::Node& n, double& v) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  const std::string& t = n.Scalar();
  if (t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

// Two YAML values are the same setting: numbers by value (12 and 12.0),
// lists and maps entry by entry, other scalars as text.
bool sameYaml(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  if (a.IsScalar()) {
    double x = 0.0, y = 0.0;
    const bool nx = yamlNumber(a, x), ny = yamlNumber(b, y);
    if (nx || ny) return nx && ny && x == y;
    return a.Scalar() == b.Scalar() && a.Tag() == b.Tag();
  }
  if (a.IsSequence()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!sameYaml(a[i], b[i])) return false;
    return true;
  }
  if (a.IsMap()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!it->first.IsScalar()) return false;
      const YAML::Node other = b[it->first.Scalar()];
      if (!other.IsDefined() || !sameYaml(it->second, other)) return false;
    }
    return true;
  }
  return true;  // both null
}

// Two stored parameters are the same setting: texts (--set values, grid and
// factor values) read as YAML and compared by value, arrays and objects
// entry by entry, numbers by value.
bool sameSetting(const ojson& a, const ojson& b) {
  if (a.is_string() && b.is_string()) {
    if (a == b) return true;
    try {
      return sameYaml(YAML::Load(a.get<std::string>()), YAML::Load(b.get<std::string>()));
    } catch (const YAML::Exception&) {
      return false;
    }
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!sameSetting(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object() && b.is_object()) {
    if (a.size() != b.size()) return false;
    for (const auto& [key, value] : a.items())
      if (!b.contains(key) || !sameSetting(value, b[key])) return false;
    return true;
  }
  return a == b;  // numbers (12 == 12.0), booleans, null
}

// The first part of two identities that differs, for the --resume message.
std::string firstDifference(const ojson& was, const ojson& now) {
  if (was.value("kind", "") != now.value("kind", ""))
    return fmt::format("it is a {} study, this is a {} study", was.value("kind", "?"), now.value("kind", "?"));
  if (was.value("scenario_fnv1a64", "") != now.value("scenario_fnv1a64", ""))
    return fmt::format("the scenario file's text differs (was {}, now {})", was.value("scenario_file", "?"),
                       now.value("scenario_file", "?"));
  const ojson& pw = was.contains("parameters") ? was["parameters"] : ojson::object();
  const ojson& pn = now["parameters"];
  for (const auto& [key, value] : pn.items())
    if (!pw.contains(key) || !sameSetting(pw[key], value))
      return fmt::format("{} differs (was {}, now {})", key, pw.contains(key) ? pw[key].dump() : "absent", value.dump());
  for (const auto& [key, value] : pw.items())
    if (!pn.contains(key)) return fmt::format("{} differs (was {}, now absent)", key, value.dump());
  return "";
}

// The study a used folder holds, for the messages: "a sweep study, interrupted: ...".
std::string heldStudy(const ojson& study) {
  const StudyStatus st = studyStatus(study);
  const ojson id = study.is_object() ? study.value("identity", ojson::object()) : ojson::object();
  std::string text = fmt::format("a {} study, {}", id.is_object() ? id.value("kind", "?") : "?", st.status);
  if (!st.why.empty()) text += ": " + st.why;
  return text;
}

}  // namespace

ojson identityJson(const StudyIdentity& identity) {
  ojson j = ojson::object();
  j["kind"] = identity.kind;
  j["scenario_file"] = identity.scenario_file;
  j["scenario_fnv1a64"] = fnv1a64(identity.scenario_text);
  j["parameters"] = identity.parameters.is_null() ? ojson::object() : identity.parameters;
  return j;
}

std::string readFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || fs::is_directory(path)) throw InputError(path, 0, "", "cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back().push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back().push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back().push_back(c);
    }
  }
  return fields;
}

StudyTable::StudyTable(const std::string& dir, const std::string& table_name, const std::vector<std::string>& columns,
                       const StudyIdentity& identity, FolderMode mode, const std::vector<std::string>& owned_files)
    : dir_(dir), table_name_(table_name), columns_(columns), identity_json_(identityJson(identity)) {
  const fs::path d(dir);
  std::error_code ec;
  if (dir.empty()) throw InputError("--out", 0, "", "the output folder must not be empty text");
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw InputError("--out", 0, dir, "is a file, not a folder");
  const bool used = fs::is_directory(d, ec) && !fs::is_empty(d, ec);
  std::vector<std::string> journal_header = {"case_index"};
  journal_header.insert(journal_header.end(), columns.begin(), columns.end());
  journal_header.push_back("wall_time_s");
  const std::string header_line = joinCsv(journal_header);
  const fs::path journal_path = d / kJournal;

  // the study the folder holds, as it stands now (null when there is none or it cannot be read)
  ojson held;
  if (used && fs::exists(d / kStudyJson)) {
    try {
      held = ojson::parse(readFileText((d / kStudyJson).string()));
    } catch (const nlohmann::json::exception&) {
      held = ojson();
    }
  }
  if (used && mode == FolderMode::Fresh)
    throw InputError("--out", 0, dir,
                     fmt::format("is a used output folder{}; give --resume to continue the study there or --force to "
                                 "start over",
                                 held.is_object() ? " (" + heldStudy(held) + ")" : ""));
  // a study whose process still runs here is not taken over (two writers of one journal)
  if (used && mode != FolderMode::Fresh && held.is_object()) {
    const StudyStatus st = studyStatus(held);
    if (st.alive)
      throw InputError(mode == FolderMode::Resume ? "--resume" : "--force", 0, dir,
                       fmt::format("holds a study that is still running ({}); wait for it to end or stop it first",
                                   st.why));
  }
  size_t keep_bytes = 0;  // the journal's complete lines, when resuming
  if (used && mode == FolderMode::Resume) {
    if (!fs::exists(d / kStudyJson))
      throw InputError("--resume", 0, dir, "holds no study.json: it is not the folder of a study");
    ojson was;
    try {
      was = ojson::parse(readFileText((d / kStudyJson).string()));
    } catch (const nlohmann::json::exception& e) {
      throw InputError("--resume", 0, dir, fmt::format("study.json cannot be read: {}", e.what()));
    }
    const std::string diff = firstDifference(was.value("identity", ojson::object()), identity_json_);
    if (!diff.empty())
      throw InputError("--resume", 0, dir, fmt::format("holds another study: {}; use another --out or --force", diff));
    if (fs::exists(journal_path)) {
      const std::string text = readFileText(journal_path.string());
      size_t pos = 0;
      bool header_seen = false;
      while (pos < text.size()) {
        const size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) break;  // a line cut by a kill: dropped
        const std::string line = text.substr(pos, nl - pos);
        if (!header_seen) {
          if (line != header_line)
            throw InputError("--resume", 0, dir, "journal.csv has other columns than this study's; use --force");
          header_seen = true;
        } else {
          const auto f = splitCsvLine(line);
          if (f.size() != journal_header.size()) break;  // a torn line: it and what follows are dropped
          char* end = nullptr;
          const long index = std::strtol(f[0].c_str(), &end, 10);
          if (end == f[0].c_str() || *end != '\0' || index < 0) break;
          rows_[static_cast<int>(index)] = std::vector<std::string>(f.begin() + 1, f.end() - 1);
          wall_[static_cast<int>(index)] = std::strtod(f.back().c_str(), nullptr);
        }
        pos = nl + 1;
        keep_bytes = pos;
      }
    }
    resumed_ = static_cast<int>(rows_.size());
  }
  if (used && mode == FolderMode::Force) {
    std::vector<std::string> owned = {table_name, kJournal, kTimings, kStudyJson, "cases"};
    owned.insert(owned.end(), owned_files.begin(), owned_files.end());
    for (const auto& name : owned) fs::remove_all(d / name, ec);
  }

  // the folder, study.json and the journal exist before any case runs
  writeStudyJson("running", ojson::object());
  const bool fresh_journal = keep_bytes == 0;
  if (fresh_journal) fs::remove(journal_path, ec);
  journal_fd_ = ::open(journal_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (journal_fd_ < 0)
    throw std::runtime_error(fmt::format("cannot open {}: {}", journal_path.string(), std::strerror(errno)));
  if (fresh_journal) {
    writeAllSync(journal_fd_, header_line + "\n", journal_path.string());
  } else if (::ftruncate(journal_fd_, static_cast<off_t>(keep_bytes)) != 0) {
    throw std::runtime_error(fmt::format("cannot truncate {}: {}", journal_path.string(), std::strerror(errno)));
  }
}

StudyTable::~StudyTable() {
  if (journal_fd_ >= 0) ::close(journal_fd_);
}

std::string StudyTable::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

bool StudyTable::has(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rows_.count(index) > 0;
}

const std::vector<std::string>* StudyTable::row(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = rows_.find(index);
  return it == rows_.end() ? nullptr : &it->second;
}

int StudyTable::finishedCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(rows_.size());
}

void StudyTable::append(int index, const std::vector<std::string>& fields, double wall_time_s) {
  if (fields.size() != columns_.size())
    throw std::logic_error(fmt::format("study table: {} fields for {} columns", fields.size(), columns_.size()));
  std::vector<std::string> line = {std::to_string(index)};
  line.insert(line.end(), fields.begin(), fields.end());
  line.push_back(formatNumber(wall_time_s));
  const std::string text = joinCsv(line) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  writeAllSync(journal_fd_, text, path(kJournal));
  rows_[index] = fields;
  wall_[index] = wall_time_s;
}

void StudyTable::writeTable(const std::string& status, const ojson& extra) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string table = joinCsv(columns_) + "\n";
  std::string timings = "case_index,wall_time_s\n";
  for (const auto& [index, fields] : rows_) {
    table += joinCsv(fields) + "\n";
    timings += fmt::format("{},{}\n", index, formatNumber(wall_.at(index)));
  }
  writeFileAtomic(path(table_name_), table);
  writeFileAtomic(path(kTimings), timings);
  writeStudyJson(status, extra);
}

void StudyTable::writeStudyJson(const std::string& status, const ojson& extra) {
  ojson j = ojson::object();
  j["snakesim_version"] = snakesimVersion();
  j["status"] = status;
  j["identity"] = identity_json_;
  j["table"] = table_name_;
  j["finished_cases"] = rows_.size();
  // while it runs: the process, so that a reader can tell a killed study (studyStatus)
  if (status == "running") j["process"] = currentProcessJson();
  for (const auto& [key, value] : extra.items()) j[key] = value;
  writeFileAtomic(path(kStudyJson), j.dump(2) + "\n");
}

}  // namespace snakesim

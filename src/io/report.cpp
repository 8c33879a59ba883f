#include "snakesim/io/report.hpp"

#include "snakesim/io/writers.hpp"
#include "snakesim/io/study_status.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace snakesim {
namespace detail {
/// The bundled page (report/src via report/build.mjs), generated at build time
/// into report_template.cpp.
std::string_view reportTemplate();
}  // namespace detail

namespace {

namespace fs = std::filesystem;
/// Ordered, so that the page lists metrics in the order summary.json has them.
using json = nlohmann::ordered_json;

/// Numbers plotted in one run report, all series together; fixes the number of
/// min/max buckets per series (so 200 links still fit the size budget).
constexpr size_t kPlotValueBudget = 1'000'000;
/// Buckets per plotted series (two points each) at most and at least.
constexpr size_t kPlotBucketsMax = 2000;
constexpr size_t kPlotBucketsMin = 300;
/// Numbers in the animation frames at most, all columns together.
constexpr size_t kAnimValueBudget = 600'000;
/// Animation frames per second of simulated time at most (the page
/// interpolates between frames).
constexpr double kAnimFramesPerSecond = 60.0;
/// Points of the CoM path plot at most.
constexpr size_t kPathPointsMax = 4000;
/// Significant digits of the first and last times in the page.
constexpr int kTimeDigits = 9;
/// Markers in the template that the data and the title replace.
constexpr std::string_view kDataMarker = "@SNAKESIM_DATA@";
constexpr std::string_view kTitleMarker = "@SNAKESIM_TITLE@";

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("report: cannot read " + path.string());
  in.seekg(0, std::ios::end);
  const auto size = static_cast<size_t>(in.tellg());
  in.seekg(0, std::ios::beg);
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw std::runtime_error("report: cannot read " + path.string());
  return text;
}

json readJson(const fs::path& path) {
  const std::string text = readFile(path);
  try {
    return json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    throw std::runtime_error("report: " + path.string() + ": not valid JSON: " + e.what());
  }
}

// Writes next to the target (unique temporary name, fsync) and renames, so a
// reader never sees half a file: the one atomic writer of io/writers.hpp.
void writeFileAtomic(const fs::path& path, const std::string& content) {
  snakesim::writeFileAtomic(path.string(), content);
}

// ---------------------------------------------------------------------------
// JSON text of numbers, written by hand: a long trajectory has millions.

void appendNumber(std::string& out, double v, int digits) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  out.append(buf, res.ptr);
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

void appendBase64(std::string& out, const unsigned char* bytes, size_t n) {
  out.reserve(out.size() + 4 * ((n + 2) / 3));
  size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const unsigned v = (unsigned{bytes[i]} << 16) | (unsigned{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += kBase64[v & 63];
  }
  if (i < n) {
    const unsigned v = (unsigned{bytes[i]} << 16) | (i + 1 < n ? unsigned{bytes[i + 1]} << 8 : 0u);
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += i + 1 < n ? kBase64[(v >> 6) & 63] : '=';
    out += '=';
  }
}

/// A series as the JSON string "f32:<base64 of little-endian float32>" (or
/// "f64:" for times): about half the size of decimal text, and decoded by
/// the page much faster than JSON numbers. NaN marks a missing value.
void appendPacked(std::string& out, const std::vector<double>& values, bool f64) {
  static_assert(std::endian::native == std::endian::little, "packed series are little-endian");
  std::vector<unsigned char> bytes(values.size() * (f64 ? 8 : 4));
  for (size_t i = 0; i < values.size(); ++i) {
    if (f64) {
      std::memcpy(bytes.data() + 8 * i, &values[i], 8);
    } else {
      const float f = static_cast<float>(values[i]);
      std::memcpy(bytes.data() + 4 * i, &f, 4);
    }
  }
  out += f64 ? "\"f64:" : "\"f32:";
  appendBase64(out, bytes.data(), bytes.size());
  out += '"';
}

/// JSON text; bytes that are not UTF-8 become U+FFFD instead of failing.
std::string dumpJson(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void appendString(std::string& out, const std::string& s) { out += dumpJson(json(s)); }

/// {"name": "f32:...", ...} in the given order.
void appendSeriesObject(std::string& out, const std::vector<std::string>& names,
                        const std::vector<std::vector<double>>& values) {
  out += '{';
  for (size_t c = 0; c < names.size(); ++c) {
    if (c) out += ',';
    appendString(out, names[c]);
    out += ':';
    appendPacked(out, values[c], false);
  }
  out += '}';
}

// ---------------------------------------------------------------------------
// CSV: one header row of names, then rows of numbers.

std::string_view trimField(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string> splitHeader(std::string_view line) {
  std::vector<std::string> names;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    names.emplace_back(trimField(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return names;
}

/// A number field; "" or anything that is not a number is NaN.
double parseNumber(std::string_view s) {
  s = trimField(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = std::numeric_limits<double>::quiet_NaN();
  if (s.empty()) return v;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    if (s == "true" || s == "True") return 1.0;
    if (s == "false" || s == "False") return 0.0;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return v;
}

/// Lines of a text, skipping empty ones.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      const char* begin = text_.data() + pos_;
      const void* nl = std::memchr(begin, '\n', text_.size() - pos_);
      const size_t len = nl ? static_cast<size_t>(static_cast<const char*>(nl) - begin) : text_.size() - pos_;
      pos_ += len + 1;
      line = std::string_view(begin, len);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (!line.empty()) return true;
    }
    return false;
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
};

/// Lines of a file read in blocks, skipping empty ones: memory stays at about
/// one block however big the file. A line is valid until the next call.
class FileLines {
 public:
  explicit FileLines(const fs::path& path) : in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error("report: cannot read " + path.string());
  }
  bool next(std::string_view& line) {
    while (true) {
      const size_t nl = buf_.find('\n', pos_);
      if (nl != std::string::npos || eof_) {
        const size_t end = nl != std::string::npos ? nl : buf_.size();
        if (pos_ >= buf_.size()) return false;
        line = std::string_view(buf_).substr(pos_, end - pos_);
        terminated_ = nl != std::string::npos;
        ++line_no_;
        pos_ = end + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (!line.empty()) return true;
        continue;
      }
      // Keep the partial line, append the next block.
      buf_.erase(0, pos_);
      pos_ = 0;
      const size_t kept = buf_.size();
      buf_.resize(kept + kBlock);
      in_.read(buf_.data() + kept, static_cast<std::streamsize>(kBlock));
      const auto got = static_cast<size_t>(in_.gcount());
      buf_.resize(kept + got);
      if (got < kBlock) eof_ = true;
    }
  }

 private:
  static constexpr size_t kBlock = 8u << 20;
  std::ifstream in_;
  bool terminated_ = true;
  size_t line_no_ = 0;

 public:
  /// Whether the line last returned ended with a newline (a cut file's last line does not).
  bool terminated() const { return terminated_; }
  /// 1-based number in the file of the line last returned (empty lines count).
  size_t lineNumber() const { return line_no_; }

 private:
  std::string buf_;
  size_t pos_ = 0;
  bool eof_ = false;
};

/// Splits a data row into row (size of the header; missing fields are NaN).
void parseRow(std::string_view line, std::vector<double>& row) {
  size_t start = 0;
  for (size_t c = 0; c < row.size(); ++c) {
    if (start > line.size()) {
      row[c] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) comma = line.size();
    row[c] = parseNumber(line.substr(start, comma - start));
    start = comma + 1;
  }
}

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// ---------------------------------------------------------------------------
// Trajectory digest: what of trajectory.csv goes into the page.

/// Min/max-preserving decimation of many series on a shared time axis: rows
/// are split into `buckets` runs of consecutive rows; each bucket gives two
/// points at its first and last time carrying each series' minimum and
/// maximum, in the order they occurred. Extremes are kept exactly; their time
/// is off by at most one bucket (1/buckets of the run).
class MinMaxDecimator {
 public:
  MinMaxDecimator(size_t series, size_t rows, size_t buckets)
      : rows_(rows), buckets_(std::max<size_t>(buckets, 1)), values_(series), lo_(series), hi_(series),
        ilo_(series), ihi_(series) {
    passthrough_ = rows <= 2 * buckets_;
    reset();
  }
  bool decimated() const { return !passthrough_; }

  /// Feeds row r (0-based, in order) at time t with one value per series.
  void add(size_t r, double t, const std::vector<double>& v) {
    if (passthrough_) {
      time_.push_back(t);
      for (size_t s = 0; s < v.size(); ++s) values_[s].push_back(v[s]);
      return;
    }
    const size_t b = static_cast<size_t>((static_cast<std::uint64_t>(r) * buckets_) / rows_);
    if (b != bucket_ && count_ > 0) flush();
    bucket_ = b;
    if (count_ == 0) t_first_ = t;
    t_last_ = t;
    for (size_t s = 0; s < v.size(); ++s) {
      const double x = v[s];
      if (std::isnan(x)) continue;
      if (std::isnan(lo_[s]) || x < lo_[s]) lo_[s] = x, ilo_[s] = r;
      if (std::isnan(hi_[s]) || x > hi_[s]) hi_[s] = x, ihi_[s] = r;
    }
    ++count_;
  }
  void finish() {
    if (!passthrough_ && count_ > 0) flush();
  }
  const std::vector<double>& time() const { return time_; }
  const std::vector<std::vector<double>>& values() const { return values_; }

 private:
  void reset() {
    count_ = 0;
    std::fill(lo_.begin(), lo_.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(hi_.begin(), hi_.end(), std::numeric_limits<double>::quiet_NaN());
  }
  // Emit the bucket's two points: (t_first, first extreme), (t_last, second).
  void flush() {
    time_.push_back(t_first_);
    time_.push_back(t_last_);
    for (size_t s = 0; s < values_.size(); ++s) {
      const bool min_first = ilo_[s] <= ihi_[s];
      values_[s].push_back(min_first ? lo_[s] : hi_[s]);
      values_[s].push_back(min_first ? hi_[s] : lo_[s]);
    }
    reset();
  }

  size_t rows_, buckets_;
  bool passthrough_ = false;
  size_t bucket_ = 0, count_ = 0;
  double t_first_ = 0.0, t_last_ = 0.0;
  std::vector<double> time_;
  std::vector<std::vector<double>> values_;
  std::vector<double> lo_, hi_;
  std::vector<size_t> ilo_, ihi_;
};

/// Picks `count` evenly spaced rows out of `rows` (first and last included)
/// and keeps the chosen columns of them.
class RowSampler {
 public:
  RowSampler(std::vector<int> columns, size_t rows, size_t count)
      : columns_(std::move(columns)), rows_(rows), count_(std::min(rows, std::max<size_t>(count, 2))),
        values_(columns_.size()) {
    for (auto& v : values_) v.reserve(count_);
  }
  void add(size_t r, const std::vector<double>& row) {
    if (next_ >= count_ || r != target()) return;
    for (size_t c = 0; c < columns_.size(); ++c) values_[c].push_back(row[columns_[c]]);
    ++next_;
  }
  const std::vector<std::vector<double>>& values() const { return values_; }

 private:
  size_t target() const {
    if (count_ <= 1) return 0;
    return static_cast<size_t>(std::llround(static_cast<double>(next_) * static_cast<double>(rows_ - 1) /
                                            static_cast<double>(count_ - 1)));
  }
  std::vector<int> columns_;
  size_t rows_, count_, next_ = 0;
  std::vector<std::vector<double>> values_;
};

int findColumn(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

/// Columns by 1-based index i for a pattern PREFIX<i>SUFFIX, in index order.
std::vector<int> indexedColumns(const std::vector<std::string>& names, const std::string& prefix,
                                const std::string& suffix) {
  std::vector<std::pair<long, int>> found;
  for (size_t c = 0; c < names.size(); ++c) {
    const std::string& n = names[c];
    if (n.size() <= prefix.size() + suffix.size() || !startsWith(n, prefix)) continue;
    if (n.compare(n.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string mid = n.substr(prefix.size(), n.size() - prefix.size() - suffix.size());
    if (mid.empty() || !std::all_of(mid.begin(), mid.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      continue;
    found.emplace_back(std::stol(mid), static_cast<int>(c));
  }
  std::sort(found.begin(), found.end());
  std::vector<int> cols;
  for (const auto& f : found) cols.push_back(f.second);
  return cols;
}

/// The JSON text of the "trajectory" entry of a run page, from trajectory.csv
/// (read twice, in blocks: once to count rows, once to digest them).
/// extra_anim: further columns the animation needs (the colour columns of
/// summary.json's drawn_lines).
std::string trajectoryJson(const fs::path& csv_path, long expected_rows, const std::vector<std::string>& extra_anim) {
  // First pass: header, number of rows, first and last row; a file that was
  // cut short (a row with too few fields, no newline at the end, fewer rows
  // than summary.json counts) is refused: TruncatedFile.
  std::vector<std::string> names;
  size_t rows = 0;
  std::string first_line, last_line;
  {
    FileLines lines(csv_path);
    std::string_view line;
    if (!lines.next(line)) throw std::runtime_error("report: " + csv_path.string() + ": empty file (no header)");
    names = splitHeader(line);
    size_t last_no = lines.lineNumber();
    bool terminated = lines.terminated();
    while (lines.next(line)) {
      const size_t fields = static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1;
      if (fields != names.size())
        throw TruncatedFile(csv_path.string(), static_cast<int>(lines.lineNumber()),
                            std::to_string(fields) + " fields where the header has " + std::to_string(names.size()) +
                                " (the file is cut short or damaged)");
      if (rows == 0) first_line = line;
      ++rows;
      last_line.assign(line);
      last_no = lines.lineNumber();
      terminated = lines.terminated();
    }
    if (!terminated)
      throw TruncatedFile(csv_path.string(), static_cast<int>(last_no),
                          "the last line has no newline (the file is cut short)");
    if (expected_rows >= 0 && rows != static_cast<size_t>(expected_rows))
      throw TruncatedFile(csv_path.string(), static_cast<int>(last_no),
                          std::to_string(rows) + " rows where summary.json has trajectory_rows " +
                              std::to_string(expected_rows) + " (the file is cut short or from another run)");
  }
  const int c_time = findColumn(names, "time_s");
  if (c_time < 0) throw std::runtime_error("report: " + csv_path.string() + ": no time_s column");

  // Plotted series: everything but poses, rates and per-contact-point columns.
  static const std::regex kContactPoint("^contact_[0-9]+_.*");
  std::vector<std::string> plot_names;
  std::vector<int> plot_cols;
  for (size_t c = 0; c < names.size(); ++c) {
    const std::string& n = names[c];
    if (static_cast<int>(c) == c_time || startsWith(n, "base_") || startsWith(n, "phi_dot_") ||
        startsWith(n, "com_") || std::regex_match(n, kContactPoint))
      continue;
    plot_names.push_back(n);
    plot_cols.push_back(static_cast<int>(c));
  }
  // Derived series: running mean of the forward velocity (from t = 0, by the
  // trapezoidal rule) and net joint power sum_i tau_i phi_dot_i.
  const int c_vfwd = findColumn(names, "forward_velocity_m_per_s");
  const std::vector<int> c_tau = indexedColumns(names, "tau_", "_Nm");
  const std::vector<int> c_phidot = indexedColumns(names, "phi_dot_", "_rad_per_s");
  const bool has_net_power = !c_tau.empty() && c_tau.size() == c_phidot.size();
  const bool has_abs_power = findColumn(names, "power_abs_W") >= 0;
  if (c_vfwd >= 0) plot_names.push_back("forward_velocity_running_mean_m_per_s");
  if (has_net_power) plot_names.push_back("power_net_W");
  if (has_net_power && !has_abs_power) plot_names.push_back("power_abs_W");

  // Animation frames: pose, joint angles, CoM and contact points.
  std::vector<std::string> anim_names;
  std::vector<int> anim_cols;
  for (size_t c = 0; c < names.size(); ++c) {
    const std::string& n = names[c];
    if (static_cast<int>(c) == c_time || n == "base_x_m" || n == "base_y_m" || n == "base_heading_rad" ||
        n == "com_x_m" || n == "com_y_m" ||
        (startsWith(n, "phi_") && !startsWith(n, "phi_dot_") && !startsWith(n, "phi_ref_")) ||
        std::regex_match(n, kContactPoint) ||
        std::find(extra_anim.begin(), extra_anim.end(), n) != extra_anim.end()) {
      anim_names.push_back(n);
      anim_cols.push_back(static_cast<int>(c));
    }
  }
  const int c_comx = findColumn(names, "com_x_m");
  const int c_comy = findColumn(names, "com_y_m");

  const size_t buckets =
      std::clamp(kPlotValueBudget / std::max<size_t>(2 * plot_names.size(), 1), kPlotBucketsMin, kPlotBucketsMax);
  MinMaxDecimator plot(plot_names.size(), rows, buckets);

  // Frame counts are fixed once the first and last times are known.
  std::vector<double> row(names.size());
  double t_first = 0.0, t_last = 0.0;
  if (rows > 0) {
    parseRow(first_line, row);
    t_first = row[c_time];
    parseRow(last_line, row);
    t_last = row[c_time];
  }
  const double span = std::isfinite(t_last - t_first) ? std::max(t_last - t_first, 0.0) : 0.0;
  const size_t frames_wanted = static_cast<size_t>(std::ceil(span * kAnimFramesPerSecond)) + 1;
  const size_t frames_budget = std::max<size_t>(kAnimValueBudget / (anim_cols.size() + 1), 2);
  std::vector<int> anim_sample_cols{c_time};
  anim_sample_cols.insert(anim_sample_cols.end(), anim_cols.begin(), anim_cols.end());
  RowSampler anim(anim_sample_cols, rows, std::min(frames_wanted, frames_budget));
  std::vector<int> path_cols{c_time};
  if (c_comx >= 0 && c_comy >= 0) path_cols.insert(path_cols.end(), {c_comx, c_comy});
  RowSampler path(path_cols, rows, kPathPointsMax);

  // Second pass: every row feeds the decimator and both samplers.
  std::vector<double> plot_row(plot_names.size());
  double v_integral = 0.0, t_prev = 0.0, v_prev = 0.0;
  FileLines lines(csv_path);
  std::string_view line;
  lines.next(line);
  for (size_t r = 0; r < rows && lines.next(line); ++r) {
    parseRow(line, row);
    const double t = row[c_time];
    size_t k = 0;
    for (const int c : plot_cols) plot_row[k++] = row[c];
    if (c_vfwd >= 0) {
      const double v = row[c_vfwd];
      if (r > 0) v_integral += 0.5 * (v + v_prev) * (t - t_prev);
      plot_row[k++] = (r > 0 && t > t_first) ? v_integral / (t - t_first) : v;
      v_prev = v;
    }
    if (has_net_power) {
      double net = 0.0, abs_sum = 0.0;
      for (size_t j = 0; j < c_tau.size(); ++j) {
        const double p = row[c_tau[j]] * row[c_phidot[j]];
        net += p;
        abs_sum += std::abs(p);
      }
      plot_row[k++] = net;
      if (!has_abs_power) plot_row[k++] = abs_sum;
    }
    t_prev = t;
    plot.add(r, t, plot_row);
    anim.add(r, row);
    path.add(r, row);
  }
  plot.finish();

  // Assemble the JSON text.
  std::string out;
  out.reserve(16 << 20);
  out += "{\"file_rows\":" + std::to_string(rows) + ",\"columns\":";
  out += dumpJson(json(names));
  out += ",\"t_first\":";
  appendNumber(out, t_first, kTimeDigits);
  out += ",\"t_last\":";
  appendNumber(out, t_last, kTimeDigits);
  out += ",\"plot\":{\"decimation\":";
  out += plot.decimated() ? "\"minmax\"" : "\"none\"";
  out += ",\"buckets\":" + std::to_string(plot.decimated() ? buckets : 0);
  out += ",\"time\":";
  appendPacked(out, plot.time(), true);
  out += ",\"series\":";
  appendSeriesObject(out, plot_names, plot.values());
  out += "},\"anim\":{\"time\":";
  appendPacked(out, anim.values()[0], true);
  out += ",\"series\":";
  std::vector<std::vector<double>> anim_values(anim.values().begin() + 1, anim.values().end());
  appendSeriesObject(out, anim_names, anim_values);
  out += "},\"path\":{\"time\":";
  appendPacked(out, path.values()[0], true);
  out += ",\"series\":";
  std::vector<std::string> path_names;
  if (path_cols.size() == 3) path_names = {"com_x_m", "com_y_m"};
  std::vector<std::vector<double>> path_values(path.values().begin() + 1, path.values().end());
  appendSeriesObject(out, path_names, path_values);
  out += "}}";
  return out;
}

// ---------------------------------------------------------------------------
// Small tables (a study's CSV files) as JSON.

/// One CSV line split into fields, with the quoting csvField (io/writers.hpp)
/// writes: a field in double quotes may hold commas and doubled quotes.
std::vector<std::string> splitCsvFields(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  return fields;
}

/// A small CSV file as {"columns": [...], "rows": [[...], ...]}: a field that
/// is a number becomes a number (nan: null; inf and -inf stay the text "inf",
/// "-inf", which JSON has no number for), an empty field null, any other
/// field text. Missing fields of a short row are null.
json csvTableJson(const fs::path& path) {
  const std::string text = readFile(path);
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line)) throw std::runtime_error("report: " + path.string() + ": empty file (no header)");
  std::vector<std::string> columns;
  for (const auto& f : splitCsvFields(line)) columns.emplace_back(trimField(f));
  json rows = json::array();
  while (lines.next(line)) {
    const std::vector<std::string> fields = splitCsvFields(line);
    json r = json::array();
    for (size_t c = 0; c < columns.size(); ++c) {
      const std::string_view field = c < fields.size() ? trimField(fields[c]) : std::string_view();
      const double v = parseNumber(field);
      if (std::isinf(v)) r.push_back(v > 0 ? "inf" : "-inf");
      else if (!std::isnan(v) || field == "nan" || field == "NaN") r.push_back(std::isfinite(v) ? json(v) : json());
      else if (field.empty()) r.push_back(nullptr);
      else r.push_back(std::string(field));
    }
    rows.push_back(std::move(r));
  }
  return json{{"columns", columns}, {"rows", rows}};
}

/// The table of `name` in a study folder, or null with a note when the file
/// is not there (a study that stopped before writing it).
json optionalTable(const fs::path& root, const std::string& name, const std::string& missing,
                   std::vector<std::string>& notes) {
  if (!fs::exists(root / name)) {
    notes.push_back(name + " not found: " + missing);
    return nullptr;
  }
  return csvTableJson(root / name);
}

/// The kind of study a folder holds (study.json "identity.kind"), "" when it
/// has no readable study.json.
std::string studyKind(const fs::path& root) {
  const fs::path path = root / "study.json";
  if (!fs::exists(path)) return "";
  try {
    const json j = readJson(path);
    const json* kind = nullptr;
    if (j.is_object() && j.contains("identity") && j["identity"].is_object() && j["identity"].contains("kind"))
      kind = &j["identity"]["kind"];
    return kind && kind->is_string() ? kind->get<std::string>() : "";
  } catch (const std::exception&) {
    return "";
  }
}

// ---------------------------------------------------------------------------
// The page.

std::string htmlEscape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

/// The template with the title and the data (JSON; every '<' escaped so that
/// no text in it can close the script element) filled in.
std::string renderPage(const std::string& title, std::string data_json) {
  std::string escaped;
  escaped.reserve(data_json.size() + 64);
  for (const char ch : data_json) {
    if (ch == '<') escaped += "\\u003c";
    else escaped += ch;
  }
  data_json.clear();
  const std::string_view tpl = detail::reportTemplate();
  const size_t at_data = tpl.find(kDataMarker);
  const size_t at_title = tpl.find(kTitleMarker);
  if (at_data == std::string_view::npos || at_title == std::string_view::npos || at_title > at_data)
    throw std::runtime_error("report: the bundled report template is broken (markers missing)");
  std::string page;
  page.reserve(tpl.size() + escaped.size() + title.size());
  page.append(tpl.substr(0, at_title));
  page += htmlEscape(title);
  page.append(tpl.substr(at_title + kTitleMarker.size(), at_data - at_title - kTitleMarker.size()));
  page += escaped;
  page.append(tpl.substr(at_data + kDataMarker.size()));
  return page;
}

std::string generatorJson() {
  return json{{"name", "snakesim report"}, {"format", 1}}.dump();
}

bool isNewer(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  const auto ta = fs::last_write_time(a, ea);
  const auto tb = fs::last_write_time(b, eb);
  return !ea && !eb && ta > tb;
}

}  // namespace

void writeRunReport(const std::string& dir) {
  const fs::path root(dir);
  const fs::path summary_path = root / "summary.json";
  if (!fs::exists(summary_path)) throw std::runtime_error("report: " + summary_path.string() + " not found");
  const json summary = readJson(summary_path);
  if (!summary.is_object()) throw std::runtime_error("report: " + summary_path.string() + ": not a JSON object");

  // The trajectory (absent or broken: the page still shows the summary).
  std::vector<std::string> notes;
  std::string trajectory = "null";
  const fs::path csv_path = root / "trajectory.csv";
  if (!fs::exists(csv_path)) {
    notes.push_back("trajectory.csv not found: no animation or plots.");
  } else {
    const auto it = summary.find("trajectory_rows");
    const long expected_rows = it != summary.end() && it->is_number_integer() ? it->get<long>() : -1;
    // the colour columns of the lines the animation draws (muscles: pressures)
    std::vector<std::string> extra_anim;
    if (const auto dl = summary.find("drawn_lines"); dl != summary.end() && dl->is_array())
      for (const auto& l : *dl)
        if (l.is_object() && l.contains("value_column") && l["value_column"].is_string())
          extra_anim.push_back(l["value_column"].get<std::string>());
    try {
      trajectory = trajectoryJson(csv_path, expected_rows, extra_anim);
    } catch (const TruncatedFile&) {
      throw;  // refused: exit 2 (bad input), not a page without plots
    } catch (const std::exception& e) {
      notes.push_back(std::string("trajectory.csv could not be read (") + e.what() + "): no animation or plots.");
    }
  }

  // A case of a sweep (SWEEP/cases/case_NNNN) links back to the sweep's report.
  json links = json::object();
  fs::path here = fs::absolute(root).lexically_normal();
  if (here.filename().empty()) here = here.parent_path();
  if (here.parent_path().filename() == "cases" && fs::exists(here.parent_path().parent_path() / "sweep.json"))
    links["sweep_report"] = "../../report.html";

  std::string data;
  data.reserve(trajectory.size() + 65536);
  data += "{\"kind\":\"run\",\"generator\":" + generatorJson();
  data += ",\"summary\":" + dumpJson(summary);
  data += ",\"links\":" + dumpJson(links);
  data += ",\"notes\":" + dumpJson(json(notes));
  data += ",\"trajectory\":";
  data += trajectory;
  trajectory.clear();
  data += '}';

  const auto name = summary.find("scenario_name");
  const std::string title = name != summary.end() && name->is_string() ? name->get<std::string>() : "run";
  writeFileAtomic(root / "report.html", renderPage("snakesim: " + title, std::move(data)));
}

void writeSweepReport(const std::string& dir) {
  const fs::path root(dir);
  const fs::path results_path = root / "results.csv";
  const fs::path sweep_path = root / "sweep.json";
  if (!fs::exists(results_path)) throw std::runtime_error("report: " + results_path.string() + " not found");
  if (!fs::exists(sweep_path)) throw std::runtime_error("report: " + sweep_path.string() + " not found");
  const json sweep = readJson(sweep_path);

  // results.csv as a table: numbers where a field is a number, else text.
  const json table = csvTableJson(results_path);
  const std::vector<std::string> columns = table["columns"].get<std::vector<std::string>>();
  const json& rows = table["rows"];

  // Per-case reports of kept cases (made now unless an up-to-date one exists).
  json cases = json::array();
  const int c_case = findColumn(columns, "case");
  std::vector<std::string> notes;
  for (const auto& r : rows) {
    json entry = json::object();
    if (c_case < 0 || !r[c_case].is_number()) {
      cases.push_back(entry);
      continue;
    }
    const long k = std::lround(r[c_case].get<double>());
    char name[32];
    std::snprintf(name, sizeof name, "case_%04ld", k);
    const fs::path case_dir = root / "cases" / name;
    entry["case"] = k;
    if (fs::exists(case_dir / "summary.json")) {
      const fs::path page = case_dir / "report.html";
      const bool stale = !fs::exists(page) || isNewer(case_dir / "summary.json", page) ||
                         isNewer(case_dir / "trajectory.csv", page);
      try {
        if (stale) writeRunReport(case_dir.string());
        entry["report"] = "cases/" + std::string(name) + "/report.html";
      } catch (const std::exception& e) {
        notes.push_back(std::string(name) + ": no report: " + e.what());
      }
    }
    cases.push_back(entry);
  }

  json data = {{"kind", "sweep"},
               {"generator", json::parse(generatorJson())},
               {"sweep", sweep},
               {"results", {{"columns", columns}, {"rows", rows}}},
               {"cases", cases},
               {"notes", notes}};
  const auto file = sweep.find("scenario_file");
  const std::string title = file != sweep.end() && file->is_string() ? file->get<std::string>() : "sweep";
  writeFileAtomic(root / "report.html", renderPage("snakesim sweep: " + title, dumpJson(data)));
}

namespace {

// A study folder (taguchi, search, optimise): study.json and runs.csv must be there.
struct StudyFolder {
  fs::path root, runs_path;
  json study;
  /// The scenario file the study ran, or `fallback`.
  std::string title(const std::string& fallback) const {
    const auto id = study.find("identity");
    if (id == study.end() || !id->is_object()) return fallback;
    const auto file = id->find("scenario_file");
    return file != id->end() && file->is_string() ? file->get<std::string>() : fallback;
  }
};

// A study that has not written its table yet: why, from its status as it
// stands (a "running" study whose process is gone reads interrupted).
[[noreturn]] void throwNoTable(const fs::path& table, const json& study) {
  const StudyStatus st = studyStatus(study);
  const json id = study.is_object() ? study.value("identity", json::object()) : json::object();
  const std::string kind = id.is_object() ? id.value("kind", "study") : "study";
  if (st.status == "interrupted")
    throw std::runtime_error(fmt::format(
        "report: {} not found: the {} study was interrupted ({}) before it wrote it; run the same command with "
        "--resume to finish it (journal.csv keeps the cases that finished)",
        table.string(), kind, st.why.empty() ? "study.json says interrupted" : st.why));
  if (st.status == "running")
    throw std::runtime_error(fmt::format("report: {} not found: the {} study is running ({}); it writes the table when "
                                         "it ends",
                                         table.string(), kind, st.why));
  throw std::runtime_error("report: " + table.string() + " not found");
}

// The study's status as it stands, in the page's data (study.status), with a note when it differs from the file's.
void currentStatus(json& study, std::vector<std::string>& notes) {
  if (!study.is_object()) return;
  const StudyStatus st = studyStatus(study);
  const std::string written = study.value("status", "");
  study["status"] = st.status;
  if (st.status != written)
    notes.push_back(fmt::format("study.json says {}, but the study was {}: {}; run the same command with --resume to "
                                "finish it",
                                written, st.status, st.why));
  else if (st.status == "running")
    notes.push_back(fmt::format("the study is still running ({}): these tables are from an earlier run", st.why));
}

StudyFolder readStudyFolder(const std::string& dir) {
  StudyFolder f{fs::path(dir), fs::path(dir) / "runs.csv", nullptr};
  const fs::path study_path = f.root / "study.json";
  if (!fs::exists(study_path)) throw std::runtime_error("report: " + study_path.string() + " not found");
  f.study = readJson(study_path);
  if (!fs::exists(f.runs_path)) throwNoTable(f.runs_path, f.study);
  return f;
}

}  // namespace

void writeTaguchiReport(const std::string& dir) {
  const StudyFolder folder = readStudyFolder(dir);
  const fs::path& root = folder.root;
  const fs::path& runs_path = folder.runs_path;
  json study = folder.study;
  std::vector<std::string> notes;
  currentStatus(study, notes);
  const std::string no_analysis = "no analysis (the study stopped or a run did not complete)";
  json design = optionalTable(root, "design.csv", "no design", notes);
  json anova = optionalTable(root, "anova.csv", no_analysis, notes);
  json effects = optionalTable(root, "main_effects.csv", no_analysis, notes);
  json optimum = nullptr;
  if (fs::exists(root / "optimum.json")) optimum = readJson(root / "optimum.json");
  else notes.push_back("optimum.json not found: " + no_analysis);
  json data = {{"kind", "taguchi"},
               {"generator", json::parse(generatorJson())},
               {"study", study},
               {"design", design},
               {"runs", csvTableJson(runs_path)},
               {"anova", anova},
               {"main_effects", effects},
               {"optimum", optimum},
               {"notes", notes}};
  writeFileAtomic(root / "report.html", renderPage("snakesim taguchi: " + folder.title("taguchi"), dumpJson(data)));
}

void writeSearchReport(const std::string& dir) {
  const StudyFolder folder = readStudyFolder(dir);
  const fs::path& root = folder.root;
  const fs::path& runs_path = folder.runs_path;
  json study = folder.study;
  const std::string kind = studyKind(root);
  const std::string summary_name = kind == "optimise" ? "optimise.json" : "search.json";
  std::vector<std::string> notes;
  currentStatus(study, notes);
  json summary = nullptr;
  if (fs::exists(root / summary_name)) summary = readJson(root / summary_name);
  else notes.push_back(summary_name + " not found: the study stopped before writing it");
  json data = {{"kind", "search"},
               {"generator", json::parse(generatorJson())},
               {"study", study},
               {"runs", csvTableJson(runs_path)},
               {"summary", summary},
               {"best_yaml", fs::exists(root / "best.yaml") ? json("best.yaml") : json()},
               {"notes", notes}};
  writeFileAtomic(root / "report.html", renderPage("snakesim " + kind + ": " + folder.title(kind), dumpJson(data)));
}

void writeConvergenceReport(const std::string& dir) {
  const StudyFolder folder = readStudyFolder(dir);
  const fs::path& root = folder.root;
  const fs::path summary_path = root / "convergence.json";
  if (!fs::exists(summary_path))
    throw std::runtime_error("report: " + summary_path.string() + " not found (the study stopped before its analysis)");
  json data = {{"kind", "convergence"},
               {"generator", json::parse(generatorJson())},
               {"study", folder.study},
               {"runs", csvTableJson(folder.runs_path)},
               {"summary", readJson(summary_path)},
               {"notes", json::array()}};
  writeFileAtomic(root / "report.html",
                  renderPage("snakesim convergence: " + folder.title("convergence"), dumpJson(data)));
}

void writeReport(const std::string& dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw std::runtime_error("report: " + dir + ": no such directory");
  if (fs::exists(root / "summary.json")) return writeRunReport(dir);
  const bool has_results = fs::exists(root / "results.csv");
  const bool has_sweep = fs::exists(root / "sweep.json");
  if (has_results && has_sweep) return writeSweepReport(dir);
  const std::string kind = studyKind(root);
  if (kind == "taguchi") return writeTaguchiReport(dir);
  if (kind == "search" || kind == "optimise") return writeSearchReport(dir);
  if (kind == "convergence") return writeConvergenceReport(dir);
  // a sweep that stopped before it wrote its tables
  if (kind == "sweep") throwNoTable(root / (has_results ? "sweep.json" : "results.csv"), readJson(root / "study.json"));
  if (has_results) throw std::runtime_error("report: " + (root / "sweep.json").string() + " not found (results.csv is there: a sweep without its sweep.json)");
  if (has_sweep) throw std::runtime_error("report: " + (root / "results.csv").string() + " not found (sweep.json is there: a sweep without its results.csv)");
  throw std::runtime_error("report: " + dir +
                           ": neither a run (no summary.json), a sweep (no results.csv and sweep.json) nor a taguchi, "
                           "search, optimise or convergence study (no study.json naming one)");
}

}  // namespace snakesim

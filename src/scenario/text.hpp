#pragma once
// Text helpers of the scenario reader (private to src/scenario/): the one
// number parser, message formatting, "did you mean" hints, and the checks
// that keep every message one printable line.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace snakesim::scenario_detail {

inline std::string formatMessage(const std::string& file, int line, const std::string& key, const std::string& what) {
  std::string s = file;
  if (line > 0) s += fmt::format(":{}", line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + what;
}

// Shortest text that reads back as the same double.
inline std::string num(double v) { return fmt::format("{}", v); }

inline std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i ? sep : "") + items[i];
  return s;
}

inline bool startsWith(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t pos = s.find(sep, start);
    parts.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return parts;
}

// Edit distance, for "did you mean" hints on misspelt keys and values.
inline size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const size_t cost = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                                  std::tolower(static_cast<unsigned char>(b[j - 1]))
                              ? 0
                              : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

inline std::string suggestion(const std::string& word, const std::vector<std::string>& options) {
  if (word.size() > 200) return "";
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& o : options) {
    const size_t d = editDistance(word, o);
    if (d < best_d) best_d = d, best = o;
  }
  return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

// Text for a one-line message: control characters escaped (\n, \t, \xNN),
// long text cut.
inline std::string printable(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size() && out.size() < 200; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  if (out.size() >= 200) out += "...";
  return out;
}

// "" when s is valid UTF-8, else what is wrong (with the byte offset, also
// stored in *where when given).
inline std::string badUtf8(const std::string& s, size_t* where = nullptr) {
  size_t i = 0;
  auto bad = [&](size_t at, std::string what) {
    if (where) *where = at;
    return what;
  };
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int n = 0;
    unsigned cp = 0;
    if (c < 0x80) n = 0, cp = c;
    else if ((c & 0xe0) == 0xc0) n = 1, cp = c & 0x1f;
    else if ((c & 0xf0) == 0xe0) n = 2, cp = c & 0x0f;
    else if ((c & 0xf8) == 0xf0) n = 3, cp = c & 0x07;
    else return bad(i, fmt::format("not valid UTF-8 text (byte {} is 0x{:02x})", i, c));
    for (int k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return bad(i, fmt::format("not valid UTF-8 text (byte {} starts a character that is cut off)", i));
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xc0) != 0x80) return bad(i + k, fmt::format("not valid UTF-8 text (byte {} is 0x{:02x})", i + k, d));
      cp = (cp << 6) | (d & 0x3f);
    }
    // overlong forms, surrogates and code points beyond U+10FFFF
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10ffff ||
        (cp >= 0xd800 && cp <= 0xdfff))
      return bad(i, fmt::format("not valid UTF-8 text (byte {} starts an invalid character)", i));
    i += static_cast<size_t>(n) + 1;
  }
  return "";
}

// 1-based line of byte `offset` in s.
inline int lineAt(const std::string& s, size_t offset) {
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(std::min(offset, s.size())), '\n'));
}

// "" when s is text a scenario may hold (valid UTF-8, no control characters
// but tab and line break), else what is wrong.
inline std::string badText(const std::string& s) {
  if (std::string why = badUtf8(s); !why.empty()) return why;
  for (unsigned char c : s)
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f)
      return fmt::format("text must not hold control characters (found \\x{:02x})", c);
  return "";
}

// The one number parser: a plain (unquoted, untagged) scalar that reads
// fully as a number.
enum class NumberRead { kOk, kNotNumber, kNotFinite };
inline NumberRead readNumber(const YAML::Node& n, double& out) {
  if (!n.IsDefined() || !n.IsScalar() || !(n.Tag() == "?" || n.Tag().empty())) return NumberRead::kNotNumber;
  const std::string& s = n.Scalar();
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0]))) return NumberRead::kNotNumber;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return NumberRead::kNotNumber;
  if (!std::isfinite(v) || errno == ERANGE) return NumberRead::kNotFinite;
  out = v;
  return NumberRead::kOk;
}

}  // namespace snakesim::scenario_detail

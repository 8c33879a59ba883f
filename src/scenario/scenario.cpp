// The scenario reader: one Archive (schema/schema.hpp) that walks the
// describe() functions over a YAML tree. It checks types, bounds, unknown
// and duplicate keys, quoted numbers and tags in every section alike, and
// writes the resolved tree.
#include "snakesim/scenario/scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "text.hpp"

namespace snakesim {

InputError::InputError(std::string file, int line, std::string key, const std::string& what)
    : std::runtime_error(scenario_detail::formatMessage(file, line, key, what)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(what),
      line_(line) {}

namespace {

using namespace scenario_detail;

// What a node holds, for "expected X, got Y" (control characters escaped).
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return fmt::format("a list of {}", n.size());
  if (n.Tag() == "!") return fmt::format("the quoted text \"{}\"", printable(n.Scalar()));
  if (n.Tag() != "?" && !n.Tag().empty()) return fmt::format("'{}' with the tag {}", printable(n.Scalar()), printable(n.Tag()));
  return fmt::format("'{}'", printable(n.Scalar()));
}

// Line (1-based) of a node, 0 when it has none.
int lineOf(const YAML::Node& n) { return n.IsDefined() && !n.Mark().is_null() ? n.Mark().line + 1 : 0; }

const char* boundText(Bound b) {
  switch (b) {
    case Bound::kPositive: return "> 0";
    case Bound::kNonNegative: return ">= 0";
    case Bound::kAny: break;
  }
  return "";
}

bool within(double v, Bound b) { return b == Bound::kAny || (b == Bound::kPositive ? v > 0.0 : v >= 0.0); }

// A plain (unquoted, untagged) scalar.
bool isPlain(const YAML::Node& n) { return n.IsDefined() && n.IsScalar() && (n.Tag() == "?" || n.Tag().empty()); }
// A name: plain, quoted or tagged as a string (a custom tag is refused).
bool isName(const YAML::Node& n) {
  return isPlain(n) || (n.IsDefined() && n.IsScalar() && (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"));
}

// The archive that reads one YAML map of the scenario into a struct.
class Reader final : public Archive {
 public:
  Reader(KeySource& src, YAML::Node node, std::string path, YAML::Node out, int links)
      : src_(src), node_(std::move(node)), path_(std::move(path)), out_(std::move(out)), links_(links) {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    // every key once, a plain name; lines for the messages
    std::map<std::string, int> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar() || !isPlain(k))
        failAtLine(path_.empty() ? "(top level)" : path_, lineOf(k), "keys must be plain names");
      const std::string name = k.Scalar();
      const int line = lineOf(k);
      if (auto s = seen.find(name); s != seen.end())
        failAtLine(sub(name), line,
                   s->second > 0 ? fmt::format("duplicate key (first given on line {})", s->second) : "duplicate key");
      seen[name] = line;
      if (line > 0) src_.lines[sub(name)] = line;
    }
  }

  std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // Every key must be one the schema visited.
  void finish() const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (std::find(known_.begin(), known_.end(), name) != known_.end()) continue;
      const std::string what =
          known_.empty() ? fmt::format("unknown key: {} takes no keys", context_.empty() ? path_ : context_.substr(4))
                         : fmt::format("unknown key{}{}; expected one of: {}", context_, suggestion(name, known_),
                                       join(known_, ", "));
      failAtLine(sub(printable(name)), lineOf(it->first), what);
    }
  }

  // ---- Archive -------------------------------------------------------------
  bool has(const std::string& key) const override { return get(key).IsDefined(); }
  int links() const override { return links_; }
  void setContext(const std::string& context) override { context_ = context; }

  void number(const std::string& key, double& value, Bound bound, const KeyInfo& info) override {
    known(key);
    const YAML::Node n = get(key);
    if (n.IsDefined()) value = toNumber(sub(key), n, bound, info.unit);
    out_[key] = num(value);
  }

  std::optional<double> shorthand(const std::string& key, Bound bound, const KeyInfo& info) override {
    known(key);
    const YAML::Node n = get(key);
    if (!n.IsDefined()) return std::nullopt;
    return toNumber(sub(key), n, bound, info.unit);
  }

  void integer(const std::string& key, int& value, int min, int max, const KeyInfo&) override {
    known(key);
    src_.integers[sub(key)] = fmt::format("integer {}..{}", min, max);
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      double d = 0.0;
      const auto read = readNumber(n, d);
      if (read != NumberRead::kOk || d != std::floor(d))
        fail(key, fmt::format("expected an integer, got {}", describe(n)));
      if (d < min || d > max)
        fail(key, fmt::format("must be an integer from {} to {}, got {}", min, max, printable(n.Scalar())));
      value = static_cast<int>(d);
    }
    out_[key] = value;
  }

  void boolean(const std::string& key, bool& value, const KeyInfo&) override {
    known(key);
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      const std::string s = isPlain(n) ? n.Scalar() : "";
      if (s == "true" || s == "True" || s == "TRUE") value = true;
      else if (s == "false" || s == "False" || s == "FALSE") value = false;
      else fail(key, fmt::format("expected true or false, got {}", describe(n)));
    }
    out_[key] = value;
  }

  void text(const std::string& key, std::string& value, const KeyInfo&) override {
    known(key);
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      if (n.IsNull()) value.clear();
      else if (!n.IsScalar() || !isName(n)) fail(key, fmt::format("expected text, got {}", describe(n)));
      else value = n.Scalar();
      if (const std::string why = badText(value); !why.empty()) fail(key, why);
    }
    out_[key] = value;
  }

  void choice(const std::string& key, std::string& value, const std::vector<std::string>& options,
              const KeyInfo&) override {
    known(key);
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      if (!n.IsScalar() || n.IsNull() || !isName(n))
        fail(key, fmt::format("expected one of {}, got {}", join(options, " | "), describe(n)));
      value = n.Scalar();
      if (std::find(options.begin(), options.end(), value) == options.end())
        fail(key, fmt::format("unknown value '{}'{}; expected one of: {}", printable(value), suggestion(value, options),
                              join(options, " | ")));
    }
    out_[key] = value;
  }

  void perItem(const std::string& key, std::vector<double>& value, int count, const char* item,
               const std::string& keyword, Bound bound, const KeyInfo& info) override {
    known(key);
    const YAML::Node v = get(key);
    const std::string expected = fmt::format("expected {}a number or a list of {} numbers (one per {})",
                                             keyword.empty() ? "" : fmt::format("'{}', ", keyword), count, item);
    if (!v.IsDefined()) {
      writeList(key, value, keyword);
      return;
    }
    if (isName(v) && !keyword.empty() && v.Scalar() == keyword) {
      value.clear();
      out_[key] = keyword;
      return;
    }
    if (v.IsSequence()) {
      if (static_cast<int>(v.size()) != count)
        fail(key, fmt::format("expected {} values (one per {}; robot.links is {}), got {}", count, item, links_, v.size()));
      value.clear();
      for (size_t i = 0; i < v.size(); ++i)
        value.push_back(toNumber(fmt::format("{}[{}]", sub(key), i), v[i], bound, info.unit, lineOf(v[i])));
      writeList(key, value, keyword);
      return;
    }
    double d = 0.0;
    if (readNumber(v, d) == NumberRead::kNotNumber) fail(key, fmt::format("{}, got {}", expected, describe(v)));
    value = {toNumber(sub(key), v, bound, info.unit)};
    out_[key] = num(value[0]);
  }

  void ranges(const std::string& key, std::vector<Range>& value, int count, const char* item,
              const std::string& keyword, const KeyInfo& info) override {
    known(key);
    const YAML::Node v = get(key);
    const std::string expected =
        fmt::format("expected {}a number > 0 (the range [-x, x]), a pair [lo, hi] or a list of {} pairs (one per {})",
                    keyword.empty() ? "" : fmt::format("'{}', ", keyword), count, item);
    // one pair at path (its line), lo < hi
    auto pair = [&](const YAML::Node& p, const std::string& path) {
      const int line = lineOf(p);
      if (!p.IsSequence() || p.size() != 2)
        failAtLine(path, line, fmt::format("expected a pair [lo, hi], got {}", describe(p)));
      const Range r{toNumber(path + "[0]", p[0], Bound::kAny, info.unit, lineOf(p[0])),
                    toNumber(path + "[1]", p[1], Bound::kAny, info.unit, lineOf(p[1]))};
      if (!(r.lo < r.hi))
        failAtLine(path, line, fmt::format("lo must be below hi, got [{}, {}]", num(r.lo), num(r.hi)));
      return r;
    };
    if (v.IsDefined()) {
      if (isName(v) && !keyword.empty() && v.Scalar() == keyword) {
        value.clear();
      } else if (v.IsSequence()) {
        // [lo, hi] (two numbers) or a list of pairs
        const bool one_pair = v.size() == 2 && v[0].IsScalar() && v[1].IsScalar();
        if (one_pair) {
          value = {pair(v, sub(key))};
        } else {
          if (static_cast<int>(v.size()) != count)
            fail(key, fmt::format("expected a pair [lo, hi] or {} pairs (one per {}; robot.links is {}), got a list of {}",
                                  count, item, links_, v.size()));
          value.clear();
          for (size_t i = 0; i < v.size(); ++i) value.push_back(pair(v[i], fmt::format("{}[{}]", sub(key), i)));
        }
      } else {
        double d = 0.0;
        if (readNumber(v, d) == NumberRead::kNotNumber) fail(key, fmt::format("{}, got {}", expected, describe(v)));
        const double x = toNumber(sub(key), v, Bound::kPositive, info.unit);
        value = {Range{-x, x}};
      }
    }
    // resolved: the keyword, a number for a symmetric range, else the pair(s)
    auto pairNode = [](const Range& r) {
      YAML::Node l(YAML::NodeType::Sequence);
      l.push_back(num(r.lo));
      l.push_back(num(r.hi));
      l.SetStyle(YAML::EmitterStyle::Flow);
      return l;
    };
    if (value.empty()) {
      out_[key] = keyword;
    } else if (value.size() == 1) {
      out_[key] = value[0].lo == -value[0].hi ? YAML::Node(num(value[0].hi)) : pairNode(value[0]);
    } else {
      YAML::Node l(YAML::NodeType::Sequence);
      for (const Range& r : value) l.push_back(pairNode(r));
      out_[key] = l;
    }
  }

  void list(const std::string& key, std::vector<double>& value, const char* what, const KeyInfo&) override {
    known(key);
    const YAML::Node v = get(key);
    if (v.IsDefined()) {
      if (!v.IsSequence() || v.size() != value.size())
        fail(key, fmt::format("expected a list of {} numbers ({}), got {}", value.size(), what, describe(v)));
      for (size_t i = 0; i < v.size(); ++i)
        value[i] = toNumber(fmt::format("{}[{}]", sub(key), i), v[i], Bound::kAny, "", lineOf(v[i]));
    }
    YAML::Node l(YAML::NodeType::Sequence);
    for (double x : value) l.push_back(num(x));
    l.SetStyle(YAML::EmitterStyle::Flow);
    out_[key] = l;
  }

  void direction(const std::string& key, std::optional<Vec2>& value, const std::string& keyword,
                 const KeyInfo& info) override {
    known(key);
    const YAML::Node v = get(key);
    if (!v.IsDefined() || v.IsNull() || (isName(v) && v.Scalar() == keyword)) {
      if (v.IsDefined()) value.reset();
      if (!value) {
        out_[key] = keyword;
        return;
      }
    } else if (!v.IsSequence()) {
      fail(key, fmt::format("expected '{}' or a list [x, y], got {}", keyword, describe(v)));
    }
    std::vector<double> xy = value ? std::vector<double>{value->x(), value->y()} : std::vector<double>{1.0, 0.0};
    list(key, xy, "x, y", info);
    const Vec2 e(xy[0], xy[1]);
    if (!(e.norm() > 0.0)) fail(key, "must be a non-zero direction [x, y]");
    value = e.normalized();
  }

  void rows(const std::string& key, std::vector<std::vector<double>>& value, int width, const char* what,
            const KeyInfo& info) override {
    known(key);
    const YAML::Node rs = get(key);
    if (rs.IsDefined() && !rs.IsNull()) {
      if (!rs.IsSequence()) fail(key, fmt::format("expected a list of rows [{}], got {}", what, describe(rs)));
      value.clear();
      for (size_t k = 0; k < rs.size(); ++k) {
        const std::string path = fmt::format("{}[{}]", sub(key), k);
        const YAML::Node r = rs[k];
        if (lineOf(r) > 0) src_.lines[path] = lineOf(r);
        if (!r.IsSequence() || static_cast<int>(r.size()) != width)
          failAtLine(path, lineOf(r), fmt::format("expected a row of {} numbers ({}), got {}", width, what, describe(r)));
        std::vector<double> row;
        for (size_t i = 0; i < r.size(); ++i)
          row.push_back(toNumber(fmt::format("{}[{}]", path, i), r[i], Bound::kAny, info.unit, lineOf(r[i])));
        value.push_back(std::move(row));
      }
    }
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& row : value) {
      YAML::Node l(YAML::NodeType::Sequence);
      for (double x : row) l.push_back(num(x));
      l.SetStyle(YAML::EmitterStyle::Flow);
      out.push_back(l);
    }
    out_[key] = out;
  }

  void polygons(const std::string& key, std::vector<std::vector<Vec2>>& value, const KeyInfo&) override {
    known(key);
    const YAML::Node ps = get(key);
    if (!ps.IsDefined()) return;
    if (!ps.IsSequence()) fail(key, "expected a list of polygons, each a list of [x, y] vertices");
    value.clear();
    YAML::Node ps_out(YAML::NodeType::Sequence);
    for (size_t k = 0; k < ps.size(); ++k) {
      const std::string path = fmt::format("{}[{}]", sub(key), k);
      const YAML::Node P = ps[k];
      if (!P.IsSequence()) failAtLine(path, lineOf(P), "expected a list of [x, y] vertices");
      std::vector<Vec2> v;
      for (size_t i = 0; i < P.size(); ++i) {
        const YAML::Node p = P[i];
        double x = 0, y = 0;
        if (!p.IsSequence() || p.size() != 2 || readNumber(p[0], x) != NumberRead::kOk ||
            readNumber(p[1], y) != NumberRead::kOk)
          failAtLine(fmt::format("{}[{}]", path, i), lineOf(p), "expected a vertex [x, y] of two numbers (m)");
        v.emplace_back(x, y);
      }
      // closed: the last vertex repeats the first
      if (v.size() < 4 || (v.front() - v.back()).norm() != 0.0)
        failAtLine(path, lineOf(P),
                   fmt::format("polygon is not closed: its last vertex must repeat the first (got {} vertices)", v.size()));
      try {
        Terrain{{v}};
      } catch (const std::invalid_argument& e) {
        std::string what = e.what();
        const auto pos = what.find(": ");
        failAtLine(path, lineOf(P), pos == std::string::npos ? what : what.substr(pos + 2));
      }
      value.push_back(v);
      YAML::Node vo(YAML::NodeType::Sequence);
      for (const auto& q : v) {
        YAML::Node xy(YAML::NodeType::Sequence);
        xy.push_back(num(q.x()));
        xy.push_back(num(q.y()));
        xy.SetStyle(YAML::EmitterStyle::Flow);
        vo.push_back(xy);
      }
      ps_out.push_back(vo);
    }
    out_[key] = ps_out;
  }

  void section(const std::string& key, const std::function<void(Archive&)>& body, const KeyInfo&,
               bool* present) override {
    known(key);
    const YAML::Node v = get(key);
    if (v.IsDefined() && !v.IsNull() && !v.IsMap()) fail(key, fmt::format("expected a map of keys, got {}", describe(v)));
    const bool given = v.IsDefined() && !v.IsNull();
    if (present) {
      *present = given;
      if (!given) return;  // an optional map that is not given: nothing to read or resolve
    }
    out_[key] = YAML::Node(YAML::NodeType::Map);
    Reader child(src_, given ? v : YAML::Node(YAML::NodeType::Undefined), sub(key), out_[key], links_);
    body(child);
    child.finish();
  }

  void variant(const std::string& key, std::string& tag, std::any& params, const RegistryBase& registry,
               const char* what, const KeyInfo& info) override {
    const std::string before = tag;
    choice(key, tag, registry.tags(), info);
    const RegistryEntryBase* e = registry.findBase(tag);
    if (!params.has_value() || tag != before) params = e->make_default();
    setContext(fmt::format(" of {} '{}'", what, tag));
    e->describe(*this, params);
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const override {
    const std::string path = sub(key);
    failAtLine(path, lineOfKey(key), what);
  }

 private:
  YAML::Node get(const std::string& key) const {
    if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& c = node_;
    return c[key];
  }
  void known(const std::string& key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  }
  // The line of key, else of this map.
  int lineOfKey(const std::string& key) const {
    if (auto it = src_.lines.find(sub(key)); it != src_.lines.end()) return it->second;
    if (auto it = src_.lines.find(path_); it != src_.lines.end()) return it->second;
    return path_.empty() ? lineOf(node_) : 0;
  }
  // The key path names the place; a value set from the command line is
  // reported as coming from there, anything else at its line in the file.
  [[noreturn]] void failAtLine(const std::string& path, int line, const std::string& what) const {
    for (auto it = src_.overrides.rbegin(); it != src_.overrides.rend(); ++it)
      if (path == it->key || startsWith(path, it->key + ".") || startsWith(path, it->key + "["))
        throw InputError(it->source, 0, path, what);
    if (line > 0) throw InputError(src_.file, line, path, what);
    src_.fail(path, what);
  }
  double toNumber(const std::string& path, const YAML::Node& n, Bound bound, const char* unit, int line = -1) const {
    if (line < 0) line = lineOfKey(path.substr(path_.empty() ? 0 : path_.size() + 1));
    double v = 0.0;
    switch (readNumber(n, v)) {
      case NumberRead::kNotNumber: failAtLine(path, line, fmt::format("expected a number, got {}", describe(n)));
      case NumberRead::kNotFinite: failAtLine(path, line, fmt::format("must be a finite number, got {}", describe(n)));
      case NumberRead::kOk: break;
    }
    if (!within(v, bound))
      failAtLine(path, line,
                 fmt::format("must be {}, got {}{}{}", boundText(bound), printable(n.Scalar()), *unit ? " " : "", unit));
    return v;
  }
  // A per-item value as resolved: the keyword, one number or the list.
  void writeList(const std::string& key, const std::vector<double>& value, const std::string& keyword) {
    if (value.empty() && !keyword.empty()) {
      out_[key] = keyword;
    } else if (value.size() == 1) {
      out_[key] = num(value[0]);
    } else {
      YAML::Node l(YAML::NodeType::Sequence);
      for (double x : value) l.push_back(num(x));
      l.SetStyle(YAML::EmitterStyle::Flow);
      out_[key] = l;
    }
  }

  KeySource& src_;
  YAML::Node node_;
  std::string path_;
  YAML::Node out_;
  int links_;
  std::string context_;
  std::vector<std::string> known_;
};

// ---- documents -----------------------------------------------------------------

// Counts the documents' starts (at most 3) without building them: yaml-cpp's
// LoadAll loops for ever on some inputs (a line starting with ',', yaml-cpp
// issue 1040, fixed after Debian 12's 0.7.0), so it is never called.
class DocumentCounter final : public YAML::EventHandler {
 public:
  // a document's line is that of its first node (the '---' may stand alone)
  void OnDocumentStart(const YAML::Mark& m) override {
    starts.push_back(m.is_null() ? 0 : m.line + 1);
    pending = true;
  }
  void OnDocumentEnd() override { pending = false; }
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}
  std::vector<int> starts;  ///< 1-based line of each document found
 private:
  void node(const YAML::Mark& m) {
    if (pending && !m.is_null()) starts.back() = m.line + 1;
    pending = false;
  }
  bool pending = false;
};

// The first document of text, and the line of a second one (0 when there is none).
std::pair<YAML::Node, int> firstDocument(const std::string& text) {
  YAML::Node first = YAML::Load(text);
  std::stringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  for (int k = 0; k < 3 && parser.HandleNextDocument(counter); ++k) {
  }
  const int second = counter.starts.size() > 1 ? std::max(1, counter.starts[1]) : 0;
  return {first, second};
}

// ---- --set overrides ---------------------------------------------------------

YAML::Node loadValue(const Override& ov) {
  std::pair<YAML::Node, int> doc;
  try {
    doc = firstDocument(ov.value);
  } catch (const YAML::Exception& e) {
    throw InputError(ov.source, 0, ov.key,
                     fmt::format("cannot read the value '{}' as YAML: {}", printable(ov.value), e.msg));
  }
  if (doc.second > 0)
    throw InputError(ov.source, 0, ov.key, "the value holds more than one YAML document ('---'); give one value");
  return doc.first;
}

// Puts the override's value at its key path, creating sections on the way.
void applyOverride(YAML::Node root, const Override& ov) {
  const std::vector<std::string> parts = split(ov.key, '.');
  YAML::Node value = loadValue(ov);
  std::vector<YAML::Node> chain{root};
  std::string path;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (i ? "." : "") + parts[i];
    const YAML::Node& parent = chain.back();
    const YAML::Node existing = parent[parts[i]];
    if (existing.IsDefined() && !existing.IsNull() && !existing.IsMap())
      throw InputError(ov.source, 0, ov.key,
                       fmt::format("{} holds {}, not a map of keys; set it as a whole", path, describe(existing)));
    YAML::Node writable = chain.back();
    if (!existing.IsDefined() || existing.IsNull()) writable[parts[i]] = YAML::Node(YAML::NodeType::Map);
    chain.push_back(writable[parts[i]]);
  }
  YAML::Node last = chain.back();
  last[parts.back()] = value;
}

const std::vector<std::string> kTopKeys = {"name",       "description", "model",      "robot",  "environment", "gait",
                                           "controller", "integrator",  "initial",    "run",    "output"};

// Loads one YAML document, turning syntax errors into InputError.
YAML::Node loadDocument(const std::string& text, const std::string& file) {
  size_t at = 0;
  if (const std::string why = badUtf8(text, &at); !why.empty()) throw InputError(file, lineAt(text, at), "", why);
  std::pair<YAML::Node, int> doc;
  try {
    doc = firstDocument(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "", fmt::format("YAML syntax error: {}", e.msg));
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "", fmt::format("cannot read YAML: {}", e.msg));
  }
  const YAML::Node& first = doc.first;
  if (!first.IsDefined() || first.IsNull())
    throw InputError(file, 0, "", "the scenario is empty; expected a map with the keys " + join(kTopKeys, ", "));
  if (doc.second > 0)
    throw InputError(file, doc.second, "", "more than one YAML document ('---'); a scenario is one");
  if (!first.IsMap())
    throw InputError(file, first.Mark().line + 1, "",
                     fmt::format("expected a map with the keys {}, got {}", join(kTopKeys, ", "), describe(first)));
  return first;
}

// The derived values of the water section and the defaults that depend on the robot.
void deriveWater(Scenario& sc) {
  if (!sc.water.control_oriented) return;
  ControlOrientedParams& p = sc.water.co;
  p.links = sc.robot.links;
  // paper 001: l of eqs 15-20 is Table 1's half length or Table 2's link length (environment.water.l_reading)
  p.l = (p.l_reading == ControlOrientedParams::LReading::kLinkLength ? 1.0 : 0.5) * sc.robot.length.at(0);
  p.m = sc.robot.mass.at(0);
  p.g = sc.robot.g > 0.0 ? sc.robot.g : 9.81;
}

}  // namespace

// ---- the scenario's keys, top level first -----------------------------------

void describe(Archive& a, InitialSpec& p) {
  std::vector<double> pose = {p.base_pose[0], p.base_pose[1], p.base_pose[2]};
  a.list("pose", pose, "x m, y m, heading rad", {"m, m, rad", "tail end of link 1 and heading of link 1", ""});
  p.base_pose = Vec3(pose[0], pose[1], pose[2]);
  std::string joints = p.joints_on_reference ? "reference" : "straight";
  a.choice("joints", joints, {"reference", "straight"},
           {"", "start on the gait reference at t = 0 (angles and rates), or straight and still", ""});
  p.joints_on_reference = joints == "reference";
  std::string base = p.base_from_momentum ? "zero_momentum" : "zero";
  a.choice("base_velocity", base, {"zero_momentum", "zero"},
           {"", "base velocity that makes the total linear and angular momentum zero (released at rest), or zero", ""});
  p.base_from_momentum = base == "zero_momentum";
}

namespace {

// environment.water: paper 001's complex model (eqs 5-10) or its control-oriented one (eqs 14-21).
void describeWater(Archive& w, Scenario& sc) {
  if (w.listing() || !sc.water.control_oriented) {
    w.when("model: full");
    w.setContext(" of environment.water for model full");
    HydroCoefficients c = sc.water.hydro.coefficients.empty() ? HydroCoefficients{} : sc.water.hydro.coefficients[0];
    bool geometry = false;
    if (w.has("geometry"))
      for (const char* k : {"c_t", "c_n", "c_t2", "c_n2", "mu_n", "lambda1", "lambda2", "lambda3"})
        if (w.has(k)) w.fail(k, "give either geometry or the coefficients, not both");
    FluidGeometry fg;
    w.section("geometry", [&](Archive& g) { describe(g, fg); },
              {"", "instead of the coefficients: ref. [2]'s formulas with l = link_length / 2", "paper 001 ref. [2]"},
              &geometry);
    if (w.listing() || !geometry) describe(w, c);
    if (geometry) {
      // one coefficient set per link: l is half of each link's length
      sc.water.hydro.coefficients.clear();
      for (int i = 0; i < sc.robot.links; ++i) {
        fg.half_length = 0.5 * (sc.robot.length.size() == 1 ? sc.robot.length[0] : sc.robot.length[i]);
        sc.water.hydro.coefficients.push_back(hydroCoefficientsFromGeometry(fg));
      }
    } else {
      sc.water.hydro.coefficients = {c};
    }
    std::optional<Vec2> current = sc.water.hydro.current;
    std::vector<double> cur = {current->x(), current->y()};
    w.list("current", cur, "V_x, V_y", {"m/s", "constant current, world axes", "paper 001 eq 9"});
    sc.water.hydro.current = Vec2(cur[0], cur[1]);
    w.boolean("added_mass_current_term", sc.water.hydro.added_mass_current_term,
              {"", "keep eq 6's current term -mu_n theta' (t . V_c) e_n", "paper 001 eq 6"});
  }
  if (w.listing() || sc.water.control_oriented) {
    w.when("model: control_oriented");
    w.setContext(" of environment.water for model control_oriented");
    // a joint angle phi moves the next link's CoM sideways by about l phi
    if (!w.has("gait_scale")) sc.water.co.gait_scale = 0.5 * sc.robot.length.at(0);
    describe(w, sc.water.co);
  }
  w.when("");
}

}  // namespace

void describe(Archive& a, Scenario& sc) {
  a.text("name", sc.name, {"", "names the run and its default output folder out/<name> (default: the file name)", ""});
  if (sc.name.empty() || sc.name == "." || sc.name == ".." || sc.name.size() > 100 ||
      !std::all_of(sc.name.begin(), sc.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      }))
    a.fail("name", fmt::format("must be a plain name of at most 100 letters, digits, '_', '-' and '.' (it names the "
                               "output folder), got '{}'",
                               printable(sc.name.substr(0, 120))));
  a.text("description", sc.description, {"", "free text, copied into summary.json", ""});
  std::string model = sc.water.control_oriented ? "control_oriented" : "full";
  a.choice("model", model, {"full", "control_oriented"},
           {"", "full: the multibody engine; control_oriented: paper 001's reduced swimming model",
            "paper 001 eqs 14-21"});
  sc.water.control_oriented = model == "control_oriented";

  // robot: a chain of N links (model/model.hpp SnakeParams)
  a.section("robot", [&](Archive& r) {
    describe(r, sc.robot);
    describe(r, sc.joint_limit, sc.robot.links - 1);
    bool given = false;
    r.section("actuators", [&](Archive& act) {
      act.variant("type", sc.actuators.tag, sc.actuators.params, actuatorRegistry(), "actuators type",
                  {"", "the joints' actuators", ""});
    }, {"", "actuators of the joints (rigid: ideal torques)", ""}, &given);
  }, {"", "the chain: link 1 is the tail, link N the head", ""});

  // environment: gravity, ground friction, terrain, water
  a.section("environment", [&](Archive& e) {
    e.number("gravity", sc.robot.g, Bound::kNonNegative, {"m/s^2", "magnitude of gravity g", ""});
    e.section("ground", [&](Archive& g) {
      g.variant("model", sc.ground.tag, sc.ground.params, groundRegistry(), "ground model",
                {"", "ground friction on every link, in its tangential and normal axes", ""});
    }, {"", "ground friction (horizontal plane)", ""});
    e.section("terrain", [&](Archive& t) { describe(t, sc.terrain); },
              {"", "terrain polygons with spring-damper contact (vertical plane)", "paper 000 sec. 2.3"},
              &sc.terrain.enabled);
    bool water = false;
    e.section("water", [&](Archive& w) { describeWater(w, sc); }, {"", "paper 001's swimming models", "paper 001"},
              &water);
    sc.water.enabled = water && !sc.water.control_oriented;
  }, {"", "gravity, ground, terrain, water", ""});

  // gait, then the controller that tracks it (default: the gait's)
  a.section("gait", [&](Archive& g) {
    g.variant("type", sc.gait.tag, sc.gait.params, gaitRegistry(), "gait type",
              {"", "joint references or open-loop torques", ""});
  }, {"", "the gait (gaits/)", ""});
  a.section("controller", [&](Archive& c) {
    const GaitEntry* ge = gaitRegistry().find(sc.gait.tag);
    if (sc.controller.tag.empty() || !c.has("type"))
      sc.controller.tag = defaultControllerFor(ge ? ge->output : GaitOutput::kAngles);
    c.variant("type", sc.controller.tag, sc.controller.params, controllerRegistry(), "controller type",
              {"", "joint controller (default: open_loop for a torque gait, else computed_torque)", ""});
  }, {"", "the joint controller (control/)", ""});

  a.section("integrator", [&](Archive& i) { describe(i, sc.integrator); }, {"", "the integrator (integrators/)", ""});
  a.section("initial", [&](Archive& i) { describe(i, sc.initial); }, {"", "the initial state", ""});
  a.section("run", [&](Archive& r) {
    r.number("duration", sc.run.duration, Bound::kPositive, {"s", "simulated time", ""});
  }, {"", "the run length", ""});
  a.section("output", [&](Archive& o) {
    o.number("rate", sc.run.output_rate, Bound::kNonNegative,
             {"Hz", "trajectory rows per second of simulated time; 0 = every step", ""});
    o.direction("forward", sc.run.forward, "initial",
                {"", "forward direction of the metrics; initial = the initial tail-to-head direction", ""});
  }, {"", "the trajectory and the metrics' forward direction", ""});
  if (!a.listing()) deriveWater(sc);
}

// ---- the rules that tie sections together ------------------------------------

void validate(const Scenario& sc) {
  const KeySource& src = sc.source;
  // blame the given key of two that disagree (the second when both or neither are given)
  auto mismatch = [&](const std::string& first, const std::string& second, const std::string& what) {
    if (src.given(second) || !src.given(first)) src.fail(second, what);
    src.fail(first, what);
  };
  // ground friction on a vertical plane needs terrain contact
  if (sc.robot.plane == Plane::kVertical && sc.groundFriction())
    mismatch("robot.plane", "environment.ground.model",
             fmt::format("ground friction '{}' acts on a horizontal plane only; on a vertical plane the ground is "
                         "terrain contact (environment.terrain): set environment.ground.model: none or robot.plane: "
                         "horizontal",
                         sc.ground.tag));
  // pneumatic muscles (paper 003) take their commands from their own valves:
  // no gait reference and no controller torque on top of them
  if (sc.actuators.tag == PneumaticMuscleParams::kTag) {
    if (sc.gait.tag != NoGait::kTag)
      mismatch("robot.actuators.type", "gait.type",
               fmt::format("pneumatic_muscle joints follow their valve schedule (robot.actuators.valves), not gait '{}': "
                           "set gait.type: none",
                           sc.gait.tag));
    if (controllerTag(sc) != OpenLoopControl::kTag)
      mismatch("robot.actuators.type", "controller.type",
               fmt::format("pneumatic_muscle joints take no controller torques (controller '{}'): set controller.type: "
                           "open_loop",
                           controllerTag(sc)));
    // an inner link carries the attachments of two joints at a = h2 - l sin(alpha) from each end (paper 003 eqs 1-2)
    const auto& mp = sc.actuators.get<PneumaticMuscleParams>();
    const double a = mp.geometry.h2 - mp.geometry.l * std::sin(mp.geometry.alpha);
    for (int i = 0; i < sc.robot.links; ++i) {
      const double h1 = sc.robot.length.size() == 1 ? sc.robot.length[0] : sc.robot.length.at(i);
      const bool inner = i > 0 && i + 1 < sc.robot.links;
      if (!(h1 > (inner ? 2.0 * a : a)))
        src.fail("robot.link_length",
                 fmt::format("link {} ({} m) is too short for the muscle attachments at h2 - l sin(alpha) = {} m from "
                             "{} (robot.actuators.geometry)",
                             i + 1, h1, a, inner ? "each end" : "the joint"));
    }
    // one end-stop mechanism (environment/joint_limit.hpp, scenario/build.cpp): the robot's JointLimit, on
    // robot.joint_limit or else the muscles' +-joint_limit, within the range their geometry is checked over
    for (size_t j = 0; j < sc.joint_limit.limit.size(); ++j) {
      const Range& r = sc.joint_limit.limit[j];
      if (r.lo < -mp.joint_limit || r.hi > mp.joint_limit)
        src.fail("robot.joint_limit",
                 fmt::format("{} [{}, {}] rad goes beyond the muscles' +-{} rad (robot.actuators.joint_limit), the "
                             "range their geometry (paper 003 eq 3) is checked over",
                             sc.joint_limit.limit.size() == 1 ? std::string("the range") : fmt::format("joint {}'s range", j + 1),
                             r.lo, r.hi, mp.joint_limit));
    }
  }
  // the controller's own rule for its gait and actuators (control/controller.hpp)
  const GaitEntry& ge = gaitRegistry().at(sc.gait.tag);
  const ControllerEntry& ce = controllerRegistry().at(controllerTag(sc));
  const ControlUse use{sc.gait.tag, ge.output, actuatorRegistry().at(sc.actuators.tag).rotors};
  if (const std::string why = ce.check(use); !why.empty()) mismatch("gait.type", "controller.type", why);
  // a per-joint list (pedal wave eta, adaptive Pi_n) has N-1 entries
  // (checked by the reader against robot.links)
  // integrator against the run
  const IntegratorParams& ip = sc.integrator;
  if (ip.type == IntegratorParams::Type::kDormandPrince && ip.dt_min > ip.dt)
    src.fail("integrator.dt_min", fmt::format("must not exceed integrator.dt ({} s), got {} s", ip.dt, ip.dt_min));
  if (ip.dt > sc.run.duration)
    src.fail("integrator.dt", fmt::format("step {} s is longer than run.duration ({} s)", ip.dt, sc.run.duration));
  // a fixed step tiles the output interval and the duration (integrators/integrator.hpp)
  if (const auto problem = fixedStepGridProblem(ip, sc.run.duration, sc.run.output_rate))
    mismatch(problem->key, "integrator.dt", problem->what);
  // what the reduced swimming model can run (paper 001 eqs 14-21)
  if (sc.water.control_oriented) {
    for (const auto& [key, v] : {std::pair{"robot.link_length", &sc.robot.length}, std::pair{"robot.link_mass", &sc.robot.mass}})
      for (double x : *v)
        if (x != v->at(0)) src.fail(key, "the control-oriented model (paper 001 eqs 14-19) needs one value for all links");
    if (sc.gait.tag != SinusoidGait::kTag)
      mismatch("model", "gait.type", "the control-oriented model runs a sinusoid gait (paper 001 eq 22)");
    if (controllerTag(sc) != ComputedTorqueControl::kTag)
      mismatch("model", "controller.type",
               "the control-oriented model runs the feedback-linearising controller of paper 001 eq 20: computed_torque");
    if (sc.groundFriction())
      mismatch("model", "environment.ground.model", "the control-oriented model swims: set environment.ground.model: none");
    if (sc.terrain.enabled || sc.actuators.tag != RigidJoints::kTag || sc.robot.plane != Plane::kHorizontal)
      src.fail("model", "the control-oriented model has no terrain, series elastic actuators or vertical plane");
    if (!sc.joint_limit.limit.empty())
      mismatch("model", "robot.joint_limit", "the control-oriented model (paper 001 eqs 14-21) has no joint end stops");
    try {
      ControlOrientedModel check(sc.water.co);
    } catch (const std::invalid_argument& e) {
      src.fail("environment.water", e.what());
    }
  }
}

// ---- loading -----------------------------------------------------------------

void KeySource::fail(const std::string& path, const std::string& what) const {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
    if (path == it->key || startsWith(path, it->key + ".") || startsWith(path, it->key + "["))
      throw InputError(it->source, 0, path, what);
  // its own line, else the line of the nearest map around it that is given
  for (std::string p = path;;) {
    if (auto l = lines.find(p); l != lines.end()) throw InputError(file, l->second, path, what);
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p = p.substr(0, dot);
  }
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
    if (startsWith(it->key, path + ".")) throw InputError(it->source, 0, path, what);
  throw InputError(file, 0, path, what);
}

bool KeySource::given(const std::string& path) const {
  if (lines.count(path)) return true;
  for (const auto& ov : overrides)
    if (ov.key == path || startsWith(path, ov.key + ".")) return true;
  return false;
}

Override parseOverride(const std::string& text, const std::string& source) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(source, 0, printable(text),
                     fmt::format("expected key.path=value (for example {} gait.alpha=0.5)", source));
  Override ov;
  ov.source = source;
  ov.key = text.substr(0, eq);
  ov.value = text.substr(eq + 1);
  // key: dot-separated names of letters, digits and '_'
  const std::vector<std::string> parts = split(ov.key, '.');
  for (const auto& p : parts)
    if (p.empty() || !std::all_of(p.begin(), p.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
        }))
      throw InputError(source, 0, printable(ov.key.empty() ? text : ov.key),
                       "expected key.path=value with a key of dot-separated names (for example gait.alpha)");
  if (const std::string why = badUtf8(ov.value); !why.empty()) throw InputError(source, 0, ov.key, why);
  return ov;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& file, const std::vector<Override>& overrides) {
  YAML::Node root = loadDocument(yaml_text, file);
  // overrides act on the tree, so they are checked like the file's own keys
  for (const auto& ov : overrides) applyOverride(root, ov);
  Scenario sc;
  sc.file = file;
  sc.source.file = file;
  sc.source.overrides = overrides;
  std::string stem = std::filesystem::path(file).stem().string();
  if (stem.empty() || startsWith(file, "--")) stem = "scenario";
  sc.name = stem;
  sc.resolved = YAML::Node(YAML::NodeType::Map);
  // robot.links first: the size of every per-link list
  int links = sc.robot.links;
  {
    const YAML::Node robot = root["robot"];
    if (robot.IsDefined() && robot.IsMap() && robot["links"].IsDefined()) {
      double d = 0.0;
      if (readNumber(robot["links"], d) == NumberRead::kOk && d == std::floor(d) && d >= 2 && d <= 100000)
        links = static_cast<int>(d);
    }
  }
  Reader top(sc.source, root, "", sc.resolved, links);
  describe(top, sc);
  top.finish();
  validate(sc);
  return sc;
}

Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "cannot open the scenario file: no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, "", "cannot open the scenario file: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", fmt::format("cannot open the scenario file: {}", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the scenario file");
  return parseScenario(text.str(), path, overrides);
}

std::string resolvedYaml(const Scenario& scenario) {
  YAML::Emitter out;
  out << scenario.resolved;
  return std::string(out.c_str()) + "\n";
}

std::string controllerTag(const Scenario& s) {
  if (!s.controller.tag.empty()) return s.controller.tag;
  const GaitEntry* ge = gaitRegistry().find(s.gait.tag);
  return defaultControllerFor(ge ? ge->output : GaitOutput::kAngles);
}

std::string describeScenario(const Scenario& s) {
  // a fixed-step method by its step; an adaptive one by its tolerance (its dt is only the first step)
  const IntegratorParams& ip = s.integrator;
  const std::string step = isFixedStep(ip.type)
                               ? fmt::format("dt {} s", num(ip.dt))
                               : fmt::format("rtol {}{}", num(ip.rtol),
                                             ip.dt_max > 0.0 ? fmt::format(", dt_max {} s", num(ip.dt_max)) : "");
  return fmt::format("{} ({} links, {} plane, {} ground, {} gait, {} control, {} {}, {} s)", s.name, s.robot.links,
                     s.robot.plane == Plane::kVertical ? "vertical" : "horizontal", s.ground.tag, s.gait.tag,
                     controllerTag(s), integratorName(ip.type), step, num(s.run.duration));
}

}  // namespace snakesim

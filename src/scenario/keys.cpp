// The key lister: the second Archive over the same describe() functions.
// It writes one row per key (every variant's keys included), from which
// `snakesim keys` and docs/scenario_format.md's tables come.
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "snakesim/scenario/scenario.hpp"
#include "text.hpp"

namespace snakesim {

namespace {

using scenario_detail::join;
using scenario_detail::num;

std::string boundSuffix(Bound b) {
  switch (b) {
    case Bound::kPositive: return " > 0";
    case Bound::kNonNegative: return " >= 0";
    case Bound::kAny: break;
  }
  return "";
}

class Lister final : public Archive {
 public:
  Lister(std::vector<KeyRow>& rows, std::string path, std::vector<std::string> when)
      : rows_(rows), path_(std::move(path)), when_(std::move(when)), base_when_(when_.size()) {}

  bool has(const std::string&) const override { return false; }
  int links() const override { return 16; }
  bool listing() const override { return true; }
  void setContext(const std::string&) override {}
  void when(const std::string& condition) override {
    if (when_.size() > base_when_) when_.pop_back();
    if (!condition.empty()) when_.push_back(condition);
  }

  void number(const std::string& key, double& v, Bound b, const KeyInfo& info) override {
    row(key, "number" + boundSuffix(b), info, num(v));
  }
  std::optional<double> shorthand(const std::string& key, Bound b, const KeyInfo& info) override {
    row(key, "number" + boundSuffix(b), info, "not set");
    return std::nullopt;
  }
  void integer(const std::string& key, int& v, int min, int max, const KeyInfo& info) override {
    row(key, fmt::format("integer {}..{}", min, max), info, std::to_string(v));
  }
  void boolean(const std::string& key, bool& v, const KeyInfo& info) override {
    row(key, "true | false", info, v ? "true" : "false");
  }
  void text(const std::string& key, std::string& v, const KeyInfo& info) override {
    row(key, "text", info, v.empty() ? "\"\"" : v);
  }
  void choice(const std::string& key, std::string& v, const std::vector<std::string>& options,
              const KeyInfo& info) override {
    row(key, join(options, " | "), info, v);
  }
  void perItem(const std::string& key, std::vector<double>& v, int, const char* item, const std::string& keyword,
               Bound b, const KeyInfo& info) override {
    const std::string count = std::string(item) == "joint" ? "N-1" : "N";
    std::string type = fmt::format("number{} or list of {} (one per {})", boundSuffix(b), count, item);
    if (!keyword.empty()) type = keyword + ", or " + type;
    std::string def = keyword;
    if (!v.empty()) {
      std::vector<std::string> parts;
      for (double x : v) parts.push_back(num(x));
      def = v.size() == 1 ? parts[0] : "[" + join(parts, ", ") + "]";
    }
    row(key, type, info, def);
  }
  void ranges(const std::string& key, std::vector<Range>& v, int, const char* item, const std::string& keyword,
              const KeyInfo& info) override {
    const std::string count = std::string(item) == "joint" ? "N-1" : "N";
    std::string type = fmt::format("number > 0 (range [-x, x]), [lo, hi] (lo < hi) or list of {} [lo, hi] (one per {})",
                                   count, item);
    if (!keyword.empty()) type = keyword + ", or " + type;
    std::string def = keyword;
    if (!v.empty()) {
      std::vector<std::string> parts;
      for (const Range& r : v) parts.push_back(fmt::format("[{}, {}]", num(r.lo), num(r.hi)));
      def = v.size() == 1 ? parts[0] : "[" + join(parts, ", ") + "]";
    }
    row(key, type, info, def);
  }
  void list(const std::string& key, std::vector<double>& v, const char* what, const KeyInfo& info) override {
    std::vector<std::string> parts;
    for (double x : v) parts.push_back(num(x));
    row(key, fmt::format("list [{}]", what), info, "[" + join(parts, ", ") + "]");
  }
  void direction(const std::string& key, std::optional<Vec2>& v, const std::string& keyword,
                 const KeyInfo& info) override {
    row(key, keyword + " or list [x, y] (non-zero)", info, v ? fmt::format("[{}, {}]", num(v->x()), num(v->y())) : keyword);
  }
  void rows(const std::string& key, std::vector<std::vector<double>>& v, int, const char* what,
            const KeyInfo& info) override {
    row(key, fmt::format("list of rows [{}]", what), info, v.empty() ? "none" : fmt::format("{} rows", v.size()));
  }
  void polygons(const std::string& key, std::vector<std::vector<Vec2>>&, const KeyInfo& info) override {
    row(key, "list of closed polygons [[x, y], ...]", info, "none");
  }
  void section(const std::string& key, const std::function<void(Archive&)>& body, const KeyInfo& info,
               bool* present) override {
    row(key, "map", info, present ? "not set" : "");
    if (present) *present = false;
    Lister child(rows_, sub(key), when_);
    body(child);
  }
  void variant(const std::string& key, std::string& tag, std::any&, const RegistryBase& registry, const char*,
               const KeyInfo& info) override {
    row(key, join(registry.tags(), " | "), info, tag);
    for (const auto& t : registry.tags()) {
      const RegistryEntryBase* e = registry.findBase(t);
      std::vector<std::string> w = when_;
      w.push_back(fmt::format("{}: {}", key, t));
      Lister child(rows_, path_, w);
      std::any p = e->make_default();
      e->describe(child, p);
    }
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const override {
    throw std::logic_error(fmt::format("schema defaults are invalid at {}: {}", sub(key), what));
  }

 private:
  std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  void row(const std::string& key, std::string type, const KeyInfo& info, std::string def) {
    rows_.push_back({sub(key), join(when_, ", "), std::move(type), info.unit, std::move(def), info.meaning, info.source});
  }
  std::vector<KeyRow>& rows_;
  std::string path_;
  std::vector<std::string> when_;
  size_t base_when_;
};

std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::vector<KeyRow> scenarioKeys() {
  std::vector<KeyRow> rows;
  Scenario sc;
  sc.name = "scenario";
  Lister top(rows, "", {});
  describe(top, sc);
  return rows;
}

std::string scenarioKeysText(bool markdown) {
  const std::vector<KeyRow> rows = scenarioKeys();
  std::ostringstream out;
  if (!markdown) {
    for (const auto& r : rows) {
      out << r.key;
      if (!r.when.empty()) out << " [" << r.when << "]";
      out << ": " << r.type;
      if (!r.unit.empty()) out << " (" << r.unit << ")";
      if (!r.default_value.empty()) out << ", default " << r.default_value;
      out << " -- " << r.meaning;
      if (!r.source.empty()) out << " [" << r.source << "]";
      out << "\n";
    }
    return out.str();
  }
  // one table per map, in schema order
  std::vector<std::string> maps = {""};
  std::map<std::string, std::vector<const KeyRow*>> by_map;
  for (const auto& r : rows) {
    const auto dot = r.key.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : r.key.substr(0, dot);
    if (!by_map.count(parent) && parent != "") maps.push_back(parent);
    by_map[parent].push_back(&r);
  }
  for (const auto& m : maps) {
    if (!by_map.count(m)) continue;
    out << "### " << (m.empty() ? "Top level" : "`" + m + "`") << "\n\n";
    out << "| key | when | type | unit | default | meaning | source |\n|---|---|---|---|---|---|---|\n";
    for (const KeyRow* r : by_map[m]) {
      const auto dot = r->key.rfind('.');
      const std::string leaf = dot == std::string::npos ? r->key : r->key.substr(dot + 1);
      out << "| `" << leaf << "` | " << cell(r->when) << " | " << cell(r->type) << " | " << cell(r->unit) << " | "
          << cell(r->default_value) << " | " << cell(r->meaning) << " | " << cell(r->source) << " |\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace snakesim

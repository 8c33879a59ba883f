#include "snakesim/io/scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

namespace snakesim {

namespace {

std::string formatMessage(const std::string& file, int line, const std::string& key, const std::string& what) {
  std::string s = file;
  if (line > 0) s += fmt::format(":{}", line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + what;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string key, const std::string& what)
    : std::runtime_error(formatMessage(file, line, key, what)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(what),
      line_(line) {}

namespace {

// ---- small helpers ---------------------------------------------------------

// Shortest text that reads back as the same double.
std::string num(double v) { return fmt::format("{}", v); }

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i ? sep : "") + items[i];
  return s;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

std::vector<std::string> split(const std::string& s, char sep) {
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
size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const size_t cost = std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& word, const std::vector<std::string>& options) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& o : options) {
    const size_t d = editDistance(word, o);
    if (d < best_d) best_d = d, best = o;
  }
  return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

// What a node holds, for "expected X, got Y".
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return fmt::format("a list of {}", n.size());
  if (n.Tag() == "!") return fmt::format("the quoted text \"{}\"", n.Scalar());
  return fmt::format("'{}'", n.Scalar());
}

YAML::Mark markOf(const YAML::Node& n) {
  return n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
}

// A plain (unquoted) scalar that reads fully as a number.
enum class NumberRead { kOk, kNotNumber, kNotFinite };
NumberRead readNumber(const YAML::Node& n, double& out) {
  if (!n.IsDefined() || !n.IsScalar() || n.Tag() == "!") return NumberRead::kNotNumber;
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

// Bounds a number must respect.
enum class Bound { kAny, kPositive, kNonNegative };

const char* boundText(Bound b) {
  switch (b) {
    case Bound::kPositive: return "> 0";
    case Bound::kNonNegative: return ">= 0";
    case Bound::kAny: break;
  }
  return "";
}

bool within(double v, Bound b) {
  return b == Bound::kAny || (b == Bound::kPositive ? v > 0.0 : v >= 0.0);
}

// ---- the reader: error reporting with file, line and key --------------------

class Reader {
 public:
  Reader(std::string file, const std::vector<Override>& overrides) : file_(std::move(file)), overrides_(overrides) {}
  const std::string& file() const { return file_; }

  // The key path names the place; a value set from the command line is
  // reported as coming from there, anything else at its line in the file.
  [[noreturn]] void fail(const std::string& path, const YAML::Mark& mark, const std::string& what) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
      if (path == it->key || startsWith(path, it->key + ".") || startsWith(path, it->key + "["))
        throw InputError(it->source, 0, path, what);
    if (!mark.is_null()) throw InputError(file_, mark.line + 1, path, what);
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
      if (startsWith(it->key, path + ".")) throw InputError(it->source, 0, path, what);
    throw InputError(file_, 0, path, what);
  }

 private:
  std::string file_;
  const std::vector<Override>& overrides_;
};

// Value of a "one for all, or one per link" key: a single number, a list of
// n numbers, or a keyword (empty values) such as 'rod'.
struct PerLink {
  std::vector<double> values;
  bool keyword = false;
};

// One map of the scenario (robot, environment.ground, ...): reads typed
// values with defaults, checks them, and writes them into the resolved tree.
class Section {
 public:
  Section(const Reader& reader, YAML::Node node, std::string path, YAML::Node out, YAML::Mark mark)
      : r_(reader), node_(std::move(node)), path_(std::move(path)), out_(std::move(out)), mark_(mark) {}

  const std::string& path() const { return path_; }
  std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // The value node of key, undefined when absent.
  YAML::Node get(const std::string& key) const {
    if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& c = node_;
    return c[key];
  }
  bool has(const std::string& key) const { return get(key).IsDefined(); }
  // Where key is written (its value may start on a later line, or be empty).
  YAML::Mark markOfKey(const std::string& key) const {
    if (node_.IsDefined() && node_.IsMap())
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == key) return markOf(it->first);
    return mark_;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    r_.fail(sub(key), markOfKey(key), what);
  }

  // Every key must be one of `keys` (each at most once); `context` says
  // for what, e.g. " of ground model 'coulomb'".
  void allowOnly(const std::vector<std::string>& keys, const std::string& context = "") const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    std::map<std::string, int> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const YAML::Node& k = it->first;
      if (!k.IsScalar()) r_.fail(path_.empty() ? "(top level)" : path_, markOf(k), "keys must be plain names");
      const std::string name = k.Scalar();
      if (std::find(keys.begin(), keys.end(), name) == keys.end()) {
        const std::string what = keys.empty()
                                     ? fmt::format("unknown key: {} takes no keys", context.empty() ? path_ : context)
                                     : fmt::format("unknown key{}{}; expected one of: {}", context,
                                                   suggestion(name, keys), join(keys));
        r_.fail(sub(name), markOf(k), what);
      }
      const int line = markOf(k).line + 1;
      if (auto s = seen.find(name); s != seen.end())
        r_.fail(sub(name), markOf(k), s->second > 0 ? fmt::format("duplicate key (first given on line {})", s->second)
                                                    : "duplicate key");
      seen[name] = line;
    }
  }

  // A nested map (absent or empty = all defaults).
  Section section(const std::string& key) {
    const YAML::Node v = get(key);
    if (v.IsDefined() && !v.IsNull() && !v.IsMap()) fail(key, fmt::format("expected a map of keys, got {}", describe(v)));
    out_[key] = YAML::Node(YAML::NodeType::Map);
    YAML::Node child_out = out_[key];
    return Section(r_, v.IsDefined() && v.IsMap() ? v : YAML::Node(YAML::NodeType::Undefined), sub(key), child_out,
                   markOfKey(key));
  }

  double number(const std::string& key, double def, Bound bound, const char* unit = "") {
    double v = def;
    const YAML::Node n = get(key);
    if (n.IsDefined()) v = toNumber(key, n, bound, unit);
    out_[key] = num(v);
    return v;
  }

  int integer(const std::string& key, int def, int min, int max) {
    int v = def;
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      double d = 0.0;
      const auto read = readNumber(n, d);
      if (read != NumberRead::kOk || d != std::floor(d))
        fail(key, fmt::format("expected an integer, got {}", describe(n)));
      if (d < min || d > max) fail(key, fmt::format("must be an integer from {} to {}, got {}", min, max, n.Scalar()));
      v = static_cast<int>(d);
    }
    out_[key] = v;
    return v;
  }

  std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& options) {
    std::string v = def;
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      if (!n.IsScalar()) fail(key, fmt::format("expected one of {}, got {}", join(options, " | "), describe(n)));
      v = n.Scalar();
      if (std::find(options.begin(), options.end(), v) == options.end())
        fail(key, fmt::format("unknown value '{}'{}; expected one of: {}", v, suggestion(v, options),
                              join(options, " | ")));
    }
    out_[key] = v;
    return v;
  }

  std::string text(const std::string& key, const std::string& def) {
    std::string v = def;
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      if (n.IsNull()) v.clear();
      else if (!n.IsScalar()) fail(key, fmt::format("expected text, got {}", describe(n)));
      else v = n.Scalar();
    }
    out_[key] = v;
    return v;
  }

  // A number, a list of n numbers, or `keyword` (then values is empty).
  PerLink perLink(const std::string& key, int n, double def, const std::string& keyword, Bound bound,
                  const char* unit) {
    PerLink p;
    const YAML::Node v = get(key);
    const std::string expected =
        fmt::format("expected {}a number or a list of {} numbers (one per link)",
                    keyword.empty() ? "" : fmt::format("'{}', ", keyword), n);
    if (!v.IsDefined()) {
      if (keyword.empty()) {
        p.values = {def};
        out_[key] = num(def);
      } else {
        p.keyword = true;
        out_[key] = keyword;
      }
      return p;
    }
    if (v.IsScalar() && !keyword.empty() && v.Scalar() == keyword) {
      p.keyword = true;
      out_[key] = keyword;
      return p;
    }
    if (v.IsSequence()) {
      if (static_cast<int>(v.size()) != n)
        fail(key, fmt::format("expected {} values (one per link; robot.links is {}), got {}", n, n, v.size()));
      YAML::Node list(YAML::NodeType::Sequence);
      for (size_t i = 0; i < v.size(); ++i) {
        p.values.push_back(element(key, v[i], i, bound, unit));
        list.push_back(num(p.values.back()));
      }
      list.SetStyle(YAML::EmitterStyle::Flow);
      out_[key] = list;
      return p;
    }
    double d = 0.0;
    if (readNumber(v, d) == NumberRead::kNotNumber) fail(key, fmt::format("{}, got {}", expected, describe(v)));
    p.values = {toNumber(key, v, bound, unit)};
    out_[key] = num(p.values[0]);
    return p;
  }

  // A fixed-size list of numbers (pose, direction).
  std::vector<double> vector(const std::string& key, const std::vector<double>& def, const char* what) {
    std::vector<double> x = def;
    const YAML::Node v = get(key);
    if (v.IsDefined()) {
      if (!v.IsSequence() || v.size() != def.size())
        fail(key, fmt::format("expected a list of {} numbers ({}), got {}", def.size(), what, describe(v)));
      for (size_t i = 0; i < v.size(); ++i) x[i] = element(key, v[i], i, Bound::kAny, "");
    }
    YAML::Node list(YAML::NodeType::Sequence);
    for (double xi : x) list.push_back(num(xi));
    list.SetStyle(YAML::EmitterStyle::Flow);
    out_[key] = list;
    return x;
  }

  // Writes a value into the resolved tree directly.
  void put(const std::string& key, const YAML::Node& value) { out_[key] = value; }

 private:
  double toNumber(const std::string& key, const YAML::Node& n, Bound bound, const char* unit) const {
    double v = 0.0;
    switch (readNumber(n, v)) {
      case NumberRead::kNotNumber: fail(key, fmt::format("expected a number, got {}", describe(n)));
      case NumberRead::kNotFinite: fail(key, fmt::format("must be a finite number, got {}", describe(n)));
      case NumberRead::kOk: break;
    }
    if (!within(v, bound))
      fail(key, fmt::format("must be {}, got {}{}{}", boundText(bound), n.Scalar(), *unit ? " " : "", unit));
    return v;
  }

  double element(const std::string& key, const YAML::Node& e, size_t i, Bound bound, const char* unit) const {
    const std::string path = fmt::format("{}[{}]", sub(key), i);
    double v = 0.0;
    switch (readNumber(e, v)) {
      case NumberRead::kNotNumber: r_.fail(path, markOf(e), fmt::format("expected a number, got {}", describe(e)));
      case NumberRead::kNotFinite: r_.fail(path, markOf(e), fmt::format("must be a finite number, got {}", describe(e)));
      case NumberRead::kOk: break;
    }
    if (!within(v, bound))
      r_.fail(path, markOf(e),
              fmt::format("must be {}, got {}{}{}", boundText(bound), e.Scalar(), *unit ? " " : "", unit));
    return v;
  }

  const Reader& r_;
  YAML::Node node_;
  std::string path_;
  YAML::Node out_;
  YAML::Mark mark_;
};

// ---- --set overrides ---------------------------------------------------------

YAML::Node loadValue(const Override& ov) {
  try {
    return YAML::Load(ov.value);
  } catch (const YAML::Exception& e) {
    throw InputError(ov.source, 0, ov.key, fmt::format("cannot read the value '{}' as YAML: {}", ov.value, e.msg));
  }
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

// ---- the scenario tree -------------------------------------------------------

const std::vector<std::string> kTopKeys = {"name", "description", "robot", "environment", "gait",
                                           "controller", "integrator", "initial", "run", "output", "model"};

Scenario readScenario(YAML::Node root, const std::string& file, const std::vector<Override>& overrides) {
  const Reader reader(file, overrides);
  Scenario sc;
  sc.file = file;
  sc.resolved = YAML::Node(YAML::NodeType::Map);
  Section top(reader, root, "", sc.resolved, markOf(root));
  top.allowOnly(kTopKeys);

  // name: it names the output folder, so a plain file name
  std::string stem = std::filesystem::path(file).stem().string();
  if (stem.empty() || startsWith(file, "--")) stem = "scenario";
  sc.name = top.text("name", stem);
  if (sc.name.empty() || sc.name == "." || sc.name == ".." ||
      !std::all_of(sc.name.begin(), sc.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      }))
    top.fail("name", fmt::format("must be a plain name of letters, digits, '_', '-' and '.' (it names the output "
                                 "folder), got '{}'", sc.name));
  sc.description = top.text("description", "");

  // robot: a chain of N links (model/model.hpp SnakeParams)
  YAML::Mark plane_mark = YAML::Mark::null_mark();
  {
    Section robot = top.section("robot");
    robot.allowOnly({"links", "link_length", "link_mass", "link_inertia", "com_offset", "plane", "actuators"});
    SnakeParams& p = sc.robot;
    p.links = robot.integer("links", 16, 2, 100000);
    const int n = p.links;
    p.length = robot.perLink("link_length", n, 0.1, "", Bound::kPositive, "m").values;
    p.mass = robot.perLink("link_mass", n, 0.1, "", Bound::kPositive, "kg").values;
    p.inertia = robot.perLink("link_inertia", n, 0.0, "rod", Bound::kPositive, "kg m^2").values;
    p.com_offset = robot.perLink("com_offset", n, 0.0, "center", Bound::kNonNegative, "m").values;
    // the centre of mass lies on the link, between its joints
    auto at = [](const std::vector<double>& v, int i) { return v.size() == 1 ? v[0] : v[i]; };
    for (int i = 0; i < n && !p.com_offset.empty(); ++i)
      if (at(p.com_offset, i) > at(p.length, i))
        robot.fail("com_offset", fmt::format("{} m is beyond the end of link {} (length {} m)", at(p.com_offset, i),
                                             i + 1, at(p.length, i)));
    p.plane = robot.choice("plane", "horizontal", {"horizontal", "vertical"}) == "vertical" ? Plane::kVertical
                                                                                          : Plane::kHorizontal;
    plane_mark = robot.markOfKey("plane");
    sc.actuators = parseActuatorSpec(robot.get("actuators"), robot.sub("actuators"), sc.resolved["robot"]["actuators"],
                                     [&](const std::string& k, const YAML::Mark& m, const std::string& w) { reader.fail(k, m, w); });
  }

  // environment: gravity and ground friction
  Section env = top.section("environment");
  env.allowOnly({"gravity", "ground", "terrain", "water"});
  sc.terrain = parseTerrainSpec(env.get("terrain"), env.sub("terrain"), sc.resolved["environment"]["terrain"],
                                [&](const std::string& k, const YAML::Mark& m, const std::string& w) { reader.fail(k, m, w); });
  sc.robot.g = env.number("gravity", 9.81, Bound::kNonNegative, "m/s^2");
  Section ground = env.section("ground");
  const std::string model = ground.choice("model", "coulomb", {"none", "viscous", "coulomb", "coulomb_static"});
  {
    // keys of each model; 'isotropic' sets the tangential and normal coefficient at once
    std::vector<std::string> keys = {"model"};
    std::vector<std::string> pair;  // the (t, n) coefficients isotropic sets
    if (model == "viscous") keys = {"model", "isotropic", "c_t", "c_n"}, pair = {"c_t", "c_n"};
    if (model == "coulomb")
      keys = {"model", "isotropic", "mu_t", "mu_n", "v_threshold", "form"}, pair = {"mu_t", "mu_n"};
    if (model == "coulomb_static")
      keys = {"model", "isotropic", "mu_t", "mu_n", "f_static_t", "f_static_n", "l_t", "l_n",
              "damping_t", "damping_n", "v_threshold"},
      pair = {"mu_t", "mu_n"};
    ground.allowOnly(keys, fmt::format(" of ground model '{}'", model));
    std::optional<double> iso;
    if (ground.has("isotropic")) {
      for (const auto& k : pair)
        if (ground.has(k))
          ground.fail("isotropic", fmt::format("sets both {} and {}; give either isotropic or {}", pair[0], pair[1], k));
      double d = 0.0;
      const YAML::Node v = ground.get("isotropic");
      if (readNumber(v, d) != NumberRead::kOk) ground.fail("isotropic", fmt::format("expected a number, got {}", describe(v)));
      if (d < 0.0) ground.fail("isotropic", fmt::format("must be >= 0, got {}", v.Scalar()));
      iso = d;
    }
    auto coef = [&](const std::string& key, double def, const char* unit) {
      return ground.number(key, iso ? *iso : def, Bound::kNonNegative, unit);
    };
    sc.ground.enabled = model != "none";
    if (model == "viscous") {
      // paper 002 eq 16, per unit mass
      const ViscousFriction d;
      ViscousFriction p;
      p.c_t = coef("c_t", d.c_t, "1/s");
      p.c_n = coef("c_n", d.c_n, "1/s");
      sc.ground.law = p;
    } else if (model == "coulomb") {
      // paper 002 eq 15
      const CoulombFriction d;
      CoulombFriction p;
      p.mu_t = coef("mu_t", d.mu_t, "");
      p.mu_n = coef("mu_n", d.mu_n, "");
      p.v_c = ground.number("v_threshold", d.v_c, Bound::kPositive, "m/s");
      // per_component: paper 002 eq 15 axis by axis; vector: the same law on
      // the slip speed |v|, whose equal-coefficient case is isotropic Coulomb
      // friction (friction.hpp). 'isotropic' defaults to the vector form.
      const std::string form = ground.choice("form", iso ? "vector" : "per_component", {"per_component", "vector"});
      p.per_component = form == "per_component";
      sc.ground.law = p;
    } else if (model == "coulomb_static") {
      // paper 004 eq 4
      const StaticCoulombFriction d;
      StaticCoulombFriction p;
      p.mu_t = coef("mu_t", d.mu_t, "");
      p.mu_n = coef("mu_n", d.mu_n, "");
      p.f_s_t = ground.number("f_static_t", d.f_s_t, Bound::kNonNegative, "N");
      p.f_s_n = ground.number("f_static_n", d.f_s_n, Bound::kNonNegative, "N");
      p.l_t = ground.number("l_t", d.l_t, Bound::kNonNegative, "m");
      p.l_n = ground.number("l_n", d.l_n, Bound::kNonNegative, "m");
      p.c_s_t = ground.number("damping_t", d.c_s_t, Bound::kNonNegative, "N s/m");
      p.c_s_n = ground.number("damping_n", d.c_s_n, Bound::kNonNegative, "N s/m");
      p.v_reg = ground.number("v_threshold", d.v_reg, Bound::kPositive, "m/s");
      sc.ground.law = p;
    }
  }
  // ground friction on a vertical plane needs terrain contact
  if (sc.robot.plane == Plane::kVertical && sc.ground.enabled) {
    const std::string what =
        fmt::format("ground friction '{}' acts on a horizontal plane only; on a vertical plane the ground is "
                    "terrain contact (environment.terrain): set environment.ground.model: none or robot.plane: "
                    "horizontal", model);
    if (ground.has("model")) ground.fail("model", what);
    reader.fail("robot.plane", plane_mark, what);
  }

  // gait: joint references or open-loop torques (gaits/gait.hpp)
  Section gait = top.section("gait");
  const std::string gait_type = gait.choice("type", "serpenoid", {"none", "serpenoid", "sinusoid", "torque_wave", "pedal_wave"});
  const std::string gait_ctx = fmt::format(" of gait type '{}'", gait_type);
  if (gait_type == "none") {
    gait.allowOnly({"type"}, gait_ctx);
    sc.gait = NoGait{};
  } else if (gait_type == "serpenoid") {
    gait.allowOnly({"type", "alpha", "K_n", "body_length", "speed", "accel", "profile_T"}, gait_ctx);
    const SerpenoidGait d;
    SerpenoidGait g;
    g.alpha = gait.number("alpha", d.alpha, Bound::kAny, "rad");
    g.K_n = gait.number("K_n", d.K_n, Bound::kPositive, "");
    g.body_length = gait.number("body_length", d.body_length, Bound::kNonNegative, "m");
    g.speed = gait.number("speed", d.speed, Bound::kAny, "m/s");
    g.accel = gait.number("accel", d.accel, Bound::kNonNegative, "m/s^2");
    g.profile_T = gait.number("profile_T", d.profile_T, Bound::kPositive, "s");
    sc.gait = g;
  } else if (gait_type == "sinusoid") {
    gait.allowOnly({"type", "alpha", "omega", "delta", "phi0", "pattern"}, gait_ctx);
    const SinusoidGait d;
    SinusoidGait g;
    g.alpha = gait.number("alpha", d.alpha, Bound::kAny, "rad");
    g.omega = gait.number("omega", d.omega, Bound::kAny, "rad/s");
    g.delta = gait.number("delta", d.delta, Bound::kAny, "rad");
    g.phi0 = gait.number("phi0", d.phi0, Bound::kAny, "rad");
    g.scaling = gait.choice("pattern", "lateral_undulation", {"lateral_undulation", "eel_like"}) == "eel_like"
                    ? SinusoidGait::Scaling::kEelLike
                    : SinusoidGait::Scaling::kLateralUndulation;
    sc.gait = g;
  } else if (gait_type == "pedal_wave") {
    sc.gait = parsePedalWaveGait(top.get("gait"), "gait", sc.resolved["gait"], sc.robot.links - 1,
                                 [&](const std::string& k, const YAML::Mark& m, const std::string& w) { reader.fail(k, m, w); });
  } else {
    gait.allowOnly({"type", "tau_max", "omega"}, gait_ctx);
    const TorqueWaveGait d;
    TorqueWaveGait g;
    g.tau_max = gait.number("tau_max", d.tau_max, Bound::kAny, "N m");
    g.omega = gait.number("omega", d.omega, Bound::kAny, "rad/s");
    sc.gait = g;
  }

  // controller: a torque gait runs open loop, a gait of joint angles is tracked
  {
    Section ctl = top.section("controller");
    std::vector<std::string> ctl_keys = {"type", "kp", "kd", "tau_limit"};
    ctl_keys.insert(ctl_keys.end(), adaptiveGaitKeys().begin(), adaptiveGaitKeys().end());
    ctl.allowOnly(ctl_keys);
    const JointController d;
    const std::string def_type = gait_type == "torque_wave" ? "open_loop" : "computed_torque";
    const std::string type = ctl.choice("type", def_type, {"computed_torque", "pd_torque", "open_loop", "motor_pd", "adaptive_pedal"});
    JointController& c = sc.controller;
    c.type = type == "motor_pd"         ? JointController::Type::kMotorPd
             : type == "adaptive_pedal" ? JointController::Type::kAdaptivePedal
             : type == "open_loop"      ? JointController::Type::kOpenLoopTorque
             : type == "pd_torque" ? JointController::Type::kPdTorque
                                   : JointController::Type::kComputedTorque;
    c.kp = ctl.number("kp", d.kp, Bound::kNonNegative, "");
    c.kd = ctl.number("kd", d.kd, Bound::kNonNegative, "");
    c.tau_limit = ctl.number("tau_limit", d.tau_limit, Bound::kNonNegative, "N m");
    c.adaptive = parseAdaptiveGait(top.get("controller"), "controller", sc.resolved["controller"], sc.robot.links - 1,
                                   type == "adaptive_pedal",
                                   [&](const std::string& k, const YAML::Mark& m, const std::string& w) { reader.fail(k, m, w); });
    auto mismatch = [&](const std::string& what) {
      if (ctl.has("type")) ctl.fail("type", what);
      gait.fail("type", what);
    };
    if ((type == "motor_pd" || type == "adaptive_pedal") && !sc.actuators.series_elastic)
      mismatch(fmt::format("controller '{}' drives series elastic actuators (paper 000 eq 33): set robot.actuators.type: "
                           "series_elastic", type));
    if (type == "adaptive_pedal" && gait_type != "pedal_wave")
      mismatch("controller 'adaptive_pedal' adapts a pedal_wave gait (paper 000 eq 35): set gait.type: pedal_wave");
    if (type == "open_loop" && gait_type != "torque_wave" && gait_type != "none")
      mismatch(fmt::format("open_loop applies a torque gait, but gait '{}' gives joint angles: use computed_torque "
                           "or pd_torque", gait_type));
    if (type != "open_loop" && gait_type == "torque_wave")
      mismatch(fmt::format("gait 'torque_wave' gives open-loop torques, but controller '{}' tracks joint angles: use "
                           "open_loop", type));
  }

  // integrator (integrators/integrator.hpp)
  {
    Section in = top.section("integrator");
    in.allowOnly({"method", "dt", "rtol", "atol", "dt_min", "dt_max"});
    const IntegratorParams d;
    IntegratorParams& p = sc.integrator;
    const std::string method = in.choice("method", "rk4", {"rk4", "semi_implicit_euler", "dormand_prince", "trbdf2", "bdf"});
    p.type = method == "trbdf2"                ? IntegratorParams::Type::kTrBdf2
             : method == "bdf"                 ? IntegratorParams::Type::kBdf
             : method == "dormand_prince"      ? IntegratorParams::Type::kDormandPrince
             : method == "semi_implicit_euler" ? IntegratorParams::Type::kSemiImplicitEuler
                                               : IntegratorParams::Type::kRK4;
    p.dt = in.number("dt", d.dt, Bound::kPositive, "s");
    p.rtol = in.number("rtol", d.rtol, Bound::kPositive, "");
    p.atol = in.number("atol", d.atol, Bound::kPositive, "");
    p.dt_min = in.number("dt_min", d.dt_min, Bound::kPositive, "s");
    p.dt_max = in.number("dt_max", d.dt_max, Bound::kNonNegative, "s");
    if (p.type == IntegratorParams::Type::kDormandPrince && p.dt_min > p.dt)
      in.fail("dt_min", fmt::format("must not exceed integrator.dt ({} s), got {} s", p.dt, p.dt_min));
    // initial state
    Section init = top.section("initial");
    init.allowOnly({"pose", "joints", "base_velocity"});
    const std::vector<double> pose = init.vector("pose", {0.0, 0.0, 0.0}, "x m, y m, heading rad");
    sc.initial.base_pose = Vec3(pose[0], pose[1], pose[2]);
    sc.initial.joints_on_reference = init.choice("joints", "reference", {"reference", "straight"}) == "reference";
    sc.initial.base_from_momentum =
        init.choice("base_velocity", "zero_momentum", {"zero_momentum", "zero"}) == "zero_momentum";
    // run length
    Section run = top.section("run");
    run.allowOnly({"duration"});
    sc.run.duration = run.number("duration", 10.0, Bound::kPositive, "s");
    if (p.dt > sc.run.duration)
      in.fail("dt", fmt::format("step {} s is longer than run.duration ({} s)", p.dt, sc.run.duration));
  }

  // output: trajectory rate and the forward direction of the metrics
  {
    Section out = top.section("output");
    out.allowOnly({"rate", "forward"});
    sc.run.output_rate = out.number("rate", 100.0, Bound::kNonNegative, "Hz");
    const YAML::Node fwd = out.get("forward");
    if (!fwd.IsDefined() || fwd.IsNull() || (fwd.IsScalar() && fwd.Scalar() == "initial")) {
      out.put("forward", YAML::Node("initial"));
    } else {
      if (!fwd.IsSequence()) out.fail("forward", fmt::format("expected 'initial' or a list [x, y], got {}", describe(fwd)));
      const std::vector<double> f = out.vector("forward", {1.0, 0.0}, "x, y");
      const Vec2 e(f[0], f[1]);
      if (!(e.norm() > 0.0)) out.fail("forward", "must be a non-zero direction [x, y]");
      sc.run.forward = e.normalized();
    }
  }
  // model and environment.water (io/scenario_water.cpp), checked against the rest
  sc.water = parseWaterSpec(root, sc.resolved, sc,
                            [&](const std::string& k, const YAML::Mark& m, const std::string& w) { reader.fail(k, m, w); });
  return sc;
}

// Loads one YAML document, turning syntax errors into InputError.
YAML::Node loadDocument(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "", fmt::format("YAML syntax error: {}", e.msg));
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "", fmt::format("cannot read YAML: {}", e.msg));
  }
  if (docs.empty() || docs[0].IsNull())
    throw InputError(file, 0, "", "the scenario is empty; expected a map with the keys " + join(kTopKeys));
  if (docs.size() > 1)
    throw InputError(file, docs[1].Mark().line + 1, "", "more than one YAML document ('---'); a scenario is one");
  if (!docs[0].IsMap())
    throw InputError(file, docs[0].Mark().line + 1, "",
                     fmt::format("expected a map with the keys {}, got {}", join(kTopKeys), describe(docs[0])));
  return docs[0];
}

}  // namespace

Override parseOverride(const std::string& text, const std::string& source) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(source, 0, text, fmt::format("expected key.path=value (for example {} gait.alpha=0.5)", source));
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
      throw InputError(source, 0, ov.key.empty() ? text : ov.key,
                       "expected key.path=value with a key of dot-separated names (for example gait.alpha)");
  return ov;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& file, const std::vector<Override>& overrides) {
  YAML::Node root = loadDocument(yaml_text, file);
  // overrides act on the tree, so they are checked like the file's own keys
  for (const auto& ov : overrides) applyOverride(root, ov);
  return readScenario(root, file, overrides);
}

Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path, 0, "", "cannot open the scenario file: no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, "", "cannot open the scenario file: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", fmt::format("cannot open the scenario file: {}", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read the scenario file");
  return parseScenario(text.str(), path, overrides);
}

std::unique_ptr<System> buildSystem(const Scenario& scenario) {
  Model model = buildSnake(scenario.robot);
  std::vector<std::unique_ptr<ForceElement>> elements;
  // ground friction acts on a horizontal plane (the loader rejects it on a vertical one)
  if (scenario.ground.enabled) {
    if (scenario.robot.plane != Plane::kHorizontal)
      throw InputError(scenario.file, 0, "environment.ground.model",
                       "ground friction acts on a horizontal plane only (a vertical plane needs terrain contact)");
    elements.push_back(std::make_unique<GroundFriction>(scenario.ground.law));
  }
  addTerrainAndActuators(scenario.terrain, scenario.actuators, model, elements);
  addWater(scenario.water, elements);
  return std::make_unique<System>(std::move(model), std::move(elements), scenario.gait, scenario.controller);
}

Data initialData(const Scenario& scenario, const System& system) {
  Data data = system.makeData();
  system.setInitialState(data, 0.0, scenario.initial.base_pose, scenario.initial.joints_on_reference,
                         scenario.initial.base_from_momentum);
  return data;
}

std::string resolvedYaml(const Scenario& scenario) {
  YAML::Emitter out;
  out << scenario.resolved;
  return std::string(out.c_str()) + "\n";
}

std::string groundModelName(const GroundSpec& ground) {
  if (!ground.enabled) return "none";
  if (std::holds_alternative<ViscousFriction>(ground.law)) return "viscous";
  if (std::holds_alternative<CoulombFriction>(ground.law)) return "coulomb";
  return "coulomb_static";
}

std::string gaitName(const Gait& gait) {
  if (std::holds_alternative<SerpenoidGait>(gait)) return "serpenoid";
  if (std::holds_alternative<SinusoidGait>(gait)) return "sinusoid";
  if (std::holds_alternative<TorqueWaveGait>(gait)) return "torque_wave";
  if (std::holds_alternative<PedalWaveGait>(gait)) return "pedal_wave";
  return "none";
}

std::string controllerName(JointController::Type type) {
  switch (type) {
    case JointController::Type::kComputedTorque: return "computed_torque";
    case JointController::Type::kPdTorque: return "pd_torque";
    case JointController::Type::kOpenLoopTorque: return "open_loop";
    case JointController::Type::kMotorPd: return "motor_pd";
    case JointController::Type::kAdaptivePedal: return "adaptive_pedal";
  }
  return "unknown";
}

std::string describeScenario(const Scenario& s) {
  return fmt::format("{} ({} links, {} plane, {} ground, {} gait, {} control, {} dt {} s, {} s)", s.name, s.robot.links,
                     s.robot.plane == Plane::kVertical ? "vertical" : "horizontal", groundModelName(s.ground),
                     gaitName(s.gait), controllerName(s.controller.type), integratorName(s.integrator.type),
                     num(s.integrator.dt), num(s.run.duration));
}

}  // namespace snakesim

#pragma once
/// The scenario schema, declared once (Drake's `Serialize(Archive*)` pattern,
/// multibody_plant_config.h; MuJoCo's src/xml/mjcf.schema).
///
/// Every parameter struct has one `describe(Archive&, Params&)` that names
/// each field once: key, type, unit, default (the struct's initial value),
/// bound, meaning, paper and equation. Archives walk it:
///  - the scenario reader (io/scenario.cpp) reads a YAML map into the struct,
///    checks types and bounds, rejects unknown and duplicate keys and writes
///    the resolved tree;
///  - the key lister (`snakesim keys [--markdown]`, docs/scenario_format.md)
///    writes one table row per key.
/// Variants (ground model, gait, controller, actuators) are chosen by a tag
/// and looked up in a Registry (schema/registry.hpp). Rules that tie fields
/// of different sections together live in validate(const Scenario&)
/// (io/scenario.hpp) and nowhere else.
#include <any>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "snakesim/spatial/spatial.hpp"

namespace snakesim {

/// What a number must respect.
enum class Bound { kAny, kPositive, kNonNegative };

/// A closed interval [lo, hi] (lo < hi), e.g. a joint's limits (rad).
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

/// Documentation of one key: unit (SI, "" for dimensionless), meaning and
/// source ("paper 002 eq 15", or why the default was chosen).
struct KeyInfo {
  const char* unit = "";
  const char* meaning = "";
  const char* source = "";
};

class RegistryBase;

/// The visitor every describe() is written against.
class Archive {
 public:
  virtual ~Archive() = default;

  /// True when the key is given in the map being read (always false when
  /// listing keys). For defaults that depend on what else is given.
  virtual bool has(const std::string& key) const = 0;
  /// robot.links as read so far (the default when listing keys): the size of
  /// per-link lists; per-joint lists have links() - 1 entries.
  virtual int links() const = 0;

  /// A finite number within `bound`.
  virtual void number(const std::string& key, double& value, Bound bound, const KeyInfo& info) = 0;
  /// A number given as a shorthand for others: read, never echoed into the
  /// resolved tree (which holds the values it set). Empty when absent.
  virtual std::optional<double> shorthand(const std::string& key, Bound bound, const KeyInfo& info) = 0;
  /// An integer in [min, max].
  virtual void integer(const std::string& key, int& value, int min, int max, const KeyInfo& info) = 0;
  virtual void boolean(const std::string& key, bool& value, const KeyInfo& info) = 0;
  /// Free text (valid UTF-8, no control characters).
  virtual void text(const std::string& key, std::string& value, const KeyInfo& info) = 0;
  /// One of `options`.
  virtual void choice(const std::string& key, std::string& value, const std::vector<std::string>& options,
                      const KeyInfo& info) = 0;
  /// One number for every item, a list of `count` numbers (one per `item`:
  /// "link" or "joint"), or, when `keyword` is not empty, that word (value
  /// is then left empty). An empty value with no keyword means "one value"
  /// and is an error; the default is value as given.
  virtual void perItem(const std::string& key, std::vector<double>& value, int count, const char* item,
                       const std::string& keyword, Bound bound, const KeyInfo& info) = 0;
  /// Ranges [lo, hi], lo < hi: `keyword` (value left empty), one number
  /// x > 0 (the range [-x, x] for every item), one pair [lo, hi] for every
  /// item, or a list of `count` pairs (one per `item`, e.g. "joint"). value
  /// holds one range (every item) or `count`; the default is value as given.
  virtual void ranges(const std::string& key, std::vector<Range>& value, int count, const char* item,
                      const std::string& keyword, const KeyInfo& info) = 0;
  /// A fixed-size list of numbers (size of value on entry); `what` names the entries.
  virtual void list(const std::string& key, std::vector<double>& value, const char* what, const KeyInfo& info) = 0;
  /// `keyword` (value empty) or a list [x, y] (value set).
  virtual void direction(const std::string& key, std::optional<Vec2>& value, const std::string& keyword,
                         const KeyInfo& info) = 0;
  /// A list of rows, each a list of `width` numbers (`what` names them, e.g.
  /// "t s, 1L, 1R, ..."); empty when absent. The reader records each row's
  /// line, so fail(key + "[k]", ...) names row k (0-based) at its own line.
  virtual void rows(const std::string& key, std::vector<std::vector<double>>& value, int width, const char* what,
                    const KeyInfo& info) = 0;
  /// A list of closed polygons, each a list of [x, y] vertices (m).
  virtual void polygons(const std::string& key, std::vector<std::vector<Vec2>>& value, const KeyInfo& info) = 0;
  /// A nested map, described by `body` (absent or empty: all defaults).
  /// `present`, if given, is set to whether the map is given.
  virtual void section(const std::string& key, const std::function<void(Archive&)>& body, const KeyInfo& info,
                       bool* present = nullptr) = 0;
  /// A registered variant chosen by the tag at `key` (e.g. model, type) in
  /// this map; its parameters are the other keys of the same map.
  /// `what` names the kind for messages ("ground model", "gait type").
  virtual void variant(const std::string& key, std::string& tag, std::any& params, const RegistryBase& registry,
                       const char* what, const KeyInfo& info) = 0;

  /// Names this map for "unknown key" messages, e.g. " of environment.water
  /// for model control_oriented" (a variant sets " of ground model 'coulomb'").
  virtual void setContext(const std::string& context) = 0;
  /// True when listing keys (docs): describe() then shows every alternative.
  virtual bool listing() const { return false; }
  /// Listing only: the rows that follow apply when `condition` holds
  /// (e.g. "model: control_oriented"); "" ends it.
  virtual void when(const std::string& /*condition*/) {}

  /// Reports bad input at `key` of this map (reader: throws InputError with
  /// file, line and key). Never returns.
  [[noreturn]] virtual void fail(const std::string& key, const std::string& what) const = 0;
};

/// Reads an enum through its names.
template <class E>
void enumeration(Archive& a, const std::string& key, E& value, const std::vector<std::pair<std::string, E>>& names,
                 const KeyInfo& info) {
  std::string text;
  std::vector<std::string> options;
  for (const auto& [n, e] : names) {
    options.push_back(n);
    if (e == value && text.empty()) text = n;
  }
  a.choice(key, text, options, info);
  for (const auto& [n, e] : names)
    if (n == text) value = e;
}

/// A registered component's tag and parameters (one of a Registry's
/// parameter structs), as a scenario holds it.
struct ComponentSpec {
  std::string tag;
  std::any params;

  ComponentSpec() = default;
  ComponentSpec(std::string t, std::any p) : tag(std::move(t)), params(std::move(p)) {}
  /// From a parameter struct that names its tag (`static constexpr const
  /// char* kTag`), so `System(model, elements, SerpenoidGait{...}, ...)` reads naturally.
  template <class P, class = decltype(P::kTag)>
  ComponentSpec(P p) : tag(P::kTag), params(std::move(p)) {}  // NOLINT: implicit on purpose

  template <class P>
  bool is() const { return std::any_cast<P>(&params) != nullptr; }
  /// The parameters as P; throws std::logic_error naming the tag otherwise.
  template <class P>
  const P& get() const {
    if (const P* p = std::any_cast<P>(&params)) return *p;
    throw std::logic_error("component '" + tag + "' does not hold the requested parameter type");
  }
  template <class P>
  P& get() {
    if (P* p = std::any_cast<P>(&params)) return *p;
    throw std::logic_error("component '" + tag + "' does not hold the requested parameter type");
  }
};

}  // namespace snakesim

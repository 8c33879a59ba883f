#pragma once
/// Registries of components chosen by tag in scenario files (Drake's
/// AddForceElement, MuJoCo's plugins). Each kind (ground model, gait,
/// controller, actuators) has one registry, filled on first use by the
/// registration lines of its folder (src/<folder>/registry.cpp: one line per
/// component). A program or test may add its own component before loading a
/// scenario: `gaitRegistry().add(...)`. Registries are read-only once
/// scenarios are being read, so threads may share them.
#include <any>
#include <deque>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "snakesim/schema/schema.hpp"

namespace snakesim {

/// What the schema needs of every registered variant.
struct RegistryEntryBase {
  std::string tag;      ///< the name in scenario files
  std::string meaning;  ///< one line for the key tables, with paper and equation
  std::function<std::any()> make_default;                 ///< the parameter struct at its defaults
  std::function<void(Archive&, std::any&)> describe;      ///< its fields
};

/// Fills make_default and describe from a parameter struct P with a free
/// function describe(Archive&, P&).
template <class P>
void describeWith(RegistryEntryBase& e) {
  e.make_default = [] { return std::any(P{}); };
  e.describe = [](Archive& a, std::any& p) { describe(a, std::any_cast<P&>(p)); };
}

class RegistryBase {
 public:
  virtual ~RegistryBase() = default;
  /// "ground model", "gait type", ...
  virtual const std::string& kind() const = 0;
  /// Tags in registration order.
  virtual std::vector<std::string> tags() const = 0;
  virtual const RegistryEntryBase* findBase(const std::string& tag) const = 0;
};

template <class Entry>
class Registry final : public RegistryBase {
 public:
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}
  const std::string& kind() const override { return kind_; }

  /// Adds a component; throws std::logic_error when the tag is taken.
  void add(Entry entry) {
    if (find(entry.tag)) throw std::logic_error(kind_ + " '" + entry.tag + "' is registered twice");
    entries_.push_back(std::move(entry));
  }
  const Entry* find(const std::string& tag) const {
    for (const auto& e : entries_)
      if (e.tag == tag) return &e;
    return nullptr;
  }
  /// Throws std::invalid_argument naming the known tags when absent.
  const Entry& at(const std::string& tag) const {
    if (const Entry* e = find(tag)) return *e;
    std::string known;
    for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.tag;
    throw std::invalid_argument("unknown " + kind_ + " '" + tag + "' (registered: " + known + ")");
  }
  std::vector<std::string> tags() const override {
    std::vector<std::string> t;
    for (const auto& e : entries_) t.push_back(e.tag);
    return t;
  }
  const RegistryEntryBase* findBase(const std::string& tag) const override { return find(tag); }

 private:
  std::string kind_;
  std::deque<Entry> entries_;  // stable addresses
};

}  // namespace snakesim

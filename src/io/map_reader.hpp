#pragma once
// A typed reader's common part over one YAML map node of a scenario section
// (private to src/io): the dotted key path, unknown-key checks and errors that
// name file, line and key through the scenario's ScenarioFail callback.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "snakesim/io/scenario.hpp"

namespace snakesim::io_detail {

class MapReaderBase {
 public:
  MapReaderBase(const YAML::Node& node, std::string path, const ScenarioFail& fail)
      : node_(node), path_(std::move(path)), fail_(fail) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) fail_(path_, node_.Mark(), "expected a map of keys");
  }
  std::string sub(const std::string& key) const { return path_ + "." + key; }
  YAML::Node get(const std::string& key) const {
    if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& c = node_;
    return c[key];
  }
  bool has(const std::string& key) const { return get(key).IsDefined(); }
  /// Line of the key, else of the map, for messages.
  YAML::Mark markOf(const std::string& key) const {
    if (node_.IsDefined() && node_.IsMap())
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == key) return it->first.Mark();
    return node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark();
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    fail_(sub(key), markOf(key), what);
    throw std::logic_error("ScenarioFail returned");
  }
  /// Fails on the first key not in `keys`.
  void allowOnly(const std::vector<std::string>& keys, const std::string& context) const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string list;
        for (const auto& s : keys) list += (list.empty() ? "" : ", ") + s;
        fail_(sub(k), it->first.Mark(), fmt::format("unknown key{}; expected one of: {}", context, list));
        throw std::logic_error("ScenarioFail returned");
      }
    }
  }
  const YAML::Node& node() const { return node_; }

 protected:
  YAML::Node node_;
  std::string path_;
  const ScenarioFail& fail_;
};

}  // namespace snakesim::io_detail

#pragma once
/// Environment accumulators: each maps a pure force law to body wrenches in
/// data.f_ext (and generalised forces in data.qfrc_passive). A law with state
/// (paper 004 eq 4) declares states in data.act and writes their rates.
#include <memory>
#include <string>
#include <vector>

#include "snakesim/model/data.hpp"

namespace snakesim {

class ForceElement {
 public:
  virtual ~ForceElement() = default;
  virtual std::string name() const = 0;
  /// Number of states this element keeps in data.act.
  virtual int numStates(const Model& /*model*/) const { return 0; }
  /// Number of event-updated states it keeps in data.memory (from
  /// memoryOffset()); apply() may rewrite them, the integrators never touch them.
  virtual int numMemory(const Model& /*model*/) const { return 0; }
  /// Their values at the start of a run (numMemory() entries).
  virtual void initialMemory(const Model& /*model*/, double* /*memory*/) const {}
  /// Where its data.memory entries start; set once by the System that owns it.
  void setMemoryOffset(int offset) { memory_offset_ = offset; }
  int memoryOffset() const { return memory_offset_; }
  /// Inertia the element adds to the model (added mass); called once when the
  /// System is assembled.
  virtual void addInertia(Model& /*model*/) const {}
  /// Adds wrenches to data.f_ext / data.qfrc_passive and writes
  /// data.act_dot[act_offset ...]. Needs forwardKinematics. Allocates nothing.
  virtual void apply(const Model& model, Data& data, int act_offset) const = 0;
  /// Extra trajectory columns this element reports (appended in order, SI
  /// units in the names, e.g. "contact_count", "spring_tau_1_Nm").
  virtual void outputColumns(const Model& /*model*/, std::vector<std::string>& /*names*/) const {}
  /// Values of those columns at data's state (forward() evaluated there).
  virtual void outputValues(const Model& /*model*/, const Data& /*data*/, int /*act_offset*/,
                            std::vector<double>& /*out*/) const {}
  /// Named sensor outputs a controller may read, e.g. "spring_torque" (one
  /// channel per joint, N m). A controller finds them by name, never by the
  /// element's type.
  virtual std::vector<std::string> sensors() const { return {}; }
  /// Channel `channel` of sensor `sensor` (an index into sensors()) at data's
  /// state. Allocates nothing.
  virtual double sensorValue(const Model& /*model*/, const Data& /*data*/, int /*sensor*/, int /*channel*/) const {
    return 0.0;
  }

 private:
  int memory_offset_ = 0;
};

/// A sensor found by name among a System's force elements.
struct SensorRef {
  const ForceElement* element = nullptr;
  int sensor = -1;
  explicit operator bool() const { return element != nullptr; }
  double read(const Model& model, const Data& data, int channel) const {
    return element->sensorValue(model, data, sensor, channel);
  }
};

}  // namespace snakesim

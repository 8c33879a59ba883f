#pragma once
/// Environment accumulators: each maps a pure force law to body wrenches in
/// data.f_ext (and generalised forces in data.qfrc_passive). A law with state
/// (paper 004 eq 4) declares states in data.act and writes their rates.
#include <memory>
#include <string>
#include <vector>

#include "snakesim/model/data.hpp"

namespace snakesim {

/// A straight element between two links (a muscle, a cable) that a viewer
/// draws: the line between two attachment points, coloured by a trajectory
/// column (the report's animation reads these from summary.json).
struct DrawnLine {
  std::string name;           ///< e.g. "muscle 1 L"
  int link_a = 0;             ///< 0-based link index of the first attachment
  Vec2 point_a = Vec2::Zero();  ///< in link_a's frame (m)
  int link_b = 0;             ///< 0-based link index of the second attachment
  Vec2 point_b = Vec2::Zero();  ///< in link_b's frame (m)
  std::string value_column;   ///< trajectory column that colours it, e.g. "pressure_1_L_Pa"
  std::string value_label;    ///< what it is, e.g. "pressure"
  double value_min = 0.0;     ///< colour scale, low end (the column's unit)
  double value_max = 1.0;     ///< colour scale, high end
};

class ForceElement {
 public:
  virtual ~ForceElement() = default;
  virtual std::string name() const = 0;
  /// Number of states this element keeps in data.act.
  virtual int numStates(const Model& /*model*/) const { return 0; }
  /// Number of event-updated states it keeps in data.memory (from
  /// memoryOffset()): updateMemory() rewrites them after each accepted step,
  /// apply() only reads them, the integrators never touch them.
  virtual int numMemory(const Model& /*model*/) const { return 0; }
  /// Their values at the start of a run (numMemory() entries).
  virtual void initialMemory(const Model& /*model*/, double* /*memory*/) const {}
  /// After each accepted step, at the accepted state (forwardKinematics
  /// evaluated there): rewrites its data.memory entries (Drake's discrete
  /// update at a step boundary). Stage evaluations of a step all read the
  /// memory of the step's start, so a rejected step or a stage leaves no trace.
  /// Allocates nothing.
  virtual void updateMemory(const Model& /*model*/, Data& /*data*/) const {}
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
  /// Energy end stops have taken from the chain so far (J, from data.act);
  /// 0 for an element without stops. summary.json's joint_limit_energy_J is
  /// the sum over elements.
  virtual double endStopEnergy(const Model& /*model*/, const Data& /*data*/, int /*act_offset*/) const { return 0.0; }
  /// Named sensor outputs a controller may read, e.g. "spring_torque" (one
  /// channel per joint, N m). A controller finds them by name, never by the
  /// element's type.
  virtual std::vector<std::string> sensors() const { return {}; }
  /// Channel `channel` of sensor `sensor` (an index into sensors()) at data's
  /// state. Allocates nothing.
  virtual double sensorValue(const Model& /*model*/, const Data& /*data*/, int /*sensor*/, int /*channel*/) const {
    return 0.0;
  }
  /// The lines a viewer draws for this element (empty: none).
  virtual std::vector<DrawnLine> drawnLines(const Model& /*model*/) const { return {}; }
  /// True when the element is a joint actuator (muscles): the metrics count
  /// its actuatorTorque() as actuator torque and work (power, energy, mean
  /// square torque) beside the controller's data.qfrc_actuator.
  virtual bool actuatesJoints() const { return false; }
  /// Moment (N m, in the sense of joint `joint`'s angle, 0-based) that the
  /// element's actuators exert about that joint at data's state (forward()
  /// evaluated there); its power is this times the joint rate. 0 unless
  /// actuatesJoints(). Allocates nothing.
  virtual double actuatorTorque(const Model& /*model*/, const Data& /*data*/, int /*act_offset*/,
                                int /*joint*/) const {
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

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
};

}  // namespace snakesim

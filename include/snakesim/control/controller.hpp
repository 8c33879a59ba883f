#pragma once
/// Joint controllers behind one interface. A controller runs in the control
/// stage of System::forward, after the gait has written its reference into
/// data.ref: it reads the state, the reference and named sensors, may
/// integrate states of its own (data.act after the force elements') and
/// writes the joint or rotor torques into data.qfrc_actuator. Data flows one
/// way: gait reference -> controller (which may adapt its own copy of the
/// reference, data.ref_ctl) -> torques -> dynamics.
///
/// Every controller is a parameter struct (its scenario keys, `describe`)
/// and a class, registered by tag in controllerRegistry()
/// (src/control/registry.cpp, one line per controller).
#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/gaits/gait.hpp"
#include "snakesim/model/data.hpp"
#include "snakesim/schema/registry.hpp"

namespace snakesim {

class Controller {
 public:
  virtual ~Controller() = default;
  /// The tag it is registered under.
  virtual std::string type() const = 0;
  /// Number of states it integrates in data.act.
  virtual int numStates() const { return 0; }
  /// Marks what it needs in a new Data (e.g. data.prescribed dofs).
  virtual void configure(const Model& /*model*/, Data& /*data*/) const {}
  /// Its states at the start of a run (act: numStates() values).
  virtual void initialState(const Model& /*model*/, double /*t*/, double* /*act*/) const {}
  /// Control stage at data.time (data.ref holds the gait reference): writes
  /// data.qfrc_actuator and its state rates into data.act_dot[act_offset ...].
  /// Returns true when it has also solved the acceleration stage (data.qacc),
  /// as computed torque does through hybrid dynamics. Allocates nothing.
  virtual bool apply(const Model& model, Data& data, int act_offset) const = 0;
  /// Extra trajectory columns it reports (after the force elements', SI
  /// units in the names, e.g. "Pi_1_rad").
  virtual void outputColumns(const Model& /*model*/, std::vector<std::string>& /*names*/) const {}
  /// Values of those columns at data's state (its states from act_offset).
  virtual void outputValues(const Model& /*model*/, const Data& /*data*/, int /*act_offset*/,
                            std::vector<double>& /*out*/) const {}
};

/// What a controller is built with: the model, the gait (its parameters for
/// a controller that adapts them) and the sensors of the force elements.
struct ControlSetup {
  const Model& model;
  const Gait& gait;
  const ComponentSpec& gait_spec;
  std::function<SensorRef(const std::string& name)> sensor;
};

/// What a controller runs with, for its compatibility rule.
struct ControlUse {
  std::string gait_tag;
  GaitOutput gait_output = GaitOutput::kAngles;
  bool series_elastic = false;  ///< a rotor (series elastic actuator) on every joint
};

struct ControllerEntry : RegistryEntryBase {
  /// "" when the controller can run this way, else why not (one line that
  /// says what to set). The one rule: validate(Scenario) and System call it.
  std::function<std::string(const ControlUse& use)> check;
  std::function<std::unique_ptr<Controller>(const std::any& params, const ControlSetup& setup)> build;
};

/// Makes the entry of parameter struct P (P::kTag, describe(Archive&, P&)) built as C(P, setup).
template <class P, class C>
ControllerEntry makeControllerEntry(std::string meaning, std::function<std::string(const ControlUse&)> check) {
  ControllerEntry e;
  e.tag = P::kTag;
  e.meaning = std::move(meaning);
  describeWith<P>(e);
  e.check = std::move(check);
  e.build = [](const std::any& p, const ControlSetup& s) -> std::unique_ptr<Controller> {
    return std::make_unique<C>(std::any_cast<const P&>(p), s);
  };
  return e;
}

/// The controllers by tag (filled on first use with the built-in ones).
Registry<ControllerEntry>& controllerRegistry();

/// The default controller for a gait: open_loop for a torque gait, else computed_torque.
std::string defaultControllerFor(GaitOutput gait_output);

}  // namespace snakesim

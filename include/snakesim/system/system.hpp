#pragma once
/// A System assembles what one multibody simulation needs: the compiled
/// Model (with the inertia the environment adds and the sizes of every
/// state), the force elements, the gait and the joint controller. forward()
/// is the right-hand side every integrator calls: the stages position ->
/// velocity -> forces -> gait reference -> control -> acceleration, as
/// MuJoCo's mj_forward. A System is immutable once built, so threads share it.
#include <memory>
#include <optional>
#include <vector>

#include "snakesim/control/controller.hpp"
#include "snakesim/control/joint_control.hpp"
#include "snakesim/environment/force_element.hpp"
#include "snakesim/gaits/gait.hpp"
#include "snakesim/gaits/pedal_wave.hpp"
#include "snakesim/model/data.hpp"
#include "snakesim/schema/schema.hpp"
#include "snakesim/system/ode_system.hpp"

namespace snakesim {

class System final : public OdeSystem {
 public:
  /// Compiles the model (adds the elements' inertia, sizes the states) and
  /// builds the gait and controller of the given tags (gaitRegistry(),
  /// controllerRegistry()). Throws std::invalid_argument when the
  /// controller cannot run with this gait and model (its entry's rule).
  System(Model model, std::vector<std::unique_ptr<ForceElement>> elements, const ComponentSpec& gait,
         const ComponentSpec& controller);

  const Model& model() const { return model_; }
  const Gait& gait() const { return *gait_; }
  const ComponentSpec& gaitSpec() const { return gait_spec_; }
  const Controller& controller() const { return *controller_; }
  const ComponentSpec& controllerSpec() const { return controller_spec_; }
  const std::vector<std::unique_ptr<ForceElement>>& elements() const { return elements_; }
  /// Offset of element k's states in data.act.
  int actOffset(int k) const { return act_offset_[k]; }
  /// Offset of the controller's states in data.act (after the elements'), and their number.
  int controllerActOffset() const { return ctl_offset_; }
  int controllerNumStates() const { return model_.na - ctl_offset_; }
  /// The first force element that provides sensor `name` (empty if none).
  SensorRef findSensor(const std::string& name) const;

  /// Gait reference at time t into ref (preallocated).
  void reference(double t, JointReference& ref) const { gait_->reference(t, ref); }

  /// Puts the joints on the gait reference at time t (angles and rates), base
  /// at (x, y, heading) with zero velocity of the base unless `base_from_momentum`
  /// is set, in which case the base velocity is chosen so that the robot's
  /// linear and angular momentum are zero (a snake released at rest).
  void setInitialState(Data& data, double t, const Vec3& base_pose, bool joints_on_reference,
                       bool base_from_momentum) const;

  // ---- OdeSystem -------------------------------------------------------------
  int nv() const override { return model_.nv; }
  int na() const override { return model_.na; }
  Data makeData() const override;
  /// Every model-sized array of data (act and memory included): throws
  /// std::invalid_argument "Data does not belong to this System: act has 32
  /// entries, the model needs 0 (na)" for a Data of another System.
  void check(const Data& data) const override;
  /// Debug builds check data first (check above); Release trusts the caller.
  void forward(Data& data) const override;
  /// With force-element memory (paper 000's entry faces): kinematics at the
  /// accepted state, then each element's updateMemory. Otherwise nothing.
  void acceptStep(Data& data) const override;
  std::vector<std::string> trajectoryColumns() const override;
  void appendRow(const Data& data, const Vec2& forward, std::vector<double>& out) const override;
  std::string firstBadQuantity(const Data& data) const override;
  /// The metrics' sample, with the joint moments of actuator force elements
  /// (muscles) counted as actuator torque and work.
  LocomotionSample sample(const Data& data) const override {
    return locomotionSample(model_, data, joint_actuators_);
  }
  Vec2 initialForward(const Data& data) const override { return tailToHead(model_, data); }
  std::optional<double> gaitPeriod() const override { return gait_->period(); }
  double weight() const override { return model_.totalMass() * model_.g; }
  bool chainPoints(const Data& data, std::vector<Vec2>& points) const override;
  double endStopEnergy(const Data& data) const override;

 private:
  Model model_;
  std::vector<std::unique_ptr<ForceElement>> elements_;
  ComponentSpec gait_spec_, controller_spec_;
  std::unique_ptr<Gait> gait_;
  std::unique_ptr<Controller> controller_;
  std::vector<int> act_offset_;
  std::vector<JointActuatorRef> joint_actuators_;  ///< the elements that actuate the joints
  int ctl_offset_ = 0;
};

}  // namespace snakesim

#pragma once
/// A System assembles what one simulation needs: the Model (with any inertia
/// the environment adds), the force elements, the gait and the joint
/// controller. forward() is the right-hand side every integrator calls: the
/// stages position -> velocity -> forces -> control -> acceleration, as
/// MuJoCo's mj_forward. A System is immutable once built, so threads share it.
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "snakesim/control/joint_control.hpp"
#include "snakesim/environment/force_element.hpp"
#include "snakesim/gaits/gait.hpp"
#include "snakesim/gaits/pedal_wave.hpp"
#include "snakesim/model/data.hpp"

namespace snakesim {

/// No gait: joints held at zero by the controller (or free with open loop).
struct NoGait {};
using Gait = std::variant<NoGait, SerpenoidGait, SinusoidGait, TorqueWaveGait, PedalWaveGait>;

class SeriesElasticSpring;

class System {
 public:
  System(Model model, std::vector<std::unique_ptr<ForceElement>> elements, Gait gait, JointController controller);

  const Model& model() const { return model_; }
  const Gait& gait() const { return gait_; }
  const JointController& controller() const { return controller_; }
  const std::vector<std::unique_ptr<ForceElement>>& elements() const { return elements_; }
  /// Total number of act states (force elements, then controller).
  int na() const { return na_; }
  /// Offset of element k's states in data.act.
  int actOffset(int k) const { return act_offset_[k]; }
  /// Offset of the controller's states in data.act (after the elements'),
  /// and their number (kAdaptivePedal: Pi (N-1), then Pi' (N-1)).
  int controllerActOffset() const { return ctl_offset_; }
  int controllerNumStates() const { return na_ - ctl_offset_; }
  /// The series elastic springs among the elements (the controllers' torque
  /// sensor), or nullptr.
  const SeriesElasticSpring* seriesElasticSpring() const { return sea_; }
  /// Nominal spatial frequency Pi_n of joint j for kAdaptivePedal (rad).
  double nominalSpatialFrequency(int j) const;

  /// A Data sized for this system (act included). Allocates: call outside steps.
  Data makeData() const;

  /// Gait reference at time t into ref (preallocated).
  void reference(double t, JointReference& ref) const;
  /// Period of the gait, if any (s).
  std::optional<double> gaitPeriod() const;

  /// Right-hand side at data.time, data.q, data.v, data.act: runs the stages
  /// and writes data.qacc, data.act_dot, data.qfrc_actuator (joint torques the
  /// controller applies, N m). Allocates nothing.
  void forward(Data& data) const;

  /// Puts the joints on the gait reference at time t (angles and rates), base
  /// at (x, y, heading) with zero velocity of the base unless `base_from_momentum`
  /// is set, in which case the base velocity is chosen so that the robot's
  /// linear and angular momentum are zero (a snake released at rest).
  void setInitialState(Data& data, double t, const Vec3& base_pose, bool joints_on_reference,
                       bool base_from_momentum) const;

 private:
  Model model_;
  std::vector<std::unique_ptr<ForceElement>> elements_;
  Gait gait_;
  JointController controller_;
  std::vector<int> act_offset_;
  int na_ = 0;
  int ctl_offset_ = 0;
  const SeriesElasticSpring* sea_ = nullptr;
};

}  // namespace snakesim

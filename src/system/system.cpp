#include "snakesim/system/system.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/momentum.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/metrics/self_intersection.hpp"

namespace snakesim {

System::System(Model model, std::vector<std::unique_ptr<ForceElement>> elements, const ComponentSpec& gait,
               const ComponentSpec& controller)
    : model_(std::move(model)), elements_(std::move(elements)), gait_spec_(gait), controller_spec_(controller) {
  // compile: inertia the environment adds (added mass) enters the model once, here
  for (const auto& e : elements_) e->addInertia(model_);
  model_.validate();
  int na = 0, nmemory = 0;
  for (const auto& e : elements_) {
    act_offset_.push_back(na);
    if (e->actuatesJoints()) joint_actuators_.push_back({e.get(), na});
    na += e->numStates(model_);
    e->setMemoryOffset(nmemory);
    nmemory += e->numMemory(model_);
  }
  model_.nmemory = nmemory;
  // the gait, then the controller that runs with it (its entry's rule first)
  if (gait_spec_.tag.empty()) gait_spec_ = NoGait{};
  gait_ = makeGait(gait_spec_, model_);
  const GaitEntry& ge = gaitRegistry().at(gait_spec_.tag);
  if (controller_spec_.tag.empty()) controller_spec_.tag = defaultControllerFor(ge.output);
  const ControllerEntry& ce = controllerRegistry().at(controller_spec_.tag);
  ControlUse use{gait_spec_.tag, ge.output, model_.njoint() > 0};
  for (int j = 0; j < model_.njoint(); ++j) use.series_elastic = use.series_elastic && model_.rotor_dof[j] >= 0;
  if (const std::string why = ce.check(use); !why.empty()) throw std::invalid_argument(why);
  const ControlSetup setup{model_, *gait_, gait_spec_, [this](const std::string& n) { return findSensor(n); }};
  controller_ = ce.build(controller_spec_.params.has_value() ? controller_spec_.params : ce.make_default(), setup);
  ctl_offset_ = na;
  model_.na = na + controller_->numStates();
}

SensorRef System::findSensor(const std::string& name) const {
  for (const auto& e : elements_) {
    const auto names = e->sensors();
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return {e.get(), static_cast<int>(i)};
  }
  return {};
}

Data System::makeData() const {
  Data data(model_);
  controller_->configure(model_, data);
  return data;
}

void System::check(const Data& data) const {
  if (std::string why = dataMismatch(model_, data); !why.empty())
    throw std::invalid_argument("Data does not belong to this System: " + why);
}

void System::forward(Data& data) const {
  const Model& m = model_;
#ifndef NDEBUG
  check(data);  // the hot path: debug builds only
#endif
  // position and velocity stages
  forwardKinematics(m, data);
  // force stage: environment wrenches and force-law state rates
  for (auto& f : data.f_ext) f.setZero();
  data.qfrc_passive.setZero();
  data.act_dot.setZero();
  for (size_t k = 0; k < elements_.size(); ++k) elements_[k]->apply(m, data, act_offset_[k]);
  // control stage: gait reference, then the controller's torques
  gait_->reference(data.time, data.ref);
  data.qfrc_actuator.setZero();
  if (controller_->apply(m, data, ctl_offset_)) return;
  // acceleration stage
  aba(m, data);
}

void System::setInitialState(Data& data, double t, const Vec3& base_pose, bool joints_on_reference,
                             bool base_from_momentum) const {
  const Model& m = model_;
  check(data);
  data.time = t;
  data.q.setZero();
  data.v.setZero();
  data.act.setZero();
  data.q[0] = base_pose[0];
  data.q[1] = base_pose[1];
  data.q[2] = base_pose[2];
  if (joints_on_reference) {
    reference(t, data.ref);
    for (int j = 0; j < m.njoint(); ++j) {
      data.q[m.joint_dof[j]] = data.ref.phi[j];
      data.v[m.joint_dof[j]] = data.ref.phi_dot[j];
    }
  }
  // series elastic actuators start with relaxed springs: beta = phi
  for (int j = 0; j < m.njoint(); ++j)
    if (m.rotor_dof[j] >= 0) {
      data.q[m.rotor_dof[j]] = data.q[m.joint_dof[j]];
      data.v[m.rotor_dof[j]] = data.v[m.joint_dof[j]];
    }
  controller_->initialState(m, t, data.act.data() + ctl_offset_);
  for (const auto& e : elements_) e->initialMemory(m, data.memory.data() + e->memoryOffset());
  if (base_from_momentum) {
    // zero generalised momentum of the base dofs (= zero linear and angular
    // momentum): M_bb v_b = -M_b,rest v_rest
    data.v.head<3>() = baseVelocityForZeroMomentum(m, data);  // O(N): dynamics/momentum.hpp
  }
}

void System::acceptStep(Data& data) const {
  const Model& m = model_;
#ifndef NDEBUG
  check(data);  // after every step: debug builds only
#endif
  if (m.nmemory == 0) return;
  forwardKinematics(m, data);
  for (const auto& e : elements_) e->updateMemory(m, data);
}

std::vector<std::string> System::trajectoryColumns() const {
  std::vector<std::string> c = standardTrajectoryColumns(model_.njoint());
  // columns the force elements report (contact, springs, fluid, ...)
  for (const auto& e : elements_) e->outputColumns(model_, c);
  // then the controller's (paper 000 eq 35's Pi)
  controller_->outputColumns(model_, c);
  return c;
}

void System::appendRow(const Data& data, const Vec2& forward, std::vector<double>& out) const {
  const Model& m = model_;
  const Vec2 com = centerOfMass(m, data);
  const Vec2 vcom = centerOfMassVelocity(m, data);
  out.push_back(data.time);
  out.push_back(data.q[0]);
  out.push_back(data.q[1]);
  out.push_back(data.q[2]);
  out.push_back(com.x());
  out.push_back(com.y());
  out.push_back(vcom.x());
  out.push_back(vcom.y());
  out.push_back(vcom.dot(forward));
  for (int d : m.joint_dof) out.push_back(data.q[d]);
  for (int d : m.joint_dof) out.push_back(data.v[d]);
  // actuator torques and power on the dof each actuator drives (the rotor of
  // a series elastic actuator, else the joint)
  for (int j = 0; j < m.njoint(); ++j) out.push_back(data.qfrc_actuator[m.actuatorDof(j)]);
  for (int j = 0; j < m.njoint(); ++j) out.push_back(data.ref.phi[j]);
  // with the joint actuators' power (muscles) when there are any: the metrics' integrand
  double p = 0.0;
  if (joint_actuators_.empty()) {
    for (int j = 0; j < m.njoint(); ++j) {
      const int d = m.actuatorDof(j);
      p += std::abs(data.qfrc_actuator[d] * data.v[d]);
    }
  } else {
    p = locomotionSample(m, data, joint_actuators_).power_abs;
  }
  out.push_back(p);
  out.push_back(kineticEnergy(m, data));
  out.push_back(potentialEnergy(m, data));
  for (size_t k = 0; k < elements_.size(); ++k) elements_[k]->outputValues(m, data, act_offset_[k], out);
  controller_->outputValues(m, data, ctl_offset_, out);
}

bool System::chainPoints(const Data& data, std::vector<Vec2>& points) const {
  snakesim::chainPoints(model_, data, points);
  return true;
}

double System::endStopEnergy(const Data& data) const {
  double e = 0.0;
  for (size_t k = 0; k < elements_.size(); ++k) e += elements_[k]->endStopEnergy(model_, data, act_offset_[k]);
  return e;
}

std::string System::firstBadQuantity(const Data& data) const {
  const Model& m = model_;
  for (int i = 0; i < m.nv; ++i)
    if (!soundValue(data.q[i])) return fmt::format("q of {} = {}", m.body_name[i], data.q[i]);
  for (int i = 0; i < m.nv; ++i)
    if (!soundValue(data.v[i])) return fmt::format("velocity of {} = {}", m.body_name[i], data.v[i]);
  for (int i = 0; i < data.act.size(); ++i)
    if (!std::isfinite(data.act[i])) return fmt::format("force-law state act[{}] = {}", i, data.act[i]);
  for (int i = 0; i < m.nv; ++i)
    if (!std::isfinite(data.qacc[i])) return fmt::format("acceleration of {} = {}", m.body_name[i], data.qacc[i]);
  return "";
}

}  // namespace snakesim

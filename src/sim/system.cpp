#include "snakesim/sim/system.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Dense>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/momentum.hpp"
#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

System::System(Model model, std::vector<std::unique_ptr<ForceElement>> elements, Gait gait,
               JointController controller)
    : model_(std::move(model)), elements_(std::move(elements)), gait_(gait), controller_(controller) {
  // inertia the environment adds (added mass) enters the model once, here
  for (const auto& e : elements_) e->addInertia(model_);
  model_.validate();
  for (const auto& e : elements_) {
    act_offset_.push_back(na_);
    na_ += e->numStates(model_);
  }
  if (controller_.type == JointController::Type::kOpenLoopTorque &&
      !std::holds_alternative<TorqueWaveGait>(gait_) && !std::holds_alternative<NoGait>(gait_))
    throw std::invalid_argument("open_loop controller needs a torque gait (torque_wave) or none");
  if (controller_.type != JointController::Type::kOpenLoopTorque && std::holds_alternative<TorqueWaveGait>(gait_))
    throw std::invalid_argument("a torque_wave gait runs with the open_loop controller");
  // the SEA springs are the torque sensor of paper 000's controllers
  for (const auto& e : elements_)
    if (const auto* s = dynamic_cast<const SeriesElasticSpring*>(e.get())) sea_ = s;
  ctl_offset_ = na_;
  const bool motor_side = controller_.type == JointController::Type::kMotorPd ||
                          controller_.type == JointController::Type::kAdaptivePedal;
  if (motor_side)
    for (int j = 0; j < model_.njoint(); ++j)
      if (model_.rotor_dof[j] < 0)
        throw std::invalid_argument("motor-side control (paper 000 eq 33) needs a series elastic actuator on every joint");
  if (controller_.type == JointController::Type::kAdaptivePedal) {
    if (!std::holds_alternative<PedalWaveGait>(gait_))
      throw std::invalid_argument("the adaptive pedal controller (paper 000 eq 35) needs a pedal_wave gait");
    if (!sea_) throw std::invalid_argument("the adaptive pedal controller needs series elastic springs (its torque sensor)");
    const auto& a = controller_.adaptive;
    if (!(a.M_d > 0.0) || a.D_d < 0.0 || a.K_d < 0.0)
      throw std::invalid_argument("adaptive pedal controller: M_d must be > 0, D_d and K_d >= 0");
    if (!a.Pi_n.empty() && a.Pi_n.size() != 1 && static_cast<int>(a.Pi_n.size()) != model_.njoint())
      throw std::invalid_argument("adaptive pedal controller: Pi_n needs 1 or N-1 values");
    // paper 000 eq 35 states: Pi, Pi'
    na_ += 2 * model_.njoint();
  }
  if (const auto* g = std::get_if<PedalWaveGait>(&gait_))
    if (!g->eta_joint.empty() && static_cast<int>(g->eta_joint.size()) != model_.njoint())
      throw std::invalid_argument("pedal_wave gait: eta needs 1 or N-1 values");
}

double System::nominalSpatialFrequency(int j) const {
  const auto& pn = controller_.adaptive.Pi_n;
  if (pn.size() == 1) return pn[0];
  if (!pn.empty()) return pn[j];
  if (const auto* g = std::get_if<PedalWaveGait>(&gait_)) return g->etaOf(j);
  return 0.0;
}

Data System::makeData() const {
  Data data(model_);
  data.resizeAct(na_);
  if (controller_.type == JointController::Type::kComputedTorque)
    for (int dof : model_.joint_dof) data.prescribed[dof] = 1;
  return data;
}

void System::reference(double t, JointReference& ref) const {
  const int n = model_.nlink;
  if (const auto* g = std::get_if<SerpenoidGait>(&gait_)) {
    const double L = g->body_length > 0.0 ? g->body_length : model_.totalLength();
    serpenoidReference(*g, n, L, t, ref);
  } else if (const auto* g = std::get_if<SinusoidGait>(&gait_)) {
    sinusoidReference(*g, n, t, ref);
  } else if (const auto* g = std::get_if<TorqueWaveGait>(&gait_)) {
    torqueWaveReference(*g, n, t, ref);
  } else if (const auto* g = std::get_if<PedalWaveGait>(&gait_)) {
    pedalWaveReference(*g, n, t, ref);
  } else {
    ref.phi.setZero();
    ref.phi_dot.setZero();
    ref.phi_ddot.setZero();
    ref.tau.setZero();
  }
}

std::optional<double> System::gaitPeriod() const {
  if (const auto* g = std::get_if<SerpenoidGait>(&gait_))
    return snakesim::gaitPeriod(*g, g->body_length > 0.0 ? g->body_length : model_.totalLength());
  if (const auto* g = std::get_if<SinusoidGait>(&gait_)) return snakesim::gaitPeriod(*g);
  if (const auto* g = std::get_if<TorqueWaveGait>(&gait_)) return snakesim::gaitPeriod(*g);
  if (const auto* g = std::get_if<PedalWaveGait>(&gait_)) return snakesim::gaitPeriod(*g);
  return std::nullopt;
}

void System::forward(Data& data) const {
  const Model& m = model_;
  // position and velocity stages
  forwardKinematics(m, data);
  // force stage: environment wrenches and force-law state rates
  for (auto& f : data.f_ext) f.setZero();
  data.qfrc_passive.setZero();
  data.act_dot.setZero();
  for (size_t k = 0; k < elements_.size(); ++k) elements_[k]->apply(m, data, act_offset_[k]);
  // control stage: gait reference, then joint torques
  reference(data.time, data.ref);
  data.qfrc_actuator.setZero();
  const double lim = controller_.tau_limit;
  const int nj = m.njoint();
  switch (controller_.type) {
    case JointController::Type::kComputedTorque: {
      // paper 001 eqs 20-21, 23: joints obey phi'' = u_bar, base free
      for (int j = 0; j < nj; ++j) {
        const int d = m.joint_dof[j];
        data.qacc_cmd[d] = pdAccelerationCommand(data.ref.phi[j], data.ref.phi_dot[j], data.ref.phi_ddot[j],
                                                 data.q[d], data.v[d], controller_.kp, controller_.kd);
      }
      abaHybrid(m, data, data.qacc_cmd, data.tau_hybrid);
      bool clamped = false;
      for (int j = 0; j < nj; ++j) {
        const int d = m.joint_dof[j];
        double tau = data.tau_hybrid[d];
        if (lim > 0.0 && std::abs(tau) > lim) {
          tau = std::clamp(tau, -lim, lim);
          clamped = true;
        }
        data.qfrc_actuator[d] = tau;
      }
      if (!clamped) return;
      // a saturated joint cannot impose its acceleration: solve with the torques
      break;
    }
    case JointController::Type::kPdTorque:
      for (int j = 0; j < nj; ++j) {
        const int d = m.joint_dof[j];
        double tau = pdTorque(data.ref.phi[j], data.ref.phi_dot[j], data.q[d], data.v[d], controller_.kp,
                              controller_.kd);
        if (lim > 0.0) tau = std::clamp(tau, -lim, lim);
        data.qfrc_actuator[d] = tau;
      }
      break;
    case JointController::Type::kOpenLoopTorque:
      // paper 004 eq 14
      for (int j = 0; j < nj; ++j) {
        double tau = data.ref.tau[j];
        if (lim > 0.0) tau = std::clamp(tau, -lim, lim);
        data.qfrc_actuator[m.joint_dof[j]] = tau;
      }
      break;
    case JointController::Type::kAdaptivePedal: {
      // paper 000 eq 35: Pi'' from the admittance driven by the spring torques Q_e
      const int o = ctl_offset_;
      const auto& a = controller_.adaptive;
      for (int j = 0; j < nj; ++j) {
        const double Pi = data.act[o + j], Pi_dot = data.act[o + nj + j];
        const double Q_e = sea_->torque(m, data, j);
        data.act_dot[o + j] = Pi_dot;
        data.act_dot[o + nj + j] = admittanceAcceleration(Pi, Pi_dot, nominalSpatialFrequency(j), Q_e, a);
      }
      // paper 000 eq 34 with the current Pi (and its rates) replaces the open-loop reference
      pedalWaveReference(std::get<PedalWaveGait>(gait_), nj, data.time, data.act.data() + o,
                         data.act.data() + o + nj, data.act_dot.data() + o + nj, data.ref);
      [[fallthrough]];
    }
    case JointController::Type::kMotorPd:
      // paper 000 eq 33 on the motor output coordinate beta_j, reference as feedforward
      for (int j = 0; j < nj; ++j) {
        const int r = m.rotor_dof[j];
        double U = motorPdTorque(data.ref.phi[j], data.ref.phi_dot[j], data.q[r], data.v[r], controller_.kp,
                                 controller_.kd);
        if (lim > 0.0) U = std::clamp(U, -lim, lim);
        data.qfrc_actuator[r] = U;
      }
      break;
  }
  // acceleration stage
  aba(m, data);
}

void System::setInitialState(Data& data, double t, const Vec3& base_pose, bool joints_on_reference,
                             bool base_from_momentum) const {
  const Model& m = model_;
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
  // paper 000 eq 35 starts on the nominal gait: Pi = Pi_n, Pi' = 0
  if (controller_.type == JointController::Type::kAdaptivePedal)
    for (int j = 0; j < m.njoint(); ++j) data.act[ctl_offset_ + j] = nominalSpatialFrequency(j);
  if (base_from_momentum) {
    // zero generalised momentum of the base dofs (= zero linear and angular
    // momentum): M_bb v_b = -M_b,rest v_rest
    data.v.head<3>() = baseVelocityForZeroMomentum(m, data);  // O(N): dynamics/momentum.hpp
  }
}

}  // namespace snakesim

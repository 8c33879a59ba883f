#include "snakesim/sim/system.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Dense>

#include "snakesim/dynamics/aba.hpp"
#include "snakesim/dynamics/crba.hpp"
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
  if (base_from_momentum) {
    // zero generalised momentum of the base dofs (= zero linear and angular
    // momentum): M_bb v_b = -M_b,rest v_rest
    forwardKinematics(m, data);
    crba(m, data);
    const int nr = m.nv - 3;
    const Eigen::Vector3d rhs = -data.M.block(0, 3, 3, nr) * data.v.tail(nr);
    data.v.head<3>() = data.M.topLeftCorner<3, 3>().ldlt().solve(rhs);
  }
}

}  // namespace snakesim

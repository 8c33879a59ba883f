#include "snakesim/model/data.hpp"

#include <cmath>

#include <stdexcept>
#include <string>

namespace snakesim {

Data::Data(const Model& model) {
  const int nb = model.nbody;
  const int nv = model.nv;
  q = Eigen::VectorXd::Zero(nv);
  v = Eigen::VectorXd::Zero(nv);
  qfrc_actuator = Eigen::VectorXd::Zero(nv);
  qfrc_passive = Eigen::VectorXd::Zero(nv);
  f_ext.assign(nb, Vec3::Zero());
  X_parent.assign(nb, Transform2{});
  X_world.assign(nb, Transform2{});
  V.assign(nb, Vec3::Zero());
  qacc = Eigen::VectorXd::Zero(nv);
  // M stays empty: crba() sizes it (memory linear in nv on the step path)
  c.assign(nb, Vec3::Zero());
  a.assign(nb, Vec3::Zero());
  IA.assign(nb, Mat3::Zero());
  pA.assign(nb, Vec3::Zero());
  U.assign(nb, Vec3::Zero());
  D_inv = Eigen::VectorXd::Zero(nb);
  u = Eigen::VectorXd::Zero(nb);
  f.assign(nb, Vec3::Zero());
  Ic.assign(nb, Mat3::Zero());
  prescribed.assign(nb, 0);
  ref.resize(model.njoint());
  ref_ctl.resize(model.njoint());
  qacc_cmd = Eigen::VectorXd::Zero(nv);
  tau_hybrid = Eigen::VectorXd::Zero(nv);
  resizeAct(model.na);
  resizeMemory(model.nmemory);
}

Data::Data(int nv, int na, int njoint) {
  q = Eigen::VectorXd::Zero(nv);
  v = Eigen::VectorXd::Zero(nv);
  qacc = Eigen::VectorXd::Zero(nv);
  qfrc_actuator = Eigen::VectorXd::Zero(nv);
  qfrc_passive = Eigen::VectorXd::Zero(nv);
  ref.resize(njoint);
  ref_ctl.resize(njoint);
  resizeAct(na);
}

void check(const Model& model, const Data& data) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("Data does not fit the model: ") + what);
  };
  const auto nv = static_cast<Eigen::Index>(model.nv);
  const auto nb = static_cast<size_t>(model.nbody);
  need(data.q.size() == nv && data.v.size() == nv && data.qacc.size() == nv, "q, v, qacc must have nv entries");
  need(data.qfrc_actuator.size() == nv && data.qfrc_passive.size() == nv, "qfrc_actuator, qfrc_passive must have nv entries");
  need(data.f_ext.size() == nb && data.X_world.size() == nb && data.V.size() == nb && data.IA.size() == nb &&
           data.prescribed.size() == nb,
       "body arrays must have nbody entries");
  need(data.ref.phi.size() == model.njoint(), "the joint reference must have njoint entries");
}

void JointReference::resize(int njoint) {
  phi = Eigen::VectorXd::Zero(njoint);
  phi_dot = Eigen::VectorXd::Zero(njoint);
  phi_ddot = Eigen::VectorXd::Zero(njoint);
  tau = Eigen::VectorXd::Zero(njoint);
}

void Data::resizeMemory(int nmemory) { memory = Eigen::VectorXd::Constant(nmemory, std::nan("")); }

void Data::resizeAct(int na) {
  act = Eigen::VectorXd::Zero(na);
  act_dot = Eigen::VectorXd::Zero(na);
}

}  // namespace snakesim

#include "snakesim/model/data.hpp"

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
  qacc_cmd = Eigen::VectorXd::Zero(nv);
  tau_hybrid = Eigen::VectorXd::Zero(nv);
  resizeAct(0);
}

void JointReference::resize(int njoint) {
  phi = Eigen::VectorXd::Zero(njoint);
  phi_dot = Eigen::VectorXd::Zero(njoint);
  phi_ddot = Eigen::VectorXd::Zero(njoint);
  tau = Eigen::VectorXd::Zero(njoint);
}

void Data::resizeAct(int na) {
  act = Eigen::VectorXd::Zero(na);
  act_dot = Eigen::VectorXd::Zero(na);
}

}  // namespace snakesim

#include "snakesim/dynamics/rnea.hpp"

#include <stdexcept>

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

void rnea(const Model& model, Data& data, const Eigen::VectorXd& qacc, Eigen::VectorXd& tau) {
  checkDynamics(model, data);
  if (qacc.size() != model.nv || tau.size() != model.nv)
    throw std::invalid_argument("rnea: qacc and tau must have nv entries");
  const int nb = model.nbody;
  const Vec3 a_world(0.0, -model.gravity.x(), -model.gravity.y());
  // outward: a_i = iX_p a_p + S_i qdd_i + c_i; f_i = I a_i + v x* I_rigid v - f_ext
  for (int i = 0; i < nb; ++i) {
    const int p = model.parent[i];
    data.a[i] = data.X_parent[i].applyMotion(p < 0 ? a_world : data.a[p]) +
                motionSubspace(model, i) * qacc[i] + data.c[i];
    data.f[i] = (model.inertia[i] + model.inertia_added[i]) * data.a[i] +
                crossForce(data.V[i], model.inertia[i] * data.V[i]) - data.f_ext[i];
  }
  // inward: tau_i = S_i^T f_i; f_p += pX*_i f_i
  for (int i = nb - 1; i >= 0; --i) {
    tau[i] = motionSubspace(model, i).dot(data.f[i]);
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.X_parent[i].applyForceTranspose(data.f[i]);
  }
}

}  // namespace snakesim

#include "snakesim/dynamics/crba.hpp"

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

void crba(const Model& model, Data& data) {
  checkDynamics(model, data);
  const int nb = model.nbody;
  for (int i = 0; i < nb; ++i) data.Ic[i] = model.inertia[i] + model.inertia_added[i];
  // children have larger indices, so Ic_i is complete when i is reached
  for (int i = nb - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p >= 0) data.Ic[p] += transformInertiaToParent(data.X_parent[i], data.Ic[i]);
  }
  // sized here, on first use, not in Data (the step path needs no (nv, nv) matrix)
  if (data.M.rows() != model.nv || data.M.cols() != model.nv) data.M.resize(model.nv, model.nv);
  data.M.setZero();
  for (int i = 0; i < nb; ++i) {
    // F = Ic_i S_i; M_ii = S_i^T F; then walk F up to every ancestor j
    Vec3 F = data.Ic[i] * motionSubspace(model, i);
    data.M(i, i) = motionSubspace(model, i).dot(F);
    int j = i;
    while (model.parent[j] >= 0) {
      F = data.X_parent[j].applyForceTranspose(F);
      j = model.parent[j];
      data.M(i, j) = data.M(j, i) = motionSubspace(model, j).dot(F);
    }
  }
}

}  // namespace snakesim

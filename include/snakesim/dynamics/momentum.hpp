#pragma once
/// Base velocity that zeroes the robot's linear and angular momentum, in O(N)
/// time and memory (no mass matrix).
///
/// The base dofs are bodies 0, 1, 2 (slide x, slide y, heading; see
/// model.hpp). Their generalised momenta are p_b = M_bb v_b + M_b,rest v_rest,
/// and zero p_b is zero linear momentum and zero angular momentum about the
/// first link's joint, i.e. about any point once the linear momentum is zero.
/// Instead of the (nv, nv) matrix from crba(), M_b,rest v_rest is the base
/// projection of the subtree momenta at v_b = 0, and M_bb (3 x 3) comes from
/// the composite inertias of the three base bodies alone. Rigid plus added
/// inertia, as in crba().
#include <Eigen/Cholesky>

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

/// Returns v_b (m/s, m/s, rad/s) with M_bb v_b = -M_b,rest v_rest at data.q and
/// the non-base rates data.v[3..]. Uses data.X_parent, data.V, data.f and
/// data.Ic as workspace (runs forwardKinematics); data.v[0..2] are left at
/// zero on return. O(nbody), allocates nothing.
inline Vec3 baseVelocityForZeroMomentum(const Model& model, Data& data) {
  constexpr int kBase = 3;
  const int nb = model.nbody;
  // momenta of the bodies with the base at rest
  data.v.head<kBase>().setZero();
  forwardKinematics(model, data);
  // subtree momenta h_i = I_i V_i + sum_children iX_c^* h_c and composite
  // inertias Ic_i, children first (they have larger indices) (generalised
  // momentum p_i = S_i^T h_i = (M v)_i, RBDA sec. 6.2; not a paper equation)
  for (int i = 0; i < nb; ++i) {
    data.Ic[i] = model.inertia[i] + model.inertia_added[i];
    data.f[i] = data.Ic[i] * data.V[i];
  }
  for (int i = nb - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p < 0) continue;
    data.f[p] += data.X_parent[i].applyForceTranspose(data.f[i]);
    data.Ic[p] += transformInertiaToParent(data.X_parent[i], data.Ic[i]);
  }
  // right-hand side -M_b,rest v_rest and the 3 x 3 block M_bb (the CRBA walk
  // restricted to the base bodies, whose ancestors are base bodies)
  Vec3 rhs;
  Mat3 Mbb = Mat3::Zero();
  for (int i = 0; i < kBase; ++i) {
    rhs[i] = -motionSubspace(model, i).dot(data.f[i]);
    Vec3 F = data.Ic[i] * motionSubspace(model, i);
    Mbb(i, i) = motionSubspace(model, i).dot(F);
    int j = i;
    while (model.parent[j] >= 0) {
      F = data.X_parent[j].applyForceTranspose(F);
      j = model.parent[j];
      Mbb(i, j) = Mbb(j, i) = motionSubspace(model, j).dot(F);
    }
  }
  return Mbb.ldlt().solve(rhs);
}

}  // namespace snakesim

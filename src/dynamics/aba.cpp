#include "snakesim/dynamics/aba.hpp"

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

namespace {

// One ABA for both plain and hybrid dynamics: prescribed dofs keep their
// articulated inertia unprojected and carry their known acceleration inward.
template <bool kHybrid>
void abaImpl(const Model& model, Data& data, const Eigen::VectorXd* qacc_in, Eigen::VectorXd* tau_out) {
  const int nb = model.nbody;
  // pass 1 (outward kinematics done by forwardKinematics): initialise
  // articulated inertia and bias force, p_i = v_i x* I_i v_i - f_ext_i
  for (int i = 0; i < nb; ++i) {
    data.IA[i] = model.inertia[i] + model.inertia_added[i];
    data.pA[i] = crossForce(data.V[i], model.inertia[i] * data.V[i]) - data.f_ext[i];
  }
  // pass 2 (inward): project out each free joint, accumulate into the parent
  for (int i = nb - 1; i >= 0; --i) {
    const Vec3 S = motionSubspace(model, i);
    const double tau = data.qfrc_actuator[i] + data.qfrc_passive[i];
    Mat3 Ia;
    Vec3 pa;
    if (kHybrid && data.prescribed[i]) {
      // Featherstone RBDA sec. 9.2: a known qdd_i passes the inertia on whole
      Ia = data.IA[i];
      pa = data.pA[i] + Ia * (data.c[i] + S * (*qacc_in)[i]);
    } else {
      // U_i = IA_i S_i, D_i = S_i^T U_i, u_i = tau_i - S_i^T pA_i
      data.U[i] = data.IA[i] * S;
      data.D[i] = S.dot(data.U[i]);
      data.u[i] = tau - S.dot(data.pA[i]);
      // Ia = IA - U U^T / D, pa = pA + Ia c + U u / D
      Ia = data.IA[i] - data.U[i] * data.U[i].transpose() / data.D[i];
      pa = data.pA[i] + Ia * data.c[i] + data.U[i] * (data.u[i] / data.D[i]);
    }
    const int p = model.parent[i];
    if (p >= 0) {
      data.IA[p] += transformInertiaToParent(data.X_parent[i], Ia);
      data.pA[p] += data.X_parent[i].applyForceTranspose(pa);
    }
  }
  // pass 3 (outward): accelerations; the world accelerates at -g (gravity)
  const Vec3 a_world(0.0, -model.gravity.x(), -model.gravity.y());
  for (int i = 0; i < nb; ++i) {
    const int p = model.parent[i];
    const Vec3 S = motionSubspace(model, i);
    const Vec3 a_prime = data.X_parent[i].applyMotion(p < 0 ? a_world : data.a[p]) + data.c[i];
    if (kHybrid && data.prescribed[i]) {
      data.qacc[i] = (*qacc_in)[i];
      data.a[i] = a_prime + S * data.qacc[i];
      // generalised force the joint needs beyond what is applied
      const double tau = data.qfrc_actuator[i] + data.qfrc_passive[i];
      (*tau_out)[i] = S.dot(data.IA[i] * data.a[i] + data.pA[i]) - tau;
    } else {
      // qdd_i = (u_i - U_i^T a'_i) / D_i
      data.qacc[i] = (data.u[i] - data.U[i].dot(a_prime)) / data.D[i];
      data.a[i] = a_prime + S * data.qacc[i];
      if (kHybrid) (*tau_out)[i] = 0.0;
    }
  }
}

}  // namespace

void aba(const Model& model, Data& data) { abaImpl<false>(model, data, nullptr, nullptr); }

void abaHybrid(const Model& model, Data& data, const Eigen::VectorXd& qacc_in, Eigen::VectorXd& tau_out) {
  abaImpl<true>(model, data, &qacc_in, &tau_out);
}

}  // namespace snakesim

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
  // pass 2 (inward): project out each free joint, accumulate into the parent.
  // S_i = g e_k, so U_i = g IA_i e_k and S^T x = g x_k.
  for (int i = nb - 1; i >= 0; --i) {
    const JointAxis ax = jointAxis(model, i);
    const int k = ax.axis;
    const double g = ax.scale;
    const double tau = data.qfrc_actuator[i] + data.qfrc_passive[i];
    Mat3 Ia;
    Vec3 pa;
    if (kHybrid && data.prescribed[i]) {
      // Featherstone RBDA sec. 9.2: a known qdd_i passes the inertia on whole
      Ia = data.IA[i];
      Vec3 a_known = data.c[i];
      a_known[k] += g * (*qacc_in)[i];
      pa = data.pA[i] + Ia * a_known;
    } else if (k == 0) {
      // revolute: Ia = IA - IA e0 e0^T IA / IA_00 has a zero first row and
      // column, so only its 2x2 linear block is formed and transformed
      const Mat3& I = data.IA[i];
      data.U[i] = g * I.col(0);
      data.D[i] = g * data.U[i][0];
      data.u[i] = tau - g * data.pA[i][0];
      const double inv = 1.0 / I(0, 0);
      const double a11 = I(1, 1) - I(1, 0) * I(0, 1) * inv;
      const double a12 = I(1, 2) - I(1, 0) * I(0, 2) * inv;
      const double a22 = I(2, 2) - I(2, 0) * I(0, 2) * inv;
      // pa = pA + Ia c + U u / D
      const double uD = data.u[i] / data.D[i];
      const Vec3& ci = data.c[i];
      pa = data.pA[i] + data.U[i] * uD;
      pa[1] += a11 * ci[1] + a12 * ci[2];
      pa[2] += a12 * ci[1] + a22 * ci[2];
      const int p = model.parent[i];
      if (p >= 0) {
        data.IA[p] += transformInertiaToParentLinear(data.X_parent[i], a11, a12, a22);
        data.pA[p] += data.X_parent[i].applyForceTranspose(pa);
      }
      continue;
    } else {
      // U_i = IA_i S_i, D_i = S_i^T U_i, u_i = tau_i - S_i^T pA_i
      data.U[i] = g * data.IA[i].col(k);
      data.D[i] = g * data.U[i][k];
      data.u[i] = tau - g * data.pA[i][k];
      // Ia = IA - U U^T / D, pa = pA + Ia c + U u / D
      const double inv_D = 1.0 / data.D[i];
      Ia.noalias() = data.IA[i] - (inv_D * data.U[i]) * data.U[i].transpose();
      pa.noalias() = data.pA[i] + Ia * data.c[i] + data.U[i] * (data.u[i] * inv_D);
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
    const JointAxis ax = jointAxis(model, i);
    const Vec3 a_prime = data.X_parent[i].applyMotion(p < 0 ? a_world : data.a[p]) + data.c[i];
    if (kHybrid && data.prescribed[i]) {
      data.qacc[i] = (*qacc_in)[i];
      data.a[i] = a_prime;
      data.a[i][ax.axis] += ax.scale * data.qacc[i];
      // generalised force the joint needs beyond what is applied
      const double tau = data.qfrc_actuator[i] + data.qfrc_passive[i];
      (*tau_out)[i] = ax.scale * (data.IA[i] * data.a[i] + data.pA[i])[ax.axis] - tau;
    } else {
      // qdd_i = (u_i - U_i^T a'_i) / D_i
      data.qacc[i] = (data.u[i] - data.U[i].dot(a_prime)) / data.D[i];
      data.a[i] = a_prime;
      data.a[i][ax.axis] += ax.scale * data.qacc[i];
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

#include "snakesim/dynamics/aba.hpp"

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

namespace {

// One ABA for both plain and hybrid dynamics: prescribed dofs keep their
// articulated inertia unprojected and carry their known acceleration inward.
template <bool kHybrid>
void abaImpl(const Model& model, Data& data, const Eigen::VectorXd* qacc_in, Eigen::VectorXd* tau_out) {
  SNAKESIM_DEBUG_CHECK(model, data);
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
      // column, so only its 2x2 linear block is formed and transformed.
      // One division per body: D_inv = 1 / D, 1 / IA_00 = g^2 D_inv.
      const Mat3& I = data.IA[i];
      const double I00 = I(0, 0), I10 = I(1, 0), I20 = I(2, 0);
      const double g2 = g * g;
      const double D_inv = 1.0 / (g2 * I00);
      const double inv = g2 * D_inv;
      data.U[i] = Vec3(g * I00, g * I10, g * I20);
      data.D_inv[i] = D_inv;
      const Vec3& pAi = data.pA[i];
      const double u = tau - g * pAi[0];
      data.u[i] = u;
      const double a11 = I(1, 1) - I10 * I10 * inv;
      const double a12 = I(1, 2) - I10 * I20 * inv;
      const double a22 = I(2, 2) - I20 * I20 * inv;
      // pa = pA + Ia c + U u / D, with U u / D = I e0 (g u D_inv)
      const double uD = g * u * D_inv;
      const Vec3& ci = data.c[i];
      const double pa0 = pAi[0] + I00 * uD;
      const double pa1 = pAi[1] + I10 * uD + a11 * ci[1] + a12 * ci[2];
      const double pa2 = pAi[2] + I20 * uD + a12 * ci[1] + a22 * ci[2];
      const int p = model.parent[i];
      if (p >= 0) {
        // IA_p += X^T Ia X with X = [1 0; P R^T] (Ia has a zero first row and
        // column): 6 distinct entries of a symmetric Z
        const Transform2& X = data.X_parent[i];
        const double c = X.c, s = X.s;
        const double pp = -c * X.r.y() + s * X.r.x();
        const double qq = s * X.r.y() + c * X.r.x();
        const double w0 = a11 * pp + a12 * qq, w1 = a12 * pp + a22 * qq;
        const double b00 = c * a11 - s * a12, b01 = c * a12 - s * a22;
        const double b10 = s * a11 + c * a12, b11 = s * a12 + c * a22;
        const double z00 = pp * w0 + qq * w1, z10 = c * w0 - s * w1, z20 = s * w0 + c * w1;
        const double z11 = b00 * c - b01 * s, z12 = b00 * s + b01 * c, z22 = b10 * s + b11 * c;
        Mat3& IP = data.IA[p];
        IP(0, 0) += z00;
        IP(1, 0) += z10;
        IP(0, 1) += z10;
        IP(2, 0) += z20;
        IP(0, 2) += z20;
        IP(1, 1) += z11;
        IP(1, 2) += z12;
        IP(2, 1) += z12;
        IP(2, 2) += z22;
        // pA_p += X^T pa: force rotated into the parent, moment about its origin
        const double fx = c * pa1 - s * pa2, fy = s * pa1 + c * pa2;
        Vec3& pP = data.pA[p];
        pP[0] += pa0 + X.r.x() * fy - X.r.y() * fx;
        pP[1] += fx;
        pP[2] += fy;
      }
      continue;
    } else {
      // U_i = IA_i S_i, D_i = S_i^T U_i, u_i = tau_i - S_i^T pA_i
      data.U[i] = g * data.IA[i].col(k);
      const double inv_D = 1.0 / (g * data.U[i][k]);
      data.D_inv[i] = inv_D;
      data.u[i] = tau - g * data.pA[i][k];
      // Ia = IA - U U^T / D, pa = pA + Ia c + U u / D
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
      // qdd_i = (u_i - U_i^T a'_i) / D_i (data.D holds 1 / D_i)
      const Vec3& U = data.U[i];
      data.qacc[i] = (data.u[i] - (U[0] * a_prime[0] + U[1] * a_prime[1] + U[2] * a_prime[2])) * data.D_inv[i];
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

#include "oracles/lagrangian_000.hpp"

#include <cmath>
#include <stdexcept>

#include "snakesim/actuators/series_elastic.hpp"

namespace snakesim {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The constant matrices of paper 000's kinematics section.
struct Paper000Kinematics {
  MatrixXd Hl, Hr, Al, Ar, Cm, B1l, B2l, B1r, B2r, L;
  explicit Paper000Kinematics(const Paper000Params& p) {
    const int N = p.N, nq1 = N + 2;
    // H^l: 2l below the diagonal, l on it (the printed first row "1 0 .." is garbled)
    Hl = MatrixXd::Zero(N, N);
    for (int i = 0; i < N; ++i)
      for (int k = 0; k <= i; ++k) Hl(i, k) = k < i ? 2 * p.l : p.l;
    // H^r: rotor j at the distal joint of link j
    Hr = MatrixXd::Zero(N - 1, N);
    for (int j = 0; j < N - 1; ++j)
      for (int k = 0; k <= j; ++k) Hr(j, k) = 2 * p.l;
    const VectorXd Vl = VectorXd::Ones(N), Vr = VectorXd::Ones(N - 1);
    // A^l = -H^l + V V^T H^l / N, A^r = -H^r + V^r V^T H^l / N (after eqs 10, 17)
    Al = -Hl + Vl * Vl.transpose() * Hl / N;
    Ar = -Hr + Vr * Vl.transpose() * Hl / N;
    // C = [F V^l O]: theta_i = sum_{k>=i} alpha_k + theta_N
    Cm = MatrixXd::Zero(N, nq1);
    for (int i = 0; i < N; ++i) {
      for (int k = i; k < N - 1; ++k) Cm(i, k) = 1.0;
      Cm(i, N - 1) = 1.0;
    }
    // B_1 selects p_x, B_2 selects p_z
    B1l = MatrixXd::Zero(N, nq1);
    B2l = MatrixXd::Zero(N, nq1);
    B1l.col(N).setOnes();
    B2l.col(N + 1).setOnes();
    B1r = MatrixXd::Zero(N - 1, nq1);
    B2r = MatrixXd::Zero(N - 1, nq1);
    B1r.col(N).setOnes();
    B2r.col(N + 1).setOnes();
    // eq 17: theta^r = L q, L = [C_1, -P]
    L = MatrixXd::Zero(N - 1, 2 * N + 1);
    L.leftCols(nq1) = Cm.topRows(N - 1);
    L.rightCols(N - 1) = -p.n * MatrixXd::Identity(N - 1, N - 1);
  }
};

}  // namespace

Paper000Terms paper000Terms(const Paper000Params& p, const VectorXd& q, const VectorXd& qdot) {
  const int N = p.N, nq = 2 * N + 1, nq1 = N + 2;
  if (q.size() != nq || qdot.size() != nq || static_cast<int>(p.m_link.size()) != N ||
      static_cast<int>(p.J_link.size()) != N)
    throw std::invalid_argument("paper000Terms: sizes must be q, q' (2N+1), m_link, J_link (N)");
  const Paper000Kinematics k(p);
  const VectorXd q1 = q.head(nq1), qd1 = qdot.head(nq1);
  // link angles and rates (eq 10)
  const VectorXd th = k.Cm * q1, thd = k.Cm * qd1;
  const VectorXd S = th.array().sin(), C = th.array().cos();
  const MatrixXd Ml = Eigen::Map<const VectorXd>(p.m_link.data(), N).asDiagonal();
  const MatrixXd Il = Eigen::Map<const VectorXd>(p.J_link.data(), N).asDiagonal();
  const MatrixXd Mr = p.m_r * MatrixXd::Identity(N - 1, N - 1);
  // velocity Jacobians over q (eqs 8-9, 15-16), zero on the beta columns
  auto pad = [&](const MatrixXd& J1) {
    MatrixXd J = MatrixXd::Zero(J1.rows(), nq);
    J.leftCols(nq1) = J1;
    return J;
  };
  const MatrixXd Jxl = pad(k.B1l + k.Al * S.asDiagonal() * k.Cm);
  const MatrixXd Jzl = pad(k.B2l - k.Al * C.asDiagonal() * k.Cm);
  const MatrixXd Jxr = pad(k.B1r + k.Ar * S.asDiagonal() * k.Cm);
  const MatrixXd Jzr = pad(k.B2r - k.Ar * C.asDiagonal() * k.Cm);
  const MatrixXd Jth = pad(k.Cm);
  Paper000Terms t;
  // appendix: M^L, M^R, and [S_1 S_2; S_2^T S_3] = L^T I^r L (eq 31)
  t.M = Jxl.transpose() * Ml * Jxl + Jzl.transpose() * Ml * Jzl + Jth.transpose() * Il * Jth +
        Jxr.transpose() * Mr * Jxr + Jzr.transpose() * Mr * Jzr + p.J_r * k.L.transpose() * k.L;
  // Coriolis (derived): sum J^T m J' q', J'_x q' = A (cos .* th'^2), J'_z q' = A (sin .* th'^2)
  const VectorXd c2 = (C.array() * thd.array().square()).matrix(), s2 = (S.array() * thd.array().square()).matrix();
  t.coriolis = Jxl.transpose() * Ml * (k.Al * c2) + Jzl.transpose() * Ml * (k.Al * s2) +
               Jxr.transpose() * Mr * (k.Ar * c2) + Jzr.transpose() * Mr * (k.Ar * s2);
  // eqs 25-26: V = g (V^l)^T M^l Z^l + g (V^r)^T M^r Z^r, dZ/dq = J_z
  t.gravity = p.g * (Jzl.transpose() * Ml * VectorXd::Ones(N) + Jzr.transpose() * Mr * VectorXd::Ones(N - 1));
  // eq 23
  t.K_T = MatrixXd::Zero(nq, nq);
  const MatrixXd K = p.K * MatrixXd::Identity(N - 1, N - 1);
  t.K_T.topLeftCorner(N - 1, N - 1) = K;
  t.K_T.bottomRightCorner(N - 1, N - 1) = K;
  t.K_T.topRightCorner(N - 1, N - 1) = -K;
  t.K_T.bottomLeftCorner(N - 1, N - 1) = -K;
  return t;
}

Model paper000EngineModel(const Paper000Params& p) {
  SnakeParams sp;
  sp.links = p.N;
  sp.length = {2 * p.l};
  sp.mass = p.m_link;
  sp.inertia = p.J_link;
  sp.plane = Plane::kVertical;
  sp.g = p.g;
  Model m = buildSnake(sp);
  SeriesElasticParams se;
  se.rotor_mass = p.m_r;
  se.rotor_inertia = p.J_r;
  se.gear = p.n;
  se.stiffness = p.K;
  addSeriesElasticActuators(m, se);
  return m;
}

void paper000ToEngine(const Paper000Params& p, const Model& model, const VectorXd& q, const VectorXd& qdot,
                      VectorXd& q_e, VectorXd& v_e, MatrixXd& J, VectorXd& Jdot_qdot) {
  const int N = p.N, nq = 2 * N + 1, nq1 = N + 2;
  const Paper000Kinematics k(p);
  const VectorXd th = k.Cm * q.head(nq1), thd = k.Cm * qdot.head(nq1);
  const VectorXd S = th.array().sin(), C = th.array().cos();
  const Eigen::RowVectorXd w = Eigen::RowVectorXd::Ones(N) * k.Hl / N;  // (1/N) V^T H^l
  J = MatrixXd::Zero(nq, nq);
  q_e = VectorXd::Zero(nq);
  // base point: x0 = p_x - (1/N) V^T H^l cos(theta), z0 = p_z - (1/N) V^T H^l sin(theta)
  q_e[0] = q[N] - w.dot(C);
  q_e[1] = q[N + 1] - w.dot(S);
  J.row(0).head(nq1) = (w * S.asDiagonal() * k.Cm);
  J(0, N) += 1.0;
  J.row(1).head(nq1) = -(w * C.asDiagonal() * k.Cm);
  J(1, N + 1) += 1.0;
  // the tail's heading theta_1, then phi_j = theta_{j+1} - theta_j = -alpha_j
  q_e[2] = th[0];
  J.row(2).head(nq1) = k.Cm.row(0);
  for (int j = 0; j < N - 1; ++j) {
    const int d = model.joint_dof[j], r = model.rotor_dof[j];
    q_e[d] = -q[j];
    J(d, j) = -1.0;
    // beta (ours) = -beta (paper)
    q_e[r] = -q[N + 2 + j];
    J(r, N + 2 + j) = -1.0;
  }
  v_e = J * qdot;
  // velocity products of the base rows: d^2/dt^2 of -w cos(theta) and -w sin(theta) at theta'' = 0
  Jdot_qdot = VectorXd::Zero(nq);
  Jdot_qdot[0] = w.dot((C.array() * thd.array().square()).matrix());
  Jdot_qdot[1] = w.dot((S.array() * thd.array().square()).matrix());
}

}  // namespace snakesim

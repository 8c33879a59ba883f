// Paper 002 (Kalani & Akbarzadeh) eqs 6-13: the Lagrangian matrix form of
// the n-link planar snake, independent of the engine's tree algorithms.
//
// ---------------------------------------------------------------------------
// Derivation (the paper's text names M, H, F and B in eq 13 but gives none of
// their entries; everything below is derived from eqs 9-12).
//
// Indices 0-based: links i, j, k in 0..n-1; q = [theta_0 .. theta_{n-1}, x_b, y_b].
// Unit vectors e(t) = (cos t, sin t), e'(t) = de/dt = (-sin t, cos t).
//
// Kinematics, paper 002 eqs 9-10:
//   p_i = b + sum_{j<i} l_j e(theta_j) + d_i e(theta_i) = b + sum_j a_ij e(theta_j)
//   with a_ij = l_j (j < i), d_i (j = i), 0 (j > i); b = (x_b, y_b).
//   v_i = bdot + sum_j a_ij e'(theta_j) thetadot_j, so the CoM Jacobian is
//   dp_i/dtheta_j = a_ij e'(theta_j), dp_i/dx_b = (1, 0), dp_i/dy_b = (0, 1).
//
// Kinetic energy K = 1/2 sum_i (m_i |v_i|^2 + J_i thetadot_i^2) = 1/2 qd^T M qd:
//   M_theta_j,theta_k = mu_jk cos(theta_j - theta_k) + delta_jk J_j
//   M_theta_j,x       = -nu_j sin(theta_j),  M_theta_j,y = nu_j cos(theta_j)
//   M_xx = M_yy = sum_i m_i,  M_xy = 0
//   with constants mu_jk = sum_i m_i a_ij a_ik and nu_j = sum_i m_i a_ij.
//   Writing S_k = sum_{i>k} m_i (mass beyond link k):
//     nu_j  = m_j d_j + l_j S_j
//     mu_jj = m_j d_j^2 + l_j^2 S_j
//     mu_jk = l_j (m_k d_k + l_k S_k) = l_j nu_k   for j < k (mu symmetric).
//
// Coriolis/centrifugal term H of eq 12-13, H = d/dt(dK/dqd) - dK/dq - M qdd.
// With Christoffel symbols of the first kind
//   Gamma_r,st = 1/2 (dM_rs/dq_t + dM_rt/dq_s - dM_st/dq_r),
//   H_r = sum_{s,t} Gamma_r,st qd_s qd_t
//       = sum_t (dM/dq_t qd)_r qd_t - 1/2 qd^T (dM/dq_r) qd.
// M depends on the angles only. Its derivatives (dM/dx_b = dM/dy_b = 0):
//   d M_theta_j,theta_l / d theta_k = -mu_kl sin(theta_k - theta_l)  (j = k != l)
//                                      mu_jk sin(theta_j - theta_k)  (l = k != j)
//                                      0                              otherwise
//   d M_theta_j,x / d theta_k = -delta_jk nu_k cos(theta_k)
//   d M_theta_j,y / d theta_k = -delta_jk nu_k sin(theta_k)
// Substituting, the velocity products collapse to a closed form:
//   x_b:     H_x = -sum_k nu_k cos(theta_k) thetadot_k^2
//   y_b:     H_y = -sum_k nu_k sin(theta_k) thetadot_k^2
//   theta_j: d/dt dK/dthetadot_j contributes
//              -sum_k mu_jk sin(theta_j - theta_k)(thetadot_j - thetadot_k) thetadot_k
//              - nu_j thetadot_j (cos theta_j xdot_b + sin theta_j ydot_b);
//            -dK/dtheta_j contributes
//              +sum_k mu_jk sin(theta_j - theta_k) thetadot_j thetadot_k
//              + nu_j thetadot_j (cos theta_j xdot_b + sin theta_j ydot_b);
//            so H_theta_j = sum_k mu_jk sin(theta_j - theta_k) thetadot_k^2.
//   H contains no base velocity: x_b and y_b are cyclic.
//
// Gravity (not in paper 002, whose snake lies on the ground; eq 12's V):
//   V = -sum_i m_i g . p_i,  G = dV/dq:
//   G_theta_j = -nu_j g . e'(theta_j),  G_x = -g_x sum m_i,  G_y = -g_y sum m_i.
//
// Joint torques (eq 13's B tau): tau_i acts on the relative angle
//   phi_i = theta_{i+1} - theta_i, so its virtual work tau_i (dtheta_{i+1} - dtheta_i)
//   gives B_(i+1),i = +1, B_i,i = -1, zero elsewhere (rows x_b, y_b zero).
//
// Friction (eq 13's F): a force f_i at the CoM of link i and a moment n_i
//   on it have generalised force Q = sum_i J_i^T f_i + n_i e_theta_i; eq 13
//   carries it on the left, F = -Q.
// ---------------------------------------------------------------------------
#include "oracles/lagrangian_002.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace snakesim {

void ChainParams002::validate() const {
  const size_t n = l.size();
  if (n < 1) throw std::invalid_argument("ChainParams002: need at least one link");
  if (m.size() != n || d.size() != n || J.size() != n)
    throw std::invalid_argument(fmt::format("ChainParams002: sizes l {} m {} d {} J {} differ", n, m.size(),
                                            d.size(), J.size()));
  for (size_t i = 0; i < n; ++i)
    if (!(l[i] > 0.0) || !(m[i] > 0.0) || !(J[i] >= 0.0))
      throw std::invalid_argument(fmt::format("ChainParams002: link {} has l = {}, m = {}, J = {}", i, l[i],
                                              m[i], J[i]));
}

ChainParams002 chainParamsFromModel(const Model& model) {
  for (int r : model.rotor_dof)
    if (r >= 0) throw std::invalid_argument("chainParamsFromModel: paper 002's chain has no rotors");
  if (model.nv != model.nlink + 2) throw std::invalid_argument("chainParamsFromModel: model is not a plain chain");
  ChainParams002 p;
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    if (model.com[b].y() != 0.0)
      throw std::invalid_argument(fmt::format("chainParamsFromModel: link {} has its CoM off the axis", i));
    p.l.push_back(model.link_length[i]);
    p.m.push_back(model.mass[b]);
    p.d.push_back(model.com[b].x());
    p.J.push_back(model.inertia_com[b]);
  }
  p.validate();
  return p;
}

Lagrangian002::Lagrangian002(ChainParams002 params, const Vec2& gravity)
    : p_(std::move(params)), g_(gravity), n_(p_.n()) {
  p_.validate();
  // S_k = sum_{i>k} m_i, the mass beyond link k (derived)
  std::vector<double> S(n_, 0.0);
  for (int k = n_ - 2; k >= 0; --k) S[k] = S[k + 1] + p_.m[k + 1];
  // nu_j = sum_i m_i a_ij = m_j d_j + l_j S_j (derived)
  nu_ = Eigen::VectorXd(n_);
  for (int j = 0; j < n_; ++j) nu_[j] = p_.m[j] * p_.d[j] + p_.l[j] * S[j];
  // mu_jk = sum_i m_i a_ij a_ik: diagonal m_j d_j^2 + l_j^2 S_j, off-diagonal l_min(j,k) nu_max(j,k) (derived)
  mu_ = Eigen::MatrixXd(n_, n_);
  for (int j = 0; j < n_; ++j) {
    mu_(j, j) = p_.m[j] * p_.d[j] * p_.d[j] + p_.l[j] * p_.l[j] * S[j];
    for (int k = j + 1; k < n_; ++k) mu_(j, k) = mu_(k, j) = p_.l[j] * nu_[k];
  }
}

void Lagrangian002::checkSize(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != nq())
    throw std::invalid_argument(fmt::format("Lagrangian002: {} has size {}, expected {}", what, v.size(), nq()));
}

std::vector<Vec2> Lagrangian002::comPositions(const Eigen::VectorXd& q) const {
  checkSize(q, "q");
  std::vector<Vec2> p(n_);
  // paper 002 eqs 9-10: p_i = b + sum_{j<i} l_j e(theta_j) + d_i e(theta_i)
  Vec2 joint(q[n_], q[n_ + 1]);
  for (int i = 0; i < n_; ++i) {
    const Vec2 e(std::cos(q[i]), std::sin(q[i]));
    p[i] = joint + p_.d[i] * e;
    joint += p_.l[i] * e;
  }
  return p;
}

std::vector<Vec2> Lagrangian002::comVelocities(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  checkSize(q, "q");
  checkSize(qd, "qd");
  std::vector<Vec2> v(n_);
  // d/dt of eqs 9-10: v_i = bdot + sum_{j<i} l_j e'(theta_j) thetadot_j + d_i e'(theta_i) thetadot_i
  Vec2 joint(qd[n_], qd[n_ + 1]);
  for (int i = 0; i < n_; ++i) {
    const Vec2 ep(-std::sin(q[i]), std::cos(q[i]));
    v[i] = joint + p_.d[i] * qd[i] * ep;
    joint += p_.l[i] * qd[i] * ep;
  }
  return v;
}

Eigen::MatrixXd Lagrangian002::comJacobian(const Eigen::VectorXd& q, int link) const {
  checkSize(q, "q");
  if (link < 0 || link >= n_) throw std::invalid_argument(fmt::format("Lagrangian002: link {} out of range", link));
  Eigen::MatrixXd Jc = Eigen::MatrixXd::Zero(2, nq());
  // dp_i/dtheta_j = a_ij e'(theta_j) (derived from eqs 9-10)
  for (int j = 0; j <= link; ++j) {
    const double a = j < link ? p_.l[j] : p_.d[link];
    Jc(0, j) = -a * std::sin(q[j]);
    Jc(1, j) = a * std::cos(q[j]);
  }
  // dp_i/d(x_b, y_b) = identity
  Jc(0, n_) = 1.0;
  Jc(1, n_ + 1) = 1.0;
  return Jc;
}

double Lagrangian002::kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  // K = 1/2 sum_i (m_i |v_ci|^2 + J_i thetadot_i^2), from the CoM velocities of eqs 9-10
  const std::vector<Vec2> v = comVelocities(q, qd);
  double K = 0.0;
  for (int i = 0; i < n_; ++i) K += 0.5 * (p_.m[i] * v[i].squaredNorm() + p_.J[i] * qd[i] * qd[i]);
  return K;
}

double Lagrangian002::potentialEnergy(const Eigen::VectorXd& q) const {
  // V = -sum_i m_i g . p_ci (derived; paper 002 has V = 0)
  const std::vector<Vec2> p = comPositions(q);
  double V = 0.0;
  for (int i = 0; i < n_; ++i) V -= p_.m[i] * g_.dot(p[i]);
  return V;
}

Eigen::MatrixXd Lagrangian002::massMatrix(const Eigen::VectorXd& q) const {
  checkSize(q, "q");
  const int x = n_, y = n_ + 1;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nq(), nq());
  for (int j = 0; j < n_; ++j) {
    // paper 002 eq 13, M (derived): angle block mu_jk cos(theta_j - theta_k) + delta_jk J_j
    M(j, j) = mu_(j, j) + p_.J[j];
    for (int k = j + 1; k < n_; ++k) M(j, k) = M(k, j) = mu_(j, k) * std::cos(q[j] - q[k]);
    // angle-base coupling nu_j e'(theta_j)
    M(j, x) = M(x, j) = -nu_[j] * std::sin(q[j]);
    M(j, y) = M(y, j) = nu_[j] * std::cos(q[j]);
  }
  // base block: total mass, no x-y coupling
  double mass = 0.0;
  for (double mi : p_.m) mass += mi;
  M(x, x) = M(y, y) = mass;
  return M;
}

Eigen::MatrixXd Lagrangian002::massMatrixDerivative(const Eigen::VectorXd& q, int k) const {
  checkSize(q, "q");
  if (k < 0 || k >= nq()) throw std::invalid_argument(fmt::format("Lagrangian002: coordinate {} out of range", k));
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nq(), nq());
  // M does not depend on x_b, y_b (derived)
  if (k >= n_) return D;
  // dM_theta_k,theta_l / dtheta_k = -mu_kl sin(theta_k - theta_l), l != k (and its transpose)
  for (int l = 0; l < n_; ++l) {
    if (l == k) continue;
    D(k, l) = D(l, k) = -mu_(k, l) * std::sin(q[k] - q[l]);
  }
  // dM_theta_k,(x,y) / dtheta_k = -nu_k (cos theta_k, sin theta_k)
  D(k, n_) = D(n_, k) = -nu_[k] * std::cos(q[k]);
  D(k, n_ + 1) = D(n_ + 1, k) = -nu_[k] * std::sin(q[k]);
  return D;
}

Eigen::VectorXd Lagrangian002::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  checkSize(q, "q");
  checkSize(qd, "qd");
  Eigen::VectorXd H = Eigen::VectorXd::Zero(nq());
  for (int j = 0; j < n_; ++j) {
    const double w2 = qd[j] * qd[j];
    // paper 002 eq 13, H (derived): H_theta_r = sum_k mu_rk sin(theta_r - theta_k) thetadot_k^2
    for (int r = 0; r < n_; ++r)
      if (r != j) H[r] += mu_(r, j) * std::sin(q[r] - q[j]) * w2;
    // H_x, H_y = -sum_k nu_k e(theta_k) thetadot_k^2
    H[n_] -= nu_[j] * std::cos(q[j]) * w2;
    H[n_ + 1] -= nu_[j] * std::sin(q[j]) * w2;
  }
  return H;
}

Eigen::VectorXd Lagrangian002::coriolisChristoffel(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  checkSize(q, "q");
  checkSize(qd, "qd");
  // H_r = sum_{s,t} Gamma_r,st qd_s qd_t = sum_t (dM/dq_t qd)_r qd_t - 1/2 qd^T dM/dq_r qd (derived)
  Eigen::VectorXd H = Eigen::VectorXd::Zero(nq());
  for (int t = 0; t < nq(); ++t) {
    const Eigen::MatrixXd D = massMatrixDerivative(q, t);
    H += (D * qd) * qd[t];
    H[t] -= 0.5 * qd.dot(D * qd);
  }
  return H;
}

Eigen::VectorXd Lagrangian002::gravityTerm(const Eigen::VectorXd& q) const {
  checkSize(q, "q");
  Eigen::VectorXd G = Eigen::VectorXd::Zero(nq());
  // G = dV/dq with V = -sum_i m_i g . p_i (derived): G_theta_j = -nu_j g . e'(theta_j)
  double mass = 0.0;
  for (int j = 0; j < n_; ++j) {
    G[j] = -nu_[j] * (-g_.x() * std::sin(q[j]) + g_.y() * std::cos(q[j]));
    mass += p_.m[j];
  }
  // G_x, G_y = -g sum m_i
  G[n_] = -mass * g_.x();
  G[n_ + 1] = -mass * g_.y();
  return G;
}

Eigen::MatrixXd Lagrangian002::actuationMatrix() const {
  // paper 002 eq 13, B (derived): tau_i acts +1 on theta_{i+1}, -1 on theta_i
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(nq(), n_ - 1);
  for (int i = 0; i < n_ - 1; ++i) {
    B(i, i) = -1.0;
    B(i + 1, i) = 1.0;
  }
  return B;
}

Eigen::VectorXd Lagrangian002::frictionTerm(const Eigen::VectorXd& q, const std::vector<Vec2>& link_forces,
                                            const std::vector<double>& link_moments) const {
  checkSize(q, "q");
  if (static_cast<int>(link_forces.size()) != n_)
    throw std::invalid_argument(fmt::format("Lagrangian002: {} link forces for {} links", link_forces.size(), n_));
  if (!link_moments.empty() && static_cast<int>(link_moments.size()) != n_)
    throw std::invalid_argument(fmt::format("Lagrangian002: {} link moments for {} links", link_moments.size(), n_));
  // paper 002 eq 13, F (derived): F = -sum_i (J_i^T f_i + n_i e_theta_i)
  Eigen::VectorXd F = Eigen::VectorXd::Zero(nq());
  for (int i = 0; i < n_; ++i) {
    const Vec2& f = link_forces[i];
    // J_i^T f_i: angles j <= i get a_ij e'(theta_j) . f_i, the base gets f_i
    for (int j = 0; j <= i; ++j) {
      const double a = j < i ? p_.l[j] : p_.d[i];
      F[j] -= a * (-std::sin(q[j]) * f.x() + std::cos(q[j]) * f.y());
    }
    F[n_] -= f.x();
    F[n_ + 1] -= f.y();
    if (!link_moments.empty()) F[i] -= link_moments[i];
  }
  return F;
}

Eigen::VectorXd Lagrangian002::frictionTerm(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                            const LinkForceFn002& law) const {
  // per-link force law at the CoM state of eqs 9-10 and their derivative
  const std::vector<Vec2> p = comPositions(q);
  const std::vector<Vec2> v = comVelocities(q, qd);
  std::vector<Vec2> f(n_);
  for (int i = 0; i < n_; ++i) f[i] = law(i, LinkState002{p[i], v[i], q[i], qd[i]});
  return frictionTerm(q, f);
}

Eigen::VectorXd Lagrangian002::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                            const Eigen::VectorXd& tau, const std::vector<Vec2>& link_forces,
                                            const std::vector<double>& link_moments) const {
  checkSize(qd, "qd");
  if (tau.size() != n_ - 1)
    throw std::invalid_argument(fmt::format("Lagrangian002: tau has size {}, expected {}", tau.size(), n_ - 1));
  // paper 002 eq 13 solved for qdd: M qdd = B tau - H - G - F (M is SPD)
  const Eigen::VectorXd rhs =
      actuationMatrix() * tau - coriolis(q, qd) - gravityTerm(q) - frictionTerm(q, link_forces, link_moments);
  return massMatrix(q).ldlt().solve(rhs);
}

Eigen::VectorXd Lagrangian002::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                            const Eigen::VectorXd& tau, const LinkForceFn002& law) const {
  const std::vector<Vec2> p = comPositions(q);
  const std::vector<Vec2> v = comVelocities(q, qd);
  std::vector<Vec2> f(n_);
  for (int i = 0; i < n_; ++i) f[i] = law(i, LinkState002{p[i], v[i], q[i], qd[i]});
  return acceleration(q, qd, tau, f);
}

Eigen::MatrixXd engineToPaperMatrix(int n) {
  if (n < 1) throw std::invalid_argument(fmt::format("engineToPaperMatrix: n = {} < 1", n));
  // engine (x, y, theta_1, phi_1 .. phi_{n-1}) -> paper (theta_1 .. theta_n, x_b, y_b)
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n + 2, n + 2);
  for (int i = 0; i < n; ++i) {
    // paper 002 eqs 6-8: theta_i = theta_1 + sum_{k<i} phi_k (same for rates and accelerations)
    T(i, 2) = 1.0;
    for (int k = 1; k <= i; ++k) T(i, 2 + k) = 1.0;
  }
  // x_b, y_b are the engine's base slides
  T(n, 0) = 1.0;
  T(n + 1, 1) = 1.0;
  return T;
}

Eigen::VectorXd engineToPaper(const Eigen::VectorXd& x_engine) {
  const int n = static_cast<int>(x_engine.size()) - 2;
  if (n < 1) throw std::invalid_argument("engineToPaper: need n + 2 >= 3 coordinates");
  Eigen::VectorXd x(n + 2);
  // paper 002 eq 6 (eqs 7-8 for rates and accelerations): running sum of joint angles
  double theta = x_engine[2];
  for (int i = 0; i < n; ++i) {
    if (i > 0) theta += x_engine[2 + i];
    x[i] = theta;
  }
  x[n] = x_engine[0];
  x[n + 1] = x_engine[1];
  return x;
}

Eigen::VectorXd paperToEngine(const Eigen::VectorXd& x_paper) {
  const int n = static_cast<int>(x_paper.size()) - 2;
  if (n < 1) throw std::invalid_argument("paperToEngine: need n + 2 >= 3 coordinates");
  Eigen::VectorXd x(n + 2);
  x[0] = x_paper[n];
  x[1] = x_paper[n + 1];
  x[2] = x_paper[0];
  // inverse of paper 002 eq 6: phi_k = theta_{k+1} - theta_k
  for (int k = 1; k < n; ++k) x[2 + k] = x_paper[k] - x_paper[k - 1];
  return x;
}

}  // namespace snakesim

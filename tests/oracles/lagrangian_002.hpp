#pragma once
/// Paper 002's Lagrangian matrix formulation of the n-link planar snake
/// (Kalani & Akbarzadeh, "Effect of friction models on snake robot
/// performance", eqs 6-13), written independently of the engine's tree
/// algorithms (no spatial algebra, no Model traversal). It is the reference
/// the ABA, RNEA and CRBA are tested against (issue 2 item 3, STYLE.md sec. 4).
///
/// Coordinates (paper 002 eq 11): q = [theta_1 .. theta_n, x_b, y_b]:
/// absolute link angles to the world x axis, then the tail end of link 1.
/// Indices in code are 0-based: q[i] = theta_{i+1} for i < n, q[n] = x_b,
/// q[n+1] = y_b. Link i (0-based) has length l_i, mass m_i, CoM at distance
/// d_i from its proximal joint on the link axis, inertia J_i about the CoM.
///
/// Equation of motion (paper 002 eq 13, plus a gravity term the paper does
/// not have because its snake lies on the ground):
///
///     M(q) qdd + H(q, qd) + G(q) + F = B tau
///
/// F is on the same side as M qdd, as in eq 13: F = -(generalised force of
/// the per-link friction forces), so a force that opposes motion gives
/// F . qd >= 0. The paper's text gives M, H, F, B only by name; their
/// entries here are derived (see src/dynamics/lagrangian_002.cpp).
///
/// This is a reference formulation: O(n^2) per call (O(n^3) for the
/// Christoffel form) and it allocates. Do not put it in a time step.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "snakesim/spatial/spatial.hpp"
#include "snakesim/model/model.hpp"

namespace snakesim {

/// Link parameters of the chain (sizes n): lengths l (m), masses m (kg), CoM
/// distance d from the proximal joint (m), inertia J about the CoM (kg m^2).
struct ChainParams002 {
  std::vector<double> l, m, d, J;
  int n() const { return static_cast<int>(l.size()); }
  /// Throws std::invalid_argument on mismatched sizes, n < 1, or l, m <= 0, J < 0.
  void validate() const;
};

/// The chain parameters of an engine snake built by buildSnake(). Throws
/// std::invalid_argument if the model has rotors or a CoM off the link axis
/// (paper 002 eqs 9-10 put the CoM on the axis).
ChainParams002 chainParamsFromModel(const Model& model);

/// Kinematic state of one link for a friction callback (world axes).
struct LinkState002 {
  Vec2 p_com;     ///< CoM position (m), paper 002 eqs 9-10
  Vec2 v_com;     ///< CoM velocity (m/s), time derivative of eqs 9-10
  double theta;   ///< absolute angle (rad)
  double omega;   ///< absolute angular rate (rad/s)
};

/// Force (N, world axes) at the CoM of link `link` (0-based) for a link state.
using LinkForceFn002 = std::function<Vec2(int link, const LinkState002& s)>;

class Lagrangian002 {
 public:
  /// gravity: in-plane gravity vector (m/s^2), zero for a horizontal plane.
  explicit Lagrangian002(ChainParams002 params, const Vec2& gravity = Vec2::Zero());

  int n() const { return n_; }
  /// Number of generalised coordinates, n + 2.
  int nq() const { return n_ + 2; }
  const ChainParams002& params() const { return p_; }
  const Vec2& gravityVector() const { return g_; }

  /// Constant coefficients of M (derived): mu (n, n) with
  /// M_theta_j,theta_k = mu_jk cos(theta_j - theta_k) + delta_jk J_j, and
  /// nu (n) with M_theta_j,(x,y) = nu_j (-sin theta_j, cos theta_j).
  const Eigen::MatrixXd& mu() const { return mu_; }
  const Eigen::VectorXd& nu() const { return nu_; }

  /// CoM positions of the n links (m), paper 002 eqs 9-10. q (n+2).
  std::vector<Vec2> comPositions(const Eigen::VectorXd& q) const;
  /// CoM velocities (m/s): d/dt of eqs 9-10. q, qd (n+2).
  std::vector<Vec2> comVelocities(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// Jacobian d p_com,i / dq (2, n+2) of link i.
  Eigen::MatrixXd comJacobian(const Eigen::VectorXd& q, int link) const;

  /// Kinetic energy sum_i (m_i |v_ci|^2 + J_i thetadot_i^2) / 2 (J).
  double kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// Potential energy V = -sum_i m_i g . p_ci (J).
  double potentialEnergy(const Eigen::VectorXd& q) const;

  /// M(q) (n+2, n+2), paper 002 eq 13, from eqs 9-10 and the kinetic energy.
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q) const;
  /// dM/dq_k (n+2, n+2), analytically (derived). Zero for k = n, n+1.
  Eigen::MatrixXd massMatrixDerivative(const Eigen::VectorXd& q, int k) const;
  /// H(q, qd) (n+2), Coriolis and centrifugal terms of paper 002 eq 13, in
  /// closed form (derived): H_theta_j = sum_k mu_jk sin(theta_j - theta_k) thetadot_k^2,
  /// H_x = -sum_k nu_k cos(theta_k) thetadot_k^2, H_y = -sum_k nu_k sin(theta_k) thetadot_k^2.
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// The same H from Christoffel symbols of the first kind built from
  /// massMatrixDerivative (derived), O(n^3): an internal cross-check.
  Eigen::VectorXd coriolisChristoffel(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// G(q) = dV/dq (n+2) (N m for angles, N for x_b, y_b); zero without gravity.
  Eigen::VectorXd gravityTerm(const Eigen::VectorXd& q) const;
  /// B (n+2, n-1), paper 002 eq 13: joint torque tau_i (between links i and
  /// i+1) acts +tau_i on link i+1 and -tau_i on link i.
  Eigen::MatrixXd actuationMatrix() const;
  /// F (n+2), paper 002 eq 13: -sum_i J_i^T f_i - sum_i e_theta_i n_i for
  /// world forces f_i at the CoMs (size n) and optional moments n_i (size n
  /// or empty), N and N m.
  Eigen::VectorXd frictionTerm(const Eigen::VectorXd& q, const std::vector<Vec2>& link_forces,
                               const std::vector<double>& link_moments = {}) const;
  /// F from a per-link force law evaluated at the state (q, qd).
  Eigen::VectorXd frictionTerm(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               const LinkForceFn002& law) const;

  /// qdd (n+2) from paper 002 eq 13: M qdd = B tau - H - G - F, tau (n-1).
  Eigen::VectorXd acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& tau,
                               const std::vector<Vec2>& link_forces,
                               const std::vector<double>& link_moments = {}) const;
  /// qdd with friction from a per-link force law.
  Eigen::VectorXd acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& tau,
                               const LinkForceFn002& law) const;

 private:
  void checkSize(const Eigen::VectorXd& v, const char* what) const;
  ChainParams002 p_;
  Vec2 g_;
  int n_;
  Eigen::MatrixXd mu_;
  Eigen::VectorXd nu_;
};

/// The constant matrix T (n+2, n+2) with x_paper = T x_engine, for an n-link
/// chain whose engine coordinates are (x, y, theta_1, phi_1 .. phi_{n-1})
/// (paper 002 eqs 6-8: theta_i = theta_1 + sum_{k<i} phi_k; x_b, y_b = base).
/// The same T maps positions, rates and accelerations; generalised forces map
/// back as Q_engine = T^T Q_paper and the mass matrix as M_engine = T^T M T.
Eigen::MatrixXd engineToPaperMatrix(int n);
/// Engine coordinates (or rates, or accelerations) (n+2) to paper 002's (n+2).
Eigen::VectorXd engineToPaper(const Eigen::VectorXd& x_engine);
/// Paper 002 coordinates (or rates, or accelerations) back to the engine's:
/// phi_k = theta_{k+1} - theta_k.
Eigen::VectorXd paperToEngine(const Eigen::VectorXd& x_paper);

}  // namespace snakesim

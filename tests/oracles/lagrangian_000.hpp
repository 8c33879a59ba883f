#pragma once
/// Paper 000's own Euler-Lagrange matrix formulation of the vertical-plane
/// snake with series elastic actuators (eqs 2-31 and the appendix), as a
/// reference for the engine (crba / rnea on the model built with
/// addSeriesElasticActuators).
///
/// Generalised coordinates (paper 000, after eq 7):
///   q = [alpha_1..alpha_{N-1}, theta_N, p_x, p_z, beta_1..beta_{N-1}]  (2N+1)
/// with alpha_j = theta_j - theta_{j+1}, theta_N the head's absolute angle,
/// (p_x, p_z) the mean of the link centres (the robot's CoM for equal links)
/// and beta_j the motor output angles, rotor rate theta_r = theta_l - n beta
/// (eq 17). All links have the length 2l (the paper's assumption).
///
/// The appendix's Coriolis matrices are garbled in the text. They are derived
/// here instead: every body's velocity is J(q) q' with J = B + A S_theta C
/// (eqs 8-9, 15-16) or constant (eqs 10, 17), and for T = sum q'^T J^T m J q' / 2
/// the Euler-Lagrange terms d/dt(dT/dq') - dT/dq reduce to
///   sum_bodies J^T m (J q'' + J' q')
/// (the term J'^T m J q' cancels dT/dq because dJ/dq_k q' is symmetric in the
/// mixed second derivatives of the positions). So the Coriolis vector is
///   c(q, q') = sum J^T m J' q',  J'_x q' = A (cos theta .* theta'^2),
///                                  J'_z q' = A (sin theta .* theta'^2),
/// which equals the Christoffel-symbol form of the mass matrix (the test
/// checks it against the engine's RNEA).
#include <vector>

#include <Eigen/Core>

#include "snakesim/model/model.hpp"

namespace snakesim {

struct Paper000Params {
  int N = 6;                    ///< links
  double l = 0.035;             ///< half link length (m): links are 2l long
  std::vector<double> m_link;   ///< (N) kg
  std::vector<double> J_link;   ///< (N) kg m^2 about the link centre
  double m_r = 0.02;            ///< rotor mass (kg)
  double J_r = 2.5e-7;          ///< rotor inertia (kg m^2)
  double n = 255.0;             ///< gear ratio
  double K = 5.0;               ///< spring stiffness (N m/rad)
  double g = 9.81;              ///< m/s^2
};

struct Paper000Terms {
  Eigen::MatrixXd M;         ///< (2N+1)^2: [[M^L + M^R + S_1, S_2], [S_2^T, S_3]] (eq 31)
  Eigen::VectorXd coriolis;  ///< (2N+1): [C^L + C^R; O_A] (derived, see above)
  Eigen::VectorXd gravity;   ///< (2N+1): d(V_2 + V_3)/dq (eqs 25-26)
  Eigen::MatrixXd K_T;       ///< (2N+1)^2 (eq 23)
};

/// The terms of eq 31 at (q, q'), paper coordinates.
Paper000Terms paper000Terms(const Paper000Params& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);

/// The engine's model of the same robot: buildSnake (vertical plane, links
/// 2l, centres at l) plus addSeriesElasticActuators (gear n).
Model paper000EngineModel(const Paper000Params& p);

/// Maps paper coordinates to the engine's (q_e, v_e), with the Jacobian
/// J = dq_e/dq_p ((2N+1)^2) and the velocity product J' q'_p.
void paper000ToEngine(const Paper000Params& p, const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                      Eigen::VectorXd& q_e, Eigen::VectorXd& v_e, Eigen::MatrixXd& J, Eigen::VectorXd& Jdot_qdot);

}  // namespace snakesim

#pragma once
// Hand-derived closed forms for N = 2: two links on a floating base in the
// engine's coordinates q = (x, y, th, ph): (x, y) the tail end of link 1, th
// its absolute angle, ph the joint angle, so link 2's angle is th2 = th + ph.
// (nv = N + 2 = 4: the mass matrix is 4 x 4.)
//
// Link k: length l_k (only l_1 matters), mass m_k, CoM at d_k from its
// proximal joint, inertia J_k about the CoM. Gravity g = (g_x, g_y).
//
//   p1 = b + d1 e(th),            v1 = bd + d1 e'(th) thd
//   p2 = b + l1 e(th) + d2 e(th2), v2 = bd + l1 e'(th) thd + d2 e'(th2) (thd + phd)
//   with e(a) = (cos a, sin a), e'(a) = (-sin a, cos a).
//
// Mass matrix from K = sum 1/2 m_k |v_k|^2 + 1/2 J_1 thd^2 + 1/2 J_2 (thd + phd)^2,
// writing A = m1 d1 + m2 l1 (first moment about the tail of what moves with th
// at lever l1 or d1), s = sin, c = cos:
//   M_xx = M_yy = m1 + m2,   M_xy = 0
//   M_x,th = -A s(th) - m2 d2 s(th2),   M_x,ph = -m2 d2 s(th2)
//   M_y,th =  A c(th) + m2 d2 c(th2),   M_y,ph =  m2 d2 c(th2)
//   M_th,th = J1 + m1 d1^2 + J2 + m2 (l1^2 + d2^2 + 2 l1 d2 c(ph))
//   M_th,ph = J2 + m2 (d2^2 + l1 d2 c(ph))
//   M_ph,ph = J2 + m2 d2^2
//
// Velocity products (d/dt dK/dqd - dK/dq - M qdd), with h = m2 l1 d2 s(ph):
//   x:  -A c(th) thd^2 - m2 d2 c(th2) (thd + phd)^2
//   y:  -A s(th) thd^2 - m2 d2 s(th2) (thd + phd)^2
//   th: -h (2 thd phd + phd^2)     (the base terms cancel, as for one rod)
//   ph:  h thd^2
// (th and ph are the classic double pendulum's: the floating base only adds
// the x, y rows and the coupling entries of M.)
//
// Gravity, V = -g . (m1 p1 + m2 p2):
//   dV/dx = -(m1 + m2) g_x,  dV/dy = -(m1 + m2) g_y
//   dV/dth = -g . (A e'(th) + m2 d2 e'(th2)),  dV/dph = -g . (m2 d2 e'(th2))
#include <cmath>

#include <Eigen/Core>

namespace snakesim::oracles {

struct TwoLinkParams {
  double l1;
  double m1, d1, J1;
  double m2, d2, J2;
};

inline Eigen::Matrix4d twoLinkMassMatrix(const TwoLinkParams& p, double th, double ph) {
  const double th2 = th + ph;
  const double A = p.m1 * p.d1 + p.m2 * p.l1;
  const double mt = p.m1 + p.m2;
  const double Mxth = -A * std::sin(th) - p.m2 * p.d2 * std::sin(th2);
  const double Mxph = -p.m2 * p.d2 * std::sin(th2);
  const double Myth = A * std::cos(th) + p.m2 * p.d2 * std::cos(th2);
  const double Myph = p.m2 * p.d2 * std::cos(th2);
  const double Mthth = p.J1 + p.m1 * p.d1 * p.d1 + p.J2 +
                       p.m2 * (p.l1 * p.l1 + p.d2 * p.d2 + 2.0 * p.l1 * p.d2 * std::cos(ph));
  const double Mthph = p.J2 + p.m2 * (p.d2 * p.d2 + p.l1 * p.d2 * std::cos(ph));
  const double Mphph = p.J2 + p.m2 * p.d2 * p.d2;
  Eigen::Matrix4d M;
  M << mt, 0.0, Mxth, Mxph,
       0.0, mt, Myth, Myph,
       Mxth, Myth, Mthth, Mthph,
       Mxph, Myph, Mthph, Mphph;
  return M;
}

/// Velocity products plus gravity: b such that M qdd + b = Q.
inline Eigen::Vector4d twoLinkBias(const TwoLinkParams& p, double th, double ph, double thd, double phd,
                                   double g_x, double g_y) {
  const double th2 = th + ph, w2 = thd + phd;
  const double A = p.m1 * p.d1 + p.m2 * p.l1;
  const double h = p.m2 * p.l1 * p.d2 * std::sin(ph);
  // g . e'(a) = -g_x sin a + g_y cos a
  const double ge1 = -g_x * std::sin(th) + g_y * std::cos(th);
  const double ge2 = -g_x * std::sin(th2) + g_y * std::cos(th2);
  Eigen::Vector4d b;
  b[0] = -A * std::cos(th) * thd * thd - p.m2 * p.d2 * std::cos(th2) * w2 * w2 - (p.m1 + p.m2) * g_x;
  b[1] = -A * std::sin(th) * thd * thd - p.m2 * p.d2 * std::sin(th2) * w2 * w2 - (p.m1 + p.m2) * g_y;
  b[2] = -h * (2.0 * thd * phd + phd * phd) - (A * ge1 + p.m2 * p.d2 * ge2);
  b[3] = h * thd * thd - p.m2 * p.d2 * ge2;
  return b;
}

}  // namespace snakesim::oracles

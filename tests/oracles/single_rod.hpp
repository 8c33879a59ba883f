#pragma once
// Hand-derived closed forms for N = 1: one floating rod in the engine's
// coordinates q = (x, y, theta), (x, y) the rod's proximal (tail) end.
// Written from first principles, not from the engine or from paper 002's
// matrix form, so that crba() and rnea() are checked against something
// independent (STYLE.md sec. 4, tests/oracles/).
//
// Rod: mass m, CoM at distance d along the rod from the tail end, inertia J
// about the CoM. In-plane gravity vector g = (g_x, g_y).
//
//   CoM          p = (x + d cos th, y + d sin th)
//   CoM velocity v = (xd - d sin th thd, yd + d cos th thd)
//   K = 1/2 m |v|^2 + 1/2 J thd^2
//     = 1/2 m (xd^2 + yd^2) + 1/2 (J + m d^2) thd^2
//       + m d thd (-sin th xd + cos th yd)
//   so M = [ m            0            -m d sin th ]
//          [ 0            m             m d cos th ]
//          [ -m d sin th  m d cos th    J + m d^2  ]
//
//   Lagrange's equations, velocity-product part (d/dt dK/dqd - dK/dq - M qdd):
//     x:  d/dt(-m d sin th thd) -> -m d cos th thd^2
//     y:  d/dt( m d cos th thd) -> -m d sin th thd^2
//     th: d/dt(m d (-sin th xd + cos th yd)) - dK/dth
//           = -m d thd (cos th xd + sin th yd) + m d thd (cos th xd + sin th yd) = 0
//   Gravity, V = -m g . p:
//     dV/dx = -m g_x, dV/dy = -m g_y, dV/dth = -m d (-g_x sin th + g_y cos th)
//   bias b(q, qd) = C(q, qd) + dV/dq, so that M qdd + b = Q.
#include <cmath>

#include <Eigen/Core>

namespace snakesim::oracles {

struct RodParams {
  double m, d, J;
};

inline Eigen::Matrix3d singleRodMassMatrix(const RodParams& p, double th) {
  const double s = std::sin(th), c = std::cos(th);
  Eigen::Matrix3d M;
  M << p.m, 0.0, -p.m * p.d * s,
       0.0, p.m, p.m * p.d * c,
       -p.m * p.d * s, p.m * p.d * c, p.J + p.m * p.d * p.d;
  return M;
}

/// Velocity products plus gravity: b such that M qdd + b = Q.
inline Eigen::Vector3d singleRodBias(const RodParams& p, double th, double thd, double g_x, double g_y) {
  const double s = std::sin(th), c = std::cos(th);
  return {-p.m * p.d * c * thd * thd - p.m * g_x,
          -p.m * p.d * s * thd * thd - p.m * g_y,
          -p.m * p.d * (-g_x * s + g_y * c)};
}

}  // namespace snakesim::oracles

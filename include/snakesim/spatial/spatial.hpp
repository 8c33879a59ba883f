#pragma once
/// Planar spatial algebra (Featherstone, "Rigid Body Dynamics Algorithms",
/// ch. 2.16 planar vectors; paper 003 sec. 3 uses the same Pluecker form).
///
/// A planar motion vector is (w, vx, vy): angular rate and the velocity of the
/// point at the frame origin, in the frame's axes. A planar force vector is
/// (n, fx, fy): moment about the frame origin and the force, in the frame's
/// axes. Both are Eigen::Vector3d.
#include <Eigen/Core>
#include <cmath>

namespace snakesim {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Pose of a child frame C in a parent frame P: C's origin at r (in P's axes),
/// C's axes rotated by angle theta from P's. Stores cos/sin to avoid trig in
/// the transforms.
struct Transform2 {
  double c = 1.0, s = 0.0;  // cos(theta), sin(theta)
  Vec2 r = Vec2::Zero();    // p_PoCo_P

  static Transform2 make(double theta, const Vec2& r) {
    Transform2 X;
    X.c = std::cos(theta);
    X.s = std::sin(theta);
    X.r = r;
    return X;
  }
  double angle() const { return std::atan2(s, c); }

  /// Motion vector from P coordinates to C coordinates: C_X_P * m.
  Vec3 applyMotion(const Vec3& m_P) const {
    // velocity of the point at C's origin, in P's axes: v + w x r
    const double vx = m_P[1] - m_P[0] * r.y();
    const double vy = m_P[2] + m_P[0] * r.x();
    // rotate into C's axes: R^T v
    return {m_P[0], c * vx + s * vy, -s * vx + c * vy};
  }
  /// Force vector from C coordinates to P coordinates: P_X*_C f = (C_X_P)^T f.
  Vec3 applyForceTranspose(const Vec3& f_C) const {
    // rotate the force into P's axes: F = R f
    const double fx = c * f_C[1] - s * f_C[2];
    const double fy = s * f_C[1] + c * f_C[2];
    // moment about P's origin: n + r x F
    return {f_C[0] + r.x() * fy - r.y() * fx, fx, fy};
  }
  /// Motion vector from C coordinates back to P coordinates: (C_X_P)^-1 m.
  Vec3 applyMotionInverse(const Vec3& m_C) const {
    const double vx = c * m_C[1] - s * m_C[2];
    const double vy = s * m_C[1] + c * m_C[2];
    return {m_C[0], vx + m_C[0] * r.y(), vy - m_C[0] * r.x()};
  }
  /// The 3x3 matrix C_X_P acting on motion vectors.
  Mat3 matrix() const {
    Mat3 X;
    X << 1.0, 0.0, 0.0,
        -c * r.y() + s * r.x(), c, s,
         s * r.y() + c * r.x(), -s, c;
    return X;
  }
  /// Composition: pose of C in W given this = pose of P in W and X_PC.
  Transform2 compose(const Transform2& X_PC) const {
    Transform2 X;
    X.c = c * X_PC.c - s * X_PC.s;
    X.s = s * X_PC.c + c * X_PC.s;
    X.r = r + Vec2(c * X_PC.r.x() - s * X_PC.r.y(), s * X_PC.r.x() + c * X_PC.r.y());
    return X;
  }
  /// Point in C coordinates to P coordinates.
  Vec2 transformPoint(const Vec2& p_C) const {
    return r + Vec2(c * p_C.x() - s * p_C.y(), s * p_C.x() + c * p_C.y());
  }
  /// Vector in C axes to P axes.
  Vec2 rotate(const Vec2& v_C) const {
    return Vec2(c * v_C.x() - s * v_C.y(), s * v_C.x() + c * v_C.y());
  }
  /// Vector in P axes to C axes.
  Vec2 rotateInverse(const Vec2& v_P) const {
    return Vec2(c * v_P.x() + s * v_P.y(), -s * v_P.x() + c * v_P.y());
  }
};

/// Inertia transform to the parent: I_P = (C_X_P)^T I_C (C_X_P), for a
/// symmetric I_C; written out for the planar X = [1 0 0; p R^T] (about 40
/// flops instead of two 3x3 products).
inline Mat3 transformInertiaToParent(const Transform2& X, const Mat3& I) {
  const double c = X.c, s = X.s;
  // first column of X below the diagonal block: p = R^T (-r_y, r_x)
  const double p = -c * X.r.y() + s * X.r.x();
  const double q = s * X.r.y() + c * X.r.x();
  const double a = I(0, 0), b = I(0, 1), e = I(0, 2), d = I(1, 1), f = I(1, 2), h = I(2, 2);
  // Y = I X (columns)
  const double y00 = a + p * b + q * e, y10 = b + p * d + q * f, y20 = e + p * f + q * h;
  const double y11 = c * d - s * f, y21 = c * f - s * h;
  const double y12 = s * d + c * f, y22 = s * f + c * h;
  const double y01 = c * b - s * e, y02 = s * b + c * e;
  // Z = X^T Y (symmetric)
  Mat3 Z;
  Z(0, 0) = y00 + p * y10 + q * y20;
  Z(0, 1) = Z(1, 0) = y01 + p * y11 + q * y21;
  Z(0, 2) = Z(2, 0) = y02 + p * y12 + q * y22;
  Z(1, 1) = c * y11 - s * y21;
  Z(1, 2) = Z(2, 1) = c * y12 - s * y22;
  Z(2, 2) = s * y12 + c * y22;
  return Z;
}

/// The same transform for an inertia whose first row and column are zero
/// (the articulated inertia past a free revolute joint, Ia S = 0): only its
/// symmetric 2x2 linear block A (a11, a12, a22) is read. About 20 flops.
inline Mat3 transformInertiaToParentLinear(const Transform2& X, double a11, double a12, double a22) {
  const double c = X.c, s = X.s;
  const double p = -c * X.r.y() + s * X.r.x();
  const double q = s * X.r.y() + c * X.r.x();
  // w = A P; Z00 = P^T A P; Z[1:2, 0] = R A P; Z[1:2, 1:2] = R A R^T
  const double w0 = a11 * p + a12 * q, w1 = a12 * p + a22 * q;
  const double b00 = c * a11 - s * a12, b01 = c * a12 - s * a22;
  const double b10 = s * a11 + c * a12, b11 = s * a12 + c * a22;
  Mat3 Z;
  Z(0, 0) = p * w0 + q * w1;
  Z(1, 0) = Z(0, 1) = c * w0 - s * w1;
  Z(2, 0) = Z(0, 2) = s * w0 + c * w1;
  Z(1, 1) = b00 * c - b01 * s;
  Z(1, 2) = Z(2, 1) = b00 * s + b01 * c;
  Z(2, 2) = b10 * s + b11 * c;
  return Z;
}

/// Motion cross product m1 x m2 (Featherstone crm, planar).
inline Vec3 crossMotion(const Vec3& m1, const Vec3& m2) {
  return {0.0, m1[2] * m2[0] - m1[0] * m2[2], -m1[1] * m2[0] + m1[0] * m2[1]};
}
/// Force cross product m x* f = -crm(m)^T f (Featherstone crf, planar).
inline Vec3 crossForce(const Vec3& m, const Vec3& f) {
  return {-m[2] * f[1] + m[1] * f[2], -m[0] * f[2], m[0] * f[1]};
}

/// Spatial inertia at a body frame's origin for mass m, centre of mass c
/// (body axes) and rotational inertia I_c about the centre of mass
/// (Featherstone eq 2.62, planar form).
inline Mat3 spatialInertia(double m, const Vec2& c, double I_c) {
  Mat3 I;
  I << I_c + m * c.squaredNorm(), -m * c.y(), m * c.x(),
      -m * c.y(), m, 0.0,
       m * c.x(), 0.0, m;
  return I;
}

/// Shift a general planar inertia expressed at point C (axes parallel to the
/// body frame, C at c in body coordinates) to the body frame's origin.
inline Mat3 shiftInertiaToOrigin(const Mat3& I_C, const Vec2& c) {
  // motion transform from body origin O to C (same axes): C_X_O
  const Transform2 X = Transform2::make(0.0, c);
  return transformInertiaToParent(X, I_C);
}

/// Wrench at the body origin of a force F applied at point p (both in body
/// coordinates): (p x F, F).
inline Vec3 wrenchAtOrigin(const Vec2& p, const Vec2& F, double moment = 0.0) {
  return {moment + p.x() * F.y() - p.y() * F.x(), F.x(), F.y()};
}

}  // namespace snakesim

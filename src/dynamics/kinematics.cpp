#include "snakesim/dynamics/kinematics.hpp"

#include <cmath>

namespace snakesim {

void forwardKinematics(const Model& model, Data& data) {
  SNAKESIM_DEBUG_CHECK(model, data);
  for (int i = 0; i < model.nbody; ++i) {
    const int p = model.parent[i];
    const Transform2& T = model.X_tree[i];
    const double q = data.q[i];
    // pose X_i = X_J(q_i) X_tree and joint twist vJ = S_i qdot_i, per joint
    // type with constant indices (vJ stays in registers); the hot-path form
    // of jointTransform() and jointAxis() in kinematics.hpp
    Transform2 X;
    Vec3 vJ(0.0, 0.0, 0.0);
    switch (model.joint_type[i]) {
      case JointType::kSlideX:
        X = {T.c, T.s, T.r + Vec2(T.c * q, T.s * q)};
        vJ[1] = data.v[i];
        break;
      case JointType::kSlideY:
        X = {T.c, T.s, T.r + Vec2(-T.s * q, T.c * q)};
        vJ[2] = data.v[i];
        break;
      case JointType::kRevolute: {
        const double g = model.gear[i];
        const double c = std::cos(g * q), s = std::sin(g * q);
        X = {T.c * c - T.s * s, T.s * c + T.c * s, T.r};
        vJ[0] = g * data.v[i];
        break;
      }
    }
    data.X_parent[i] = X;
    Vec3 V;
    if (p < 0) {
      data.X_world[i] = X;
      V = vJ;
    } else {
      // X_world_i = X_world_p X_i
      const Transform2& W = data.X_world[p];
      Transform2& Xw = data.X_world[i];
      Xw.c = W.c * X.c - W.s * X.s;
      Xw.s = W.s * X.c + W.c * X.s;
      Xw.r = Vec2(W.r.x() + W.c * X.r.x() - W.s * X.r.y(), W.r.y() + W.s * X.r.x() + W.c * X.r.y());
      // v_i = iX_p v_p + vJ: velocity of i's origin (v + w x r), rotated into i
      const Vec3& vp = data.V[p];
      const double vx = vp[1] - vp[0] * X.r.y();
      const double vy = vp[2] + vp[0] * X.r.x();
      V = Vec3(vp[0] + vJ[0], X.c * vx + X.s * vy + vJ[1], -X.s * vx + X.c * vy + vJ[2]);
    }
    data.V[i] = V;
    // velocity-product acceleration c_i = v_i x vJ (S_i constant in body frame)
    data.c[i] = crossMotion(V, vJ);
  }
}

Vec2 comVelocityBody(const Model& model, const Data& data, int i) {
  const Vec3& V = data.V[i];
  const Vec2& c = model.com[i];
  // v_c = v_o + w x c
  return Vec2(V[1] - V[0] * c.y(), V[2] + V[0] * c.x());
}

Vec2 comPositionWorld(const Model& model, const Data& data, int i) {
  return data.X_world[i].transformPoint(model.com[i]);
}

Vec2 centerOfMass(const Model& model, const Data& data) {
  Vec2 sum = Vec2::Zero();
  double mass = 0.0;
  for (int i = 0; i < model.nbody; ++i) {
    sum += model.mass[i] * comPositionWorld(model, data, i);
    mass += model.mass[i];
  }
  return sum / mass;
}

Vec2 centerOfMassVelocity(const Model& model, const Data& data) {
  Vec2 sum = Vec2::Zero();
  double mass = 0.0;
  for (int i = 0; i < model.nbody; ++i) {
    sum += model.mass[i] * data.X_world[i].rotate(comVelocityBody(model, data, i));
    mass += model.mass[i];
  }
  return sum / mass;
}

double kineticEnergy(const Model& model, const Data& data) {
  double T = 0.0;
  for (int i = 0; i < model.nbody; ++i)
    T += 0.5 * data.V[i].dot((model.inertia[i] + model.inertia_added[i]) * data.V[i]);
  return T;
}

double potentialEnergy(const Model& model, const Data& data) {
  double U = 0.0;
  for (int i = 0; i < model.nbody; ++i) U -= model.mass[i] * model.gravity.dot(comPositionWorld(model, data, i));
  return U;
}

Vec3 momentumWorld(const Model& model, const Data& data) {
  Vec3 h = Vec3::Zero();
  // body momentum I v is a force-like vector: map it to world coordinates
  for (int i = 0; i < model.nbody; ++i) h += data.X_world[i].applyForceTranspose(model.inertia[i] * data.V[i]);
  return h;
}

}  // namespace snakesim

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

void forwardKinematics(const Model& model, Data& data) {
  for (int i = 0; i < model.nbody; ++i) {
    const int p = model.parent[i];
    // pose: X_i = X_J(q_i) X_tree
    data.X_parent[i] = jointTransform(model, i, data.q[i]);
    data.X_world[i] = p < 0 ? data.X_parent[i] : data.X_world[p].compose(data.X_parent[i]);
    // twist: v_i = iX_p v_p + S_i qdot_i
    const JointAxis ax = jointAxis(model, i);
    Vec3 vJ = Vec3::Zero();
    vJ[ax.axis] = ax.scale * data.v[i];
    const Vec3 v_parent = p < 0 ? Vec3::Zero() : data.V[p];
    data.V[i] = data.X_parent[i].applyMotion(v_parent) + vJ;
    // velocity-product acceleration c_i = v_i x vJ (S_i constant in body frame)
    data.c[i] = crossMotion(data.V[i], vJ);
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

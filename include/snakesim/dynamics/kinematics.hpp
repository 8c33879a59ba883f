#pragma once
/// Position and velocity stages of the planar tree.
#include "snakesim/model/data.hpp"

namespace snakesim {

/// Motion subspace of a 1-dof planar joint: S = scale * e_axis in body
/// coordinates (axis 0: rotation, 1: slide along x, 2: slide along y).
struct JointAxis {
  int axis;
  double scale;
};

/// The joint axis of body i (revolute: (gear, 0, 0); slides: e_x, e_y).
inline JointAxis jointAxis(const Model& model, int i) {
  switch (model.joint_type[i]) {
    case JointType::kSlideX: return {1, 1.0};
    case JointType::kSlideY: return {2, 1.0};
    case JointType::kRevolute: break;
  }
  return {0, model.gear[i]};
}

/// Motion subspace S_i of body i's joint, body coordinates (3).
inline Vec3 motionSubspace(const Model& model, int i) {
  const JointAxis a = jointAxis(model, i);
  Vec3 S = Vec3::Zero();
  S[a.axis] = a.scale;
  return S;
}

/// Joint transform of body i at coordinate q (pose of body i in its parent):
/// X_J(q) applied after the tree transform X_tree.
inline Transform2 jointTransform(const Model& model, int i, double q) {
  const Transform2& T = model.X_tree[i];
  switch (model.joint_type[i]) {
    case JointType::kSlideX: return {T.c, T.s, T.r + Vec2(T.c * q, T.s * q)};
    case JointType::kSlideY: return {T.c, T.s, T.r + Vec2(-T.s * q, T.c * q)};
    case JointType::kRevolute: break;
  }
  // rotation about the joint at T.r
  const double th = model.gear[i] * q;
  const double c = std::cos(th), s = std::sin(th);
  return {T.c * c - T.s * s, T.s * c + T.c * s, T.r};
}

/// Position and velocity stage: writes data.X_parent, data.X_world, data.V
/// and data.c (velocity-product accelerations v_i x S_i qdot_i) from data.q,
/// data.v. O(nbody).
void forwardKinematics(const Model& model, Data& data);

/// Velocity of the CoM of body i, in body i's axes (m/s); needs forwardKinematics.
Vec2 comVelocityBody(const Model& model, const Data& data, int i);

/// World position of the CoM of body i (m); needs forwardKinematics.
Vec2 comPositionWorld(const Model& model, const Data& data, int i);

/// Centre of mass of the whole robot in world coordinates, and its velocity.
Vec2 centerOfMass(const Model& model, const Data& data);
Vec2 centerOfMassVelocity(const Model& model, const Data& data);

/// Kinetic energy of rigid bodies plus added inertia (J).
double kineticEnergy(const Model& model, const Data& data);
/// Potential energy of in-plane gravity (J); zero for a horizontal plane.
double potentialEnergy(const Model& model, const Data& data);
/// Linear momentum (world axes) and angular momentum about the world origin
/// of the rigid bodies (no added inertia).
Vec3 momentumWorld(const Model& model, const Data& data);

}  // namespace snakesim

#pragma once
/// Position and velocity stages of the planar tree.
#include "snakesim/model/data.hpp"

namespace snakesim {

/// Joint transform of body i at coordinate q (pose of body i in its parent).
Transform2 jointTransform(const Model& model, int i, double q);

/// Motion subspace S_i of body i's joint, body coordinates (3).
Vec3 motionSubspace(const Model& model, int i);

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

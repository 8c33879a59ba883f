#pragma once
/// Composite-rigid-body algorithm (Featherstone RBDA Table 6.2).
#include "snakesim/model/data.hpp"

namespace snakesim {

/// Joint-space mass matrix, rigid plus added inertia. Needs
/// forwardKinematics (positions). Writes data.M (nv, nv), both triangles.
void crba(const Model& model, Data& data);

}  // namespace snakesim

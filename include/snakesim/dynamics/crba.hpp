#pragma once
/// Composite-rigid-body algorithm (Featherstone RBDA Table 6.2).
#include "snakesim/model/data.hpp"

namespace snakesim {

/// Joint-space mass matrix, rigid plus added inertia. Needs
/// forwardKinematics (positions). Writes data.M (nv, nv), both triangles,
/// sizing it on the first call (the only O(nv^2) allocation in Data).
void crba(const Model& model, Data& data);

}  // namespace snakesim

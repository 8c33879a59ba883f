#pragma once
/// Articulated-body algorithm, O(nbody) (Featherstone RBDA Table 7.1;
/// paper 003 eqs 26-33).
///
/// Generalised forces: tau = qfrc_actuator + qfrc_passive; external body
/// wrenches data.f_ext. Inertia: model.inertia + model.inertia_added. The
/// gyroscopic bias v x* I v uses the rigid inertia only: the velocity
/// product of added inertia is part of the fluid force law (paper 001 eq 6
/// has its own form of it).
#include "snakesim/model/data.hpp"

namespace snakesim {

/// Forward dynamics. Needs forwardKinematics. Writes data.qacc (nv).
void aba(const Model& model, Data& data);

/// Hybrid dynamics: dofs with data.prescribed[i] != 0 take acceleration
/// qacc_in[i] and their generalised force is computed; the other dofs get
/// their acceleration from the applied forces. Writes data.qacc and, for
/// prescribed dofs, tau_out[i] = the generalised force the joint must supply
/// in addition to qfrc_actuator + qfrc_passive (N m). O(nbody). This is
/// paper 004 eq 11 (shape to motion) and the collocated partial feedback
/// linearisation of paper 001 eq 20.
void abaHybrid(const Model& model, Data& data, const Eigen::VectorXd& qacc_in,
               Eigen::VectorXd& tau_out);

}  // namespace snakesim

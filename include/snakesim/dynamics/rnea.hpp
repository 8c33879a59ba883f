#pragma once
/// Recursive Newton-Euler inverse dynamics (Featherstone RBDA Table 5.1).
#include "snakesim/model/data.hpp"

namespace snakesim {

/// tau = M(q) qacc + b(q, v) - J^T f_ext, with gravity; data.f_ext is applied,
/// qfrc_* are not. Needs forwardKinematics. Writes tau (nv).
void rnea(const Model& model, Data& data, const Eigen::VectorXd& qacc, Eigen::VectorXd& tau);

}  // namespace snakesim

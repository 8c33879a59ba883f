#pragma once
/// Pedal wave gait (paper 000 eq 1, per-joint form eq 34): a travelling
/// vertical wave of the relative joint angles,
///   alpha_j^d(t) = A_p sin(omega t + eta_j (j - 1)),  j = 1..N-1.
/// Paper 000 measures alpha_j = theta_j - theta_{j+1}; snakesim's joint angle
/// is phi_j = theta_{j+1} - theta_j = -alpha_j, so the reference written to
/// JointReference is phi_j* = -alpha_j^d (and its derivatives).
#include <optional>
#include <vector>

#include "snakesim/model/data.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

struct PedalWaveGait {
  static constexpr const char* kTag = "pedal_wave";
  double A_p = 0.7853981633974483;    ///< amplitude (rad), paper 000: pi/4
  double omega = 3.141592653589793;   ///< temporal frequency (rad/s), paper 000: pi
  double eta = -1.3823007675795091;   ///< spatial frequency (rad), paper 000: -2.2 pi / 5
  /// Optional per-joint eta_j (size N-1); empty = eta for every joint.
  std::vector<double> eta_joint;
  /// Starting phase psi (rad): alpha_j = A_p sin(omega t + eta_j (j - 1) + psi).
  /// Paper 000 gives none (0); the ledger varies it to spread the k_c sweep.
  double phase = 0.0;
  double etaOf(int j) const { return eta_joint.empty() ? eta : eta_joint[j]; }
};

/// paper 000 eq 1 / eq 34 with the gait's own (constant) eta_j: writes
/// ref.phi, phi_dot, phi_ddot (njoint = n - 1) and zeroes ref.tau.
void pedalWaveReference(const PedalWaveGait& g, int n, double t, JointReference& ref);

/// paper 000 eq 34 with time-varying spatial frequencies Pi = (eta_1..eta_{N-1})
/// (pointers to njoint values each: Pi, Pi', Pi''). The rates include the
/// chain-rule terms of eta_j(t): d/dt[omega t + eta_j (j-1)] = omega + eta_j' (j-1).
void pedalWaveReference(const PedalWaveGait& g, int njoint, double t, const double* eta, const double* eta_dot,
                        const double* eta_ddot, JointReference& ref);

/// 2 pi / omega (s).
std::optional<double> gaitPeriod(const PedalWaveGait& g);

/// Scenario keys of the pedal wave gait.
void describe(Archive& a, PedalWaveGait& g);

}  // namespace snakesim

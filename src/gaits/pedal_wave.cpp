#include "snakesim/gaits/pedal_wave.hpp"

#include <cmath>
#include <numbers>

namespace snakesim {

namespace {

// paper 000 eq 34 for joint j (0-based; the paper's j - 1 = j here), phi = -alpha.
void joint(const PedalWaveGait& g, int j, double t, double eta, double eta_dot, double eta_ddot, JointReference& ref) {
  const double jm1 = static_cast<double>(j);
  // alpha_j^d = A_p sin(omega t + eta_j (j - 1)) and its rates, eta_j = eta_j(t)
  const double arg = g.omega * t + eta * jm1;
  const double arg_dot = g.omega + eta_dot * jm1;
  const double arg_ddot = eta_ddot * jm1;
  const double s = std::sin(arg), c = std::cos(arg);
  const double alpha = g.A_p * s;
  const double alpha_dot = g.A_p * c * arg_dot;
  const double alpha_ddot = g.A_p * (c * arg_ddot - s * arg_dot * arg_dot);
  // snakesim's phi_j = -alpha_j of the paper
  ref.phi[j] = -alpha;
  ref.phi_dot[j] = -alpha_dot;
  ref.phi_ddot[j] = -alpha_ddot;
  ref.tau[j] = 0.0;
}

}  // namespace

void pedalWaveReference(const PedalWaveGait& g, int njoint, double t, const double* eta, const double* eta_dot,
                        const double* eta_ddot, JointReference& ref) {
  for (int j = 0; j < njoint; ++j) joint(g, j, t, eta[j], eta_dot[j], eta_ddot[j], ref);
}

void pedalWaveReference(const PedalWaveGait& g, int n, double t, JointReference& ref) {
  // paper 000 eq 1: every eta_j constant (the same arithmetic as eq 34 with Pi' = 0)
  for (int j = 0; j < n - 1; ++j) joint(g, j, t, g.etaOf(j), 0.0, 0.0, ref);
}

std::optional<double> gaitPeriod(const PedalWaveGait& g) {
  if (g.omega == 0.0) return std::nullopt;
  return 2.0 * std::numbers::pi / std::abs(g.omega);
}

}  // namespace snakesim

#include <cmath>
#include <numbers>

#include "snakesim/gaits/gait.hpp"

namespace snakesim {

void sinusoidReference(const SinusoidGait& g, int n, double t, JointReference& ref) {
  for (int j = 0; j < n - 1; ++j) {
    const int i = j + 1;  // paper joint index
    // paper 001 eq 22: g(i,n) = 1 (lateral undulation) or (n - i)/(n + 1) (eel-like)
    const double scale =
        g.scaling == SinusoidGait::Scaling::kEelLike ? static_cast<double>(n - i) / (n + 1) : 1.0;
    const double A = g.alpha * scale;
    const double psi = g.omega * t + (i - 1) * g.delta;
    // paper 001 eq 22: phi_i* = alpha g(i,n) sin(omega t + (i-1) delta) + phi_0
    ref.phi[j] = A * std::sin(psi) + g.phi0;
    ref.phi_dot[j] = A * g.omega * std::cos(psi);
    ref.phi_ddot[j] = -A * g.omega * g.omega * std::sin(psi);
    ref.tau[j] = 0.0;
  }
}

std::optional<double> gaitPeriod(const SinusoidGait& g) {
  if (!(g.omega > 0.0)) return std::nullopt;
  return 2.0 * std::numbers::pi / g.omega;
}

}  // namespace snakesim

#include <cmath>
#include <numbers>

#include "snakesim/gaits/gait.hpp"

namespace snakesim {

void torqueWaveReference(const TorqueWaveGait& g, int n, double t, JointReference& ref) {
  using std::numbers::pi;
  for (int j = 0; j < n - 1; ++j) {
    const int i = j + 1;  // paper joint index
    // paper 004 eq 14: tau_i = tau_max sin(2 pi i / n - omega t)
    ref.tau[j] = g.tau_max * std::sin(2.0 * pi * i / n - g.omega * t);
    ref.phi[j] = ref.phi_dot[j] = ref.phi_ddot[j] = 0.0;
  }
}

std::optional<double> gaitPeriod(const TorqueWaveGait& g) {
  if (!(g.omega > 0.0)) return std::nullopt;
  return 2.0 * std::numbers::pi / g.omega;
}

}  // namespace snakesim

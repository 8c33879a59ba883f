#include <cmath>
#include <numbers>

#include "snakesim/gaits/gait.hpp"
#include "builtin.hpp"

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


void describe(Archive& a, TorqueWaveGait& g) {
  a.number("tau_max", g.tau_max, Bound::kAny, {"N m", "amplitude: tau_i = tau_max sin(2 pi i / n - omega t)", "paper 004 eq 14"});
  a.number("omega", g.omega, Bound::kAny, {"rad/s", "frequency (lost in paper 004's text; see experiments/)", "paper 004 eq 14"});
}

namespace {

class TorqueWave final : public Gait {
 public:
  TorqueWave(const TorqueWaveGait& g, const Model& m) : g_(g), n_(m.nlink) {}
  std::string type() const override { return TorqueWaveGait::kTag; }
  GaitOutput output() const override { return GaitOutput::kTorques; }
  void reference(double t, JointReference& ref) const override { torqueWaveReference(g_, n_, t, ref); }
  std::optional<double> period() const override { return gaitPeriod(g_); }

 private:
  TorqueWaveGait g_;
  int n_;
};

}  // namespace

GaitEntry torqueWaveGaitEntry() {
  return makeGaitEntry<TorqueWaveGait, TorqueWave>("travelling open-loop torque wave (paper 004 eq 14)",
                                                   GaitOutput::kTorques);
}

}  // namespace snakesim

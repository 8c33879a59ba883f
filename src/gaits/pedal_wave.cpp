#include "snakesim/gaits/pedal_wave.hpp"

#include <stdexcept>

#include "builtin.hpp"

#include <cmath>
#include <numbers>

namespace snakesim {

namespace {

// paper 000 eq 34 for joint j (0-based; the paper's j - 1 = j here), phi = -alpha.
void joint(const PedalWaveGait& g, int j, double t, double eta, double eta_dot, double eta_ddot, JointReference& ref) {
  const double jm1 = static_cast<double>(j);
  // paper 000 eq 34: alpha_j^d = A_p sin(omega t + eta_j (j - 1) + psi) and its rates, eta_j = eta_j(t)
  const double arg0 = g.omega * t + eta * jm1;
  // the starting phase psi, added only where it is set (psi = 0 leaves the arithmetic as it was)
  const double arg = g.phase == 0.0 ? arg0 : arg0 + g.phase;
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


void describe(Archive& a, PedalWaveGait& g) {
  a.number("A_p", g.A_p, Bound::kAny, {"rad", "amplitude A_p (paper 000: pi/4)", "paper 000 eq 1"});
  a.number("omega", g.omega, Bound::kAny, {"rad/s", "temporal frequency omega (paper 000: pi)", "paper 000 eq 1"});
  std::vector<double> eta = g.eta_joint.empty() ? std::vector<double>{g.eta} : g.eta_joint;
  a.perItem("eta", eta, a.links() - 1, "joint", "", Bound::kAny,
            {"rad", "spatial frequency eta, or eta_j per joint (paper 000: -2.2 pi / 5)", "paper 000 eqs 1, 34"});
  a.number("phase", g.phase, Bound::kAny,
           {"rad", "starting phase psi added to every joint's argument (paper 000: none, 0)", "paper 000 eqs 1, 34"});
  if (eta.size() == 1) {
    g.eta = eta[0];
    g.eta_joint.clear();
  } else {
    g.eta_joint = eta;
  }
}

namespace {

class PedalWave final : public Gait {
 public:
  PedalWave(const PedalWaveGait& g, const Model& m) : g_(g), n_(m.nlink) {
    if (!g_.eta_joint.empty() && static_cast<int>(g_.eta_joint.size()) != m.njoint())
      throw std::invalid_argument("pedal_wave gait: eta needs 1 or N-1 values");
  }
  std::string type() const override { return PedalWaveGait::kTag; }
  GaitOutput output() const override { return GaitOutput::kAngles; }
  void reference(double t, JointReference& ref) const override { pedalWaveReference(g_, n_, t, ref); }
  std::optional<double> period() const override { return gaitPeriod(g_); }

 private:
  PedalWaveGait g_;
  int n_;
};

}  // namespace

GaitEntry pedalWaveGaitEntry() {
  return makeGaitEntry<PedalWaveGait, PedalWave>("vertical pedal wave (paper 000 eqs 1, 34)", GaitOutput::kAngles);
}

}  // namespace snakesim

#include <cmath>
#include <numbers>

#include "snakesim/gaits/gait.hpp"
#include "builtin.hpp"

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


void describe(Archive& a, SinusoidGait& g) {
  a.number("alpha", g.alpha, Bound::kAny, {"rad", "amplitude alpha", "paper 001 eq 22"});
  a.number("omega", g.omega, Bound::kAny, {"rad/s", "temporal frequency omega", "paper 001 eq 22"});
  a.number("delta", g.delta, Bound::kAny, {"rad", "phase shift delta between neighbouring joints", "paper 001 eq 22"});
  a.number("phi0", g.phi0, Bound::kAny, {"rad", "joint offset phi_0 (turning)", "paper 001 eq 22"});
  enumeration(a, "pattern", g.scaling,
              {{"lateral_undulation", SinusoidGait::Scaling::kLateralUndulation},
               {"eel_like", SinusoidGait::Scaling::kEelLike}},
              {"", "amplitude scaling g(i, n): 1 (lateral undulation) or (n - i)/(n + 1) (eel-like)", "paper 001 eq 22"});
}

namespace {

class Sinusoid final : public Gait {
 public:
  Sinusoid(const SinusoidGait& g, const Model& m) : g_(g), n_(m.nlink) {}
  std::string type() const override { return SinusoidGait::kTag; }
  GaitOutput output() const override { return GaitOutput::kAngles; }
  void reference(double t, JointReference& ref) const override { sinusoidReference(g_, n_, t, ref); }
  std::optional<double> period() const override { return gaitPeriod(g_); }

 private:
  SinusoidGait g_;
  int n_;
};

}  // namespace

GaitEntry sinusoidGaitEntry() {
  return makeGaitEntry<SinusoidGait, Sinusoid>(
      "general sinusoid: lateral undulation or eel-like (paper 001 eq 22)", GaitOutput::kAngles);
}

}  // namespace snakesim

#include <cmath>
#include <numbers>

#include "snakesim/gaits/gait.hpp"
#include "builtin.hpp"

namespace snakesim {

CurveMotion serpenoidCurveMotion(const SerpenoidGait& g, double t) {
  if (!(g.accel > 0.0)) return {g.speed * t, g.speed, 0.0};
  // paper 004 sec. 4, simulation one: s'' = a on [0, T/10), 0 on [T/10, 9T/10), -a on [9T/10, T)
  const double T = g.profile_T, a = g.accel;
  const double t1 = 0.1 * T, t2 = 0.9 * T;
  const double v1 = a * t1, s1 = 0.5 * a * t1 * t1;
  if (t < t1) return {0.5 * a * t * t, a * t, a};
  if (t < t2) return {s1 + v1 * (t - t1), v1, 0.0};
  const double s2 = s1 + v1 * (t2 - t1);
  const double tau = std::min(t, T) - t2;
  const double s = s2 + v1 * tau - 0.5 * a * tau * tau;
  if (t >= T) return {s, 0.0, 0.0};
  return {s, v1 - a * tau, -a};
}

void serpenoidReference(const SerpenoidGait& g, int n, double L, double t, JointReference& ref) {
  using std::numbers::pi;
  const CurveMotion cm = serpenoidCurveMotion(g, t);
  // paper 002 eq 3 (the extraction prints sin(K_n pi / L); integrating the
  // curvature of eq 1 over one link of length L/n gives sin(K_n pi / n)):
  // phi_i = -2 alpha sin(K_n pi / n) sin(2 K_n pi s / L + 2 K_n pi i / n - K_n pi / n)
  const double A = -2.0 * g.alpha * std::sin(g.K_n * pi / n);
  const double k = 2.0 * g.K_n * pi / L;
  // paper 004 eq 8: phi_i = -2 alpha sin(K_n pi / n) sin(2 K_n pi s / L + 2 K_n pi i / n), no -K_n pi / n
  const double shift = g.phase_reference == SerpenoidGait::PhaseReference::kPaper004 ? 0.0 : g.K_n * pi / n;
  for (int j = 0; j < n - 1; ++j) {
    const int i = j + 1;  // paper joint index
    const double psi = k * cm.s + 2.0 * g.K_n * pi * i / n - shift;
    const double sp = std::sin(psi), cp = std::cos(psi);
    ref.phi[j] = A * sp;
    // paper 002 eq 4 (derived: the extraction shows sin for cos)
    ref.phi_dot[j] = A * k * cp * cm.s_dot;
    // paper 002 eq 5 (derived): A k cos(psi) s'' - A k^2 sin(psi) s'^2
    ref.phi_ddot[j] = A * k * cp * cm.s_ddot - A * k * k * sp * cm.s_dot * cm.s_dot;
    ref.tau[j] = 0.0;
  }
}

std::optional<double> gaitPeriod(const SerpenoidGait& g, double L) {
  // the curve repeats when s advances by L / K_n
  if (g.accel > 0.0 || !(g.speed > 0.0) || !(g.K_n > 0.0)) return std::nullopt;
  return L / (g.K_n * g.speed);
}


void describe(Archive& a, SerpenoidGait& g) {
  a.number("alpha", g.alpha, Bound::kAny, {"rad", "initial winding angle alpha", "paper 002 eqs 1-3, paper 004 eqs 7-8"});
  a.number("K_n", g.K_n, Bound::kPositive, {"", "number of undulations (S-shapes) along the body", "paper 002 eq 1"});
  a.number("body_length", g.body_length, Bound::kNonNegative,
           {"m", "L of the curve; 0 = the sum of the link lengths", "paper 002 eq 1"});
  a.number("speed", g.speed, Bound::kAny, {"m/s", "s', speed of travel along the curve, when accel = 0", "paper 002 eq 3"});
  a.number("accel", g.accel, Bound::kNonNegative,
           {"m/s^2", "a of paper 004's trapezoidal profile (s'' = a for t < T/10, 0 until 9T/10, -a until T); 0 = constant speed",
            "paper 004 sec. 4"});
  a.number("profile_T", g.profile_T, Bound::kPositive, {"s", "T of paper 004's profile", "paper 004 sec. 4"});
  std::string phase = g.phase_reference == SerpenoidGait::PhaseReference::kPaper004 ? "paper004" : "paper002";
  a.choice("phase_reference", phase, {"paper002", "paper004"},
           {"", "joint phase: paper002 integrates the curvature over link i (2 K_n pi i/n - K_n pi/n), paper004 "
                "mid-link to mid-link (2 K_n pi i/n)",
            "paper 002 eq 3, paper 004 eq 8"});
  g.phase_reference = phase == "paper004" ? SerpenoidGait::PhaseReference::kPaper004
                                          : SerpenoidGait::PhaseReference::kPaper002;
}

namespace {

// paper 002 eqs 3-5 for a chain of n links of total (or given) length L.
class Serpenoid final : public Gait {
 public:
  Serpenoid(const SerpenoidGait& g, const Model& m)
      : g_(g), n_(m.nlink), L_(g.body_length > 0.0 ? g.body_length : m.totalLength()) {}
  std::string type() const override { return SerpenoidGait::kTag; }
  GaitOutput output() const override { return GaitOutput::kAngles; }
  void reference(double t, JointReference& ref) const override { serpenoidReference(g_, n_, L_, t, ref); }
  std::optional<double> period() const override { return gaitPeriod(g_, L_); }

 private:
  SerpenoidGait g_;
  int n_;
  double L_;
};

}  // namespace

GaitEntry serpenoidGaitEntry() {
  return makeGaitEntry<SerpenoidGait, Serpenoid>("serpenoid curve (paper 002 eqs 1-5, paper 004 eqs 7-8)",
                                                 GaitOutput::kAngles);
}

}  // namespace snakesim

#include "snakesim/actuators/pneumatic_muscle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "snakesim/environment/joint_limit.hpp"

namespace snakesim {

namespace {

constexpr double kMmPerM = 1e3;
constexpr double kKpaPerPa = 1e-3;

// a = h2 - l sin(alpha), b = w + l cos(alpha): the attachment point of the
// proximal link at (-a, -+b) from the joint, the distal one at (a, -+b)
struct HalfSpan {
  double a, b;
};
HalfSpan halfSpan(const MuscleGeometry& g) {
  return {g.h2 - g.l * std::sin(g.alpha), g.w + g.l * std::cos(g.alpha)};
}

double sideSign(MuscleSide side) { return side == MuscleSide::kLeft ? 1.0 : -1.0; }

bool finite(double x) { return std::isfinite(x); }

}  // namespace

MuscleGeometry geometryFromContraction(double rest_length, double contracted_length, double contracted_angle,
                                       double l, double alpha) {
  if (!(rest_length > 0.0)) throw std::invalid_argument(fmt::format("rest_length: must be > 0 m, got {}", rest_length));
  if (!(contracted_length > 0.0 && contracted_length < rest_length))
    throw std::invalid_argument(fmt::format("contracted_length: must be in (0, rest_length = {}) m, got {}",
                                            rest_length, contracted_length));
  if (!(contracted_angle > 0.0 && contracted_angle < std::numbers::pi / 2))
    throw std::invalid_argument(fmt::format("contracted_angle: must be in (0, pi/2) rad, got {}", contracted_angle));
  if (!(l >= 0.0)) throw std::invalid_argument(fmt::format("l: must be >= 0 m, got {}", l));
  if (!finite(alpha)) throw std::invalid_argument("alpha: must be finite");
  // paper 003 eq 3 at phi = 0: d = 2 a
  const double a = 0.5 * rest_length;
  // paper 003 eq 3 at |phi| = phi_c on the contracting side:
  // 2 (1 - cos) b^2 - 4 a sin b + 2 a^2 (1 + cos) - d_c^2 = 0
  const double cs = std::cos(contracted_angle), sn = std::sin(contracted_angle);
  const double qa = 2.0 * (1.0 - cs), qb = -4.0 * a * sn;
  const double qc = 2.0 * a * a * (1.0 + cs) - contracted_length * contracted_length;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0)
    throw std::invalid_argument(fmt::format(
        "contracted_length: no geometry turns the joint by {} rad for a contraction {} -> {} m (eq 3 has no real root)",
        contracted_angle, rest_length, contracted_length));
  const double b = (-qb - std::sqrt(disc)) / (2.0 * qa);
  MuscleGeometry g;
  g.l = l;
  g.alpha = alpha;
  g.h2 = a + l * std::sin(alpha);
  g.w = b - l * std::cos(alpha);
  if (!(b > 0.0) || !(g.w > 0.0))
    throw std::invalid_argument(fmt::format(
        "l: the attachment arm l cos(alpha) = {} m is not below the lateral offset b = {} m that the contraction needs",
        l * std::cos(alpha), b));
  return g;
}

MuscleLengthCoefficients muscleLengthCoefficients(const MuscleGeometry& g, MuscleSide side) {
  const auto [a, b] = halfSpan(g);
  // paper 003 eq 3 (A, B, C as printed, signs restored; docs/muscle.md)
  MuscleLengthCoefficients k;
  k.A = 2.0 * (a * a - b * b);
  k.B = -sideSign(side) * 4.0 * a * b;
  k.C = 2.0 * (a * a + b * b);
  return k;
}

double muscleLength(const MuscleGeometry& g, MuscleSide side, double phi) {
  const auto k = muscleLengthCoefficients(g, side);
  // paper 003 eq 3: d^2 = A cos(phi) + B sin(phi) + C
  return std::sqrt(std::max(0.0, k.A * std::cos(phi) + k.B * std::sin(phi) + k.C));
}

double muscleLengthSlope(const MuscleGeometry& g, MuscleSide side, double phi) {
  const auto k = muscleLengthCoefficients(g, side);
  // d/dphi of paper 003 eq 3: 2 d d' = B cos(phi) - A sin(phi)
  return (k.B * std::cos(phi) - k.A * std::sin(phi)) / (2.0 * muscleLength(g, side, phi));
}

bool jointAngleFromLength(const MuscleGeometry& g, MuscleSide side, double d, double phi_min, double phi_max,
                          double& phi) {
  const auto k = muscleLengthCoefficients(g, side);
  // paper 003 eq 4: A cos(phi) + B sin(phi) = R cos(phi - psi) = d^2 - C. The
  // printed form, arctan(A/B) +- arctan((C - d^2) / sqrt(A^2 + B^2 - (C - d^2)^2)),
  // lost its signs in the text extraction; these are the same two roots.
  const double R = std::hypot(k.A, k.B);
  if (!(R > 0.0)) return false;
  const double x = (d * d - k.C) / R;
  if (x < -1.0 || x > 1.0) return false;
  const double psi = std::atan2(k.B, k.A);
  const double ac = std::acos(x);
  const auto wrap = [](double t) { return std::remainder(t, 2.0 * std::numbers::pi); };
  const double r1 = wrap(psi + ac), r2 = wrap(psi - ac);
  // a root on a range end may land a rounding error outside it
  constexpr double kSlack = 1e-12;
  const bool in1 = r1 >= phi_min - kSlack && r1 <= phi_max + kSlack;
  const bool in2 = r2 >= phi_min - kSlack && r2 <= phi_max + kSlack;
  if (!in1 && !in2) return false;
  // the feasible root: the one inside the joint range (the closer to 0 if both are)
  phi = (in1 && (!in2 || std::abs(r1) <= std::abs(r2))) ? r1 : r2;
  return true;
}

double jointRateFromLengthRate(const MuscleGeometry& g, MuscleSide side, double phi, double d_dot) {
  const auto k = muscleLengthCoefficients(g, side);
  // paper 003 eq 5: phi' = 2 d d' / (B cos(phi) - A sin(phi))
  return 2.0 * muscleLength(g, side, phi) * d_dot / (k.B * std::cos(phi) - k.A * std::sin(phi));
}

double jointAccelerationFromLength(const MuscleGeometry& g, MuscleSide side, double phi, double d_dot,
                                   double d_ddot) {
  const auto k = muscleLengthCoefficients(g, side);
  const double phi_dot = jointRateFromLengthRate(g, side, phi, d_dot);
  const double d = muscleLength(g, side, phi);
  // paper 003 eq 6 (d'' kept): phi'' = (2 d'^2 + 2 d d'' + (A cos + B sin) phi'^2) / (B cos - A sin)
  return (2.0 * d_dot * d_dot + 2.0 * d * d_ddot + (k.A * std::cos(phi) + k.B * std::sin(phi)) * phi_dot * phi_dot) /
         (k.B * std::cos(phi) - k.A * std::sin(phi));
}

double muscleTorque(const MuscleGeometry& g, MuscleSide side, double phi, double F) {
  const auto k = muscleLengthCoefficients(g, side);
  const double d = muscleLength(g, side, phi);
  // paper 003 eq 38: tau = (A' sin(phi) + B' cos(phi)) F with (signs restored)
  // A' = (h2^2 - w^2 - 2 l w cos(alpha) - l^2 cos(2 alpha) - 2 l h2 sin(alpha)) / d = A / (2 d) and
  // B' = (l^2 sin(2 alpha) + 2 l w sin(alpha) - 2 l h2 cos(alpha) - 2 w h2) / d = -B / (2 d) for the right muscle
  const double A1 = k.A / (2.0 * d), B1 = -k.B / (2.0 * d);
  return (A1 * std::sin(phi) + B1 * std::cos(phi)) * F;
}

std::string validateGeometry(const MuscleGeometry& g, double joint_limit, double rest_length) {
  for (const auto& [key, v] : {std::pair{"h2", g.h2}, {"w", g.w}, {"l", g.l}, {"alpha", g.alpha}})
    if (!finite(v)) return fmt::format("{}: must be finite", key);
  if (!(g.h2 > 0.0)) return fmt::format("h2: must be > 0 m, got {}", g.h2);
  if (!(g.w > 0.0)) return fmt::format("w: must be > 0 m, got {}", g.w);
  if (!(g.l >= 0.0)) return fmt::format("l: must be >= 0 m, got {}", g.l);
  if (!(joint_limit > 0.0 && joint_limit < std::numbers::pi / 2))
    return fmt::format("joint_limit: must be in (0, pi/2) rad, got {}", joint_limit);
  const auto [a, b] = halfSpan(g);
  if (!(a > 0.0))
    return fmt::format("h2: the attachment feature reaches past the joint (h2 - l sin(alpha) = {} m <= 0)", a);
  if (!(b > 0.0)) return fmt::format("w: the attachment lies on the wrong side (w + l cos(alpha) = {} m <= 0)", b);
  // eq 3 must be strictly monotone on the joint range, so eq 4 has one root there:
  // B cos(phi) - A sin(phi) keeps its sign (it is linear in tan(phi), so the ends decide)
  const auto k = muscleLengthCoefficients(g, MuscleSide::kRight);
  for (double phi : {-joint_limit, joint_limit})
    if (!(k.B * std::cos(phi) - k.A * std::sin(phi) > 0.0))
      return fmt::format(
          "joint_limit: muscle length (paper 003 eq 3) is not monotone up to +-{} rad with this geometry, so eq 4 "
          "has no unique root in the joint range",
          joint_limit);
  if (rest_length > 0.0) {
    const double d_lo = muscleLength(g, MuscleSide::kRight, -joint_limit);
    const double d_hi = muscleLength(g, MuscleSide::kRight, joint_limit);
    if (rest_length < d_lo || rest_length > d_hi)
      return fmt::format("rest_length: {} m is not reached in the joint range (muscle length {} to {} m)", rest_length,
                         d_lo, d_hi);
  }
  return "";
}

std::string validateForceModel(const MuscleForceModel& m) {
  for (const auto& [key, v] : {std::pair{"a", m.a}, {"b", m.b}, {"c", m.c}, {"d", m.d}})
    if (!finite(v)) return fmt::format("{}: must be finite", key);
  if (!(m.pressure_min > 0.0)) return fmt::format("pressure_min: must be > 0 Pa, got {}", m.pressure_min);
  if (!(m.pressure_max > m.pressure_min))
    return fmt::format("pressure_max: must be > pressure_min = {} Pa, got {}", m.pressure_min, m.pressure_max);
  if (!(m.length_max > 0.0)) return fmt::format("length_max: must be > 0 m, got {}", m.length_max);
  // paper 003 eq 37's denominator a - c ln P is monotone in ln P: check both ends
  for (const auto& [key, P] : {std::pair{"pressure_min", m.pressure_min}, {"pressure_max", m.pressure_max}}) {
    const double den = m.a - m.c * std::log(P * kKpaPerPa);
    if (!(den > 0.0)) {
      const std::string where =
          m.c != 0.0 ? fmt::format(" (it vanishes at P = exp(a / c) = {:.4g} kPa)", std::exp(m.a / m.c)) : "";
      return fmt::format(
          "{}: {} Pa is outside the range of the force model: a - c ln(P / kPa) = {:.4g} <= 0 there, so paper 003 "
          "eq 37 diverges or its force falls as the muscle stretches{}",
          key, P, den, where);
    }
  }
  return "";
}

double muscleForceUnclamped(const MuscleForceModel& m, double L, double P) {
  const double lnL = std::log(L * kMmPerM), lnP = std::log(P * kKpaPerPa);
  // paper 003 eq 37: F = (ln L - b + d ln P) / (a - c ln P)
  return (lnL - m.b + m.d * lnP) / (m.a - m.c * lnP);
}

double muscleForce(const MuscleForceModel& m, double L, double P) {
  // below the valid range the muscle is deflated; above it, held at the limit
  if (!(P >= m.pressure_min)) return 0.0;
  const double Pc = std::min(P, m.pressure_max);
  const double Lc = std::min(L, m.length_max);
  // a muscle only pulls
  return std::max(0.0, muscleForceUnclamped(m, Lc, Pc));
}

double muscleLengthAtForce(const MuscleForceModel& m, double F, double P) {
  // paper 003 eqs 34-36: ln L = a F + b - (c F + d) ln P
  return std::exp(m.a * F + m.b - (m.c * F + m.d) * std::log(P * kKpaPerPa)) / kMmPerM;
}

double pressureForForce(const MuscleForceModel& m, double L, double F) {
  // paper 003 eqs 34-36 solved for ln P
  return std::exp((m.a * F + m.b - std::log(L * kMmPerM)) / (m.c * F + m.d)) / kKpaPerPa;
}

std::string validatePneumaticMuscleParams(const PneumaticMuscleParams& p, int njoint) {
  if (njoint < 1) return fmt::format("links: a muscle-driven snake needs >= 2 links, got {} joints", njoint);
  if (auto e = validateGeometry(p.geometry, p.joint_limit, p.rest_length); !e.empty()) return e;
  if (auto e = validateForceModel(p.force); !e.empty()) return e;
  if (!(p.supply_pressure >= p.force.pressure_min && p.supply_pressure <= p.force.pressure_max))
    return fmt::format("supply_pressure: {} Pa is outside the force model's range [{}, {}] Pa", p.supply_pressure,
                       p.force.pressure_min, p.force.pressure_max);
  if (!(p.time_constant > 0.0)) return fmt::format("time_constant: must be > 0 s, got {}", p.time_constant);
  if (!(p.stop_stiffness >= 0.0)) return fmt::format("stop_stiffness: must be >= 0 N m/rad, got {}", p.stop_stiffness);
  if (!(p.stop_damping >= 0.0)) return fmt::format("stop_damping: must be >= 0 N m s/rad, got {}", p.stop_damping);
  if (p.command == MuscleCommand::kWaveSign || p.command == MuscleCommand::kProportional) {
    if (!(p.wave.period > 0.0)) return fmt::format("period: must be > 0 s, got {}", p.wave.period);
    if (!finite(p.wave.delta)) return "delta: must be finite";
  }
  if (p.command == MuscleCommand::kProportional) {
    if (!(std::abs(p.wave.amplitude) <= p.joint_limit))
      return fmt::format("amplitude: must be within the joint limit {} rad, got {}", p.joint_limit, p.wave.amplitude);
    if (!(p.preload_force >= 0.0)) return fmt::format("preload_force: must be >= 0 N, got {}", p.preload_force);
    if (!(p.force.c * p.preload_force + p.force.d > 0.0))
      return "preload_force: c F + d must be > 0 to invert the force model (paper 003 eqs 34-36)";
  }
  if (p.command == MuscleCommand::kTable) {
    const auto& t = p.table;
    if (t.time.empty()) return "table: needs at least one row";
    if (t.time.size() != t.state.size()) return "table: one state row per time";
    for (size_t k = 0; k < t.time.size(); ++k) {
      if (!finite(t.time[k]) || t.time[k] < 0.0) return fmt::format("table: row {}: time must be >= 0 s", k + 1);
      if (k > 0 && !(t.time[k] > t.time[k - 1]))
        return fmt::format("table: row {}: times must increase ({} after {})", k + 1, t.time[k], t.time[k - 1]);
      if (static_cast<int>(t.state[k].size()) != 2 * njoint)
        return fmt::format("table: row {}: {} valve states, the robot has {} muscles", k + 1, t.state[k].size(),
                           2 * njoint);
      for (int v : t.state[k])
        if (v != 0 && v != 1) return fmt::format("table: row {}: valve states are 0 or 1, got {}", k + 1, v);
    }
    if (t.repeat_period < 0.0 || (t.repeat_period > 0.0 && !(t.repeat_period > t.time.back())))
      return fmt::format("repeat_period: must be 0 or beyond the last row's time {} s, got {}", t.time.back(),
                         t.repeat_period);
  }
  return "";
}

PneumaticMuscles::PneumaticMuscles(PneumaticMuscleParams params, int njoint) : p_(std::move(params)), njoint_(njoint) {
  if (auto e = validatePneumaticMuscleParams(p_, njoint_); !e.empty()) throw std::invalid_argument(e);
  const auto hs = halfSpan(p_.geometry);
  a_ = hs.a;
  b_ = hs.b;
  for (MuscleSide side : {MuscleSide::kLeft, MuscleSide::kRight})
    k_[static_cast<int>(side)] = muscleLengthCoefficients(p_.geometry, side);
}

int PneumaticMuscles::numStates(const Model& model) const {
  if (model.njoint() != njoint_)
    throw std::invalid_argument(
        fmt::format("pneumatic_muscles: built for {} joints, the model has {}", njoint_, model.njoint()));
  return 2 * njoint_ + 3;
}

double PneumaticMuscles::wave(int joint, double t) const {
  const double sgn = p_.wave.direction == MuscleWave::Direction::kTailToHead ? -1.0 : 1.0;
  // paper 003 sec. 4.3 / Fig. 10: the serpenoid's curvature at joint i, a sinusoid travelling along the body
  return std::sin(2.0 * std::numbers::pi * t / p_.wave.period + sgn * joint * p_.wave.delta);
}

double PneumaticMuscles::waveReference(int joint, double t) const { return p_.wave.amplitude * wave(joint, t); }

int PneumaticMuscles::tableRow(double t, double& t_local) const {
  const auto& tb = p_.table;
  t_local = tb.repeat_period > 0.0 ? std::fmod(t, tb.repeat_period) : t;
  // last row whose time is <= t_local (-1 before the first row: valves closed)
  const auto it = std::upper_bound(tb.time.begin(), tb.time.end(), t_local);
  return static_cast<int>(it - tb.time.begin()) - 1;
}

double PneumaticMuscles::valveState(int joint, MuscleSide side, double t) const {
  switch (p_.command) {
    case MuscleCommand::kWaveSign: {
      // positive curvature: left valve open (paper 003 Fig. 10)
      const double s = wave(joint, t);
      return side == MuscleSide::kLeft ? (s > 0.0 ? 1.0 : 0.0) : (s < 0.0 ? 1.0 : 0.0);
    }
    case MuscleCommand::kTable: {
      double tl = 0.0;
      const int row = tableRow(t, tl);
      return row < 0 ? 0.0 : static_cast<double>(p_.table.state[row][2 * joint + static_cast<int>(side)]);
    }
    case MuscleCommand::kProportional: break;
  }
  return commandedPressure(joint, side, t) / p_.supply_pressure;
}

double PneumaticMuscles::commandedPressure(int joint, MuscleSide side, double t) const {
  if (p_.command != MuscleCommand::kProportional) return valveState(joint, side, t) * p_.supply_pressure;
  // inverse model: the length eq 3 gives at the reference, the pressure eqs 34-36 give for the preload there
  const double L = muscleLength(p_.geometry, side, waveReference(joint, t));
  const double P = pressureForForce(p_.force, L, p_.preload_force);
  return P < p_.force.pressure_min ? 0.0 : std::min(P, p_.supply_pressure);
}

void PneumaticMuscles::attachmentPoints(double h1, MuscleSide side, Vec2& p_P, Vec2& p_Q) const {
  const double y = sideSign(side) * b_;
  // paper 003 eq 24 (signs restored): p2 on the proximal link, p1 on the distal one
  p_P = Vec2(h1 - a_, y);
  p_Q = Vec2(a_, y);
}

double PneumaticMuscles::lengthFromPoints(const Model& model, const Data& data, int joint, MuscleSide side) const {
  const int bp = model.link_body[joint], bc = model.link_body[joint + 1];
  Vec2 p_P, p_Q;
  attachmentPoints(model.link_length[joint], side, p_P, p_Q);
  return (data.X_world[bp].transformPoint(p_P) - data.X_world[bc].transformPoint(p_Q)).norm();
}

double PneumaticMuscles::force(const Model& model, const Data& data, int joint, MuscleSide side,
                               int act_offset) const {
  const double P = data.act[act_offset + 2 * joint + static_cast<int>(side)];
  return muscleForce(p_.force, lengthFromPoints(model, data, joint, side), P);
}

double PneumaticMuscles::jointTorque(const Model& model, const Data& data, int joint, int act_offset) const {
  const double phi = data.q[model.joint_dof[joint]];
  double tau = 0.0;
  for (MuscleSide side : {MuscleSide::kLeft, MuscleSide::kRight})
    tau += muscleTorque(p_.geometry, side, phi, force(model, data, joint, side, act_offset));
  return tau;
}

double PneumaticMuscles::stopTorque(const Model& model, const Data& data, int joint) const {
  const int dof = model.joint_dof[joint];
  if (!p_.end_stops) return 0.0;
  // end stop: the robot's joint-limit law, a spring-damper beyond +-limit that only pushes back
  return jointLimitTorque(data.q[dof], data.v[dof], -p_.joint_limit, p_.joint_limit, p_.stop_stiffness,
                          p_.stop_damping);
}

void PneumaticMuscles::apply(const Model& model, Data& data, int act_offset) const {
  const int w = act_offset + workStateOffset();
  double work_rate = 0.0, abs_work_rate = 0.0, stop_rate = 0.0;
  for (int j = 0; j < njoint_; ++j) {
    const int bp = model.link_body[j], bc = model.link_body[j + 1];
    const int dof = model.joint_dof[j];
    const double phi_dot = data.v[dof];
    // the joint rotation of the distal link (its tree transform has no rotation)
    const double cphi = data.X_parent[bc].c, sphi = data.X_parent[bc].s;
    const Transform2& X_P = data.X_world[bp];
    const Transform2& X_Q = data.X_world[bc];
    double tau_joint = 0.0;
    for (MuscleSide side : {MuscleSide::kLeft, MuscleSide::kRight}) {
      const int s = act_offset + 2 * j + static_cast<int>(side);
      Vec2 p_P, p_Q;
      attachmentPoints(model.link_length[j], side, p_P, p_Q);
      // paper 003 eq 24: the muscle line from the distal attachment to the proximal one, world axes
      const Vec2 d_W = X_P.transformPoint(p_P) - X_Q.transformPoint(p_Q);
      const double L = d_W.norm();
      const Vec2 e_W = d_W / L;
      const double P = data.act[s];
      // paper 003 eq 37: tension at the current length and pressure
      const double F = muscleForce(p_.force, L, P);
      // paper 003 eqs 22-23: F e on the distal link at p_Q, -F e on the proximal one at p_P, wrench (p x F, F)
      data.f_ext[bc] += wrenchAtOrigin(p_Q, X_Q.rotateInverse(F * e_W));
      data.f_ext[bp] += wrenchAtOrigin(p_P, X_P.rotateInverse(-F * e_W));
      // muscle power F (-d') with d' from paper 003 eq 5, and the torque of eq 38 (-F dd/dphi)
      const auto& k = k_[static_cast<int>(side)];
      const double slope = (k.B * cphi - k.A * sphi) / (2.0 * L);
      work_rate -= F * slope * phi_dot;
      tau_joint -= F * slope;
      // first-order pressure lag towards the valve command (paper 003 sec. 4.3: about 0.1 s)
      data.act_dot[s] = (commandedPressure(j, side, data.time) - P) / p_.time_constant;
    }
    abs_work_rate += std::abs(tau_joint * phi_dot);
    const double tau_stop = stopTorque(model, data, j);
    data.qfrc_passive[dof] += tau_stop;
    stop_rate += tau_stop * phi_dot;
  }
  data.act_dot[w] = work_rate;
  data.act_dot[w + 1] = abs_work_rate;
  data.act_dot[w + 2] = stop_rate;
}

std::vector<DrawnLine> PneumaticMuscles::drawnLines(const Model& model) const {
  std::vector<DrawnLine> lines;
  for (int j = 0; j < njoint_; ++j)
    for (MuscleSide side : {MuscleSide::kLeft, MuscleSide::kRight}) {
      const char* s = side == MuscleSide::kLeft ? "L" : "R";
      DrawnLine l;
      l.name = fmt::format("muscle {} {}", j + 1, s);
      l.link_a = j;
      l.link_b = j + 1;
      attachmentPoints(model.link_length[j], side, l.point_a, l.point_b);
      l.value_column = fmt::format("pressure_{}_{}_Pa", j + 1, s);
      l.value_label = "pressure";
      l.value_min = 0.0;  // vented
      l.value_max = p_.supply_pressure;
      lines.push_back(std::move(l));
    }
  return lines;
}

double PneumaticMuscles::endStopEnergy(const Model&, const Data& data, int act_offset) const {
  return -data.act[act_offset + workStateOffset() + 2];
}

void PneumaticMuscles::outputColumns(const Model& /*model*/, std::vector<std::string>& names) const {
  for (int j = 1; j <= njoint_; ++j)
    for (const char* side : {"L", "R"}) {
      names.push_back(fmt::format("pressure_{}_{}_Pa", j, side));
      names.push_back(fmt::format("muscle_length_{}_{}_m", j, side));
      names.push_back(fmt::format("muscle_force_{}_{}_N", j, side));
      names.push_back(fmt::format("valve_{}_{}", j, side));
    }
  for (int j = 1; j <= njoint_; ++j) names.push_back(fmt::format("muscle_torque_{}_Nm", j));
  if (p_.end_stops)
    for (int j = 1; j <= njoint_; ++j) names.push_back(fmt::format("stop_torque_{}_Nm", j));
  names.push_back("muscle_work_J");
  names.push_back("muscle_work_abs_J");
  if (p_.end_stops) names.push_back("stop_work_J");
}

void PneumaticMuscles::outputValues(const Model& model, const Data& data, int act_offset,
                                    std::vector<double>& out) const {
  for (int j = 0; j < njoint_; ++j)
    for (MuscleSide side : {MuscleSide::kLeft, MuscleSide::kRight}) {
      out.push_back(data.act[act_offset + 2 * j + static_cast<int>(side)]);
      out.push_back(lengthFromPoints(model, data, j, side));
      out.push_back(force(model, data, j, side, act_offset));
      out.push_back(valveState(j, side, data.time));
    }
  for (int j = 0; j < njoint_; ++j) out.push_back(jointTorque(model, data, j, act_offset));
  if (p_.end_stops)
    for (int j = 0; j < njoint_; ++j) out.push_back(stopTorque(model, data, j));
  for (int k = 0; k < (p_.end_stops ? 3 : 2); ++k) out.push_back(data.act[act_offset + workStateOffset() + k]);
}

}  // namespace snakesim

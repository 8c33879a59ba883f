#pragma once
/// Pneumatic artificial muscle pairs (McKibben) driving the joints of a planar
/// snake (paper 003: kinematics eqs 1-6, forces on the links eqs 22-25,
/// force-pressure-length model eqs 34-37, joint torque eq 38).
///
/// Conventions. Joint j (0-based here, 1..n-1 in files) joins link j (the
/// proximal one, towards the tail) and link j+1; phi_j = theta_{j+1} -
/// theta_j. Each joint carries a LEFT muscle (on the +y side of the link
/// frames: x from tail to head, y to the left) and a RIGHT muscle (-y side).
/// Contracting the left muscle turns the joint to positive phi (paper 003
/// Fig. 10: positive curvature is left-side actuation).
///
/// Attachment points (paper 003 eqs 1-2 and 24, signs restored: the text
/// extraction dropped every minus sign). On link j, at distance h2 before the
/// joint, a rotating side feature of arm l at angle alpha holds the muscle end
///   p_P = (h1 - h2 + l sin(alpha), -+(w + l cos(alpha)))   (link j frame),
/// and on link j+1, at h2 after the joint,
///   p_Q = (h2 - l sin(alpha), -+(w + l cos(alpha)))         (link j+1 frame),
/// upper sign left, lower sign right. With a = h2 - l sin(alpha) and
/// b = w + l cos(alpha), eq 3 is d^2 = A cos(phi) + B sin(phi) + C with
/// A = 2 (a^2 - b^2), B = +-4 a b (right +, left -), C = 2 (a^2 + b^2);
/// written out these are the paper's A, B, C (docs/muscle.md derives them).
///
/// Units: SI at every interface (m, rad, Pa, N, s). The force model's
/// coefficients a, b, c, d are the paper's, with natural logarithms of L in
/// mm and P in kPa (the only reading that gives sane forces: F(60 mm, 200 kPa)
/// = 26.2 N against 27.88 N measured, paper Fig. 19).
#include <string>
#include <vector>

#include "snakesim/environment/force_element.hpp"

namespace snakesim {

enum class MuscleSide { kLeft = 0, kRight = 1 };

/// Attachment geometry of one joint's muscle pair (paper 003 eqs 1-2). The
/// link length h1 is the model's link length.
struct MuscleGeometry {
  double h2 = 0.0317365;     ///< m, joint to the attachment feature along the link (paper: h2)
  double w = 0.0118960;      ///< m, half width of the link (paper: w)
  double l = 0.010;          ///< m, arm of the rotating attachment feature (paper: l)
  double alpha = 0.174533;   ///< rad, attachment angle, held constant (paper Fig. 17: about 10 deg)
};

/// The geometry for which a muscle of length `rest_length` at phi = 0
/// contracts to `contracted_length` at |phi| = `contracted_angle`, for the
/// given arm l and angle alpha (m, m, rad, m, rad). Eq 3 at phi = 0 gives
/// a = rest_length / 2; at the contracted angle it is a quadratic in b of
/// which the smaller positive root is taken (the other puts the attachment
/// several link widths out); then h2 = a + l sin(alpha), w = b - l cos(alpha)
/// (docs/muscle.md). Throws std::invalid_argument("KEY: what") when no
/// geometry fits (no real root, or w <= 0).
MuscleGeometry geometryFromContraction(double rest_length, double contracted_length, double contracted_angle,
                                       double l, double alpha);

/// "" when the geometry gives every muscle a length that is a strictly
/// monotone function of phi on [-joint_limit, joint_limit] (so eq 4 has
/// exactly one feasible root there) and `rest_length` (m; <= 0: not checked)
/// is reached inside that range; else "KEY: what" naming the offending key.
std::string validateGeometry(const MuscleGeometry& g, double joint_limit, double rest_length);

/// Coefficients of paper 003 eq 3, d^2 = A cos(phi) + B sin(phi) + C (m^2).
struct MuscleLengthCoefficients {
  double A = 0.0, B = 0.0, C = 0.0;
};
/// paper 003 eq 3 coefficients for the muscle on `side`.
MuscleLengthCoefficients muscleLengthCoefficients(const MuscleGeometry& g, MuscleSide side);

/// paper 003 eq 3: muscle length d(phi) (m) for joint angle phi (rad).
double muscleLength(const MuscleGeometry& g, MuscleSide side, double phi);
/// d d / d phi (m/rad), from eq 3: (B cos(phi) - A sin(phi)) / (2 d).
double muscleLengthSlope(const MuscleGeometry& g, MuscleSide side, double phi);
/// paper 003 eq 4: the joint angle (rad) at which the muscle on `side` has
/// length d (m), the root of eq 3 in [phi_min, phi_max]. Returns false (phi
/// untouched) when no root lies in that range.
bool jointAngleFromLength(const MuscleGeometry& g, MuscleSide side, double d, double phi_min, double phi_max,
                          double& phi);
/// paper 003 eq 5: joint rate (rad/s) for muscle rate d_dot (m/s) at phi.
double jointRateFromLengthRate(const MuscleGeometry& g, MuscleSide side, double phi, double d_dot);
/// paper 003 eq 6 (with d_ddot kept; the paper sets d_ddot = 0): joint
/// acceleration (rad/s^2) for muscle rate d_dot (m/s) and acceleration
/// d_ddot (m/s^2) at phi, with phi_dot from eq 5.
double jointAccelerationFromLength(const MuscleGeometry& g, MuscleSide side, double phi, double d_dot,
                                   double d_ddot = 0.0);
/// paper 003 eq 38: tau = (A' sin(phi) + B' cos(phi)) F, the moment (N m, in
/// the sense of phi) of a muscle of tension F (N) about its joint; equals
/// -F dd/dphi by virtual work.
double muscleTorque(const MuscleGeometry& g, MuscleSide side, double phi, double F);

/// Force-pressure-length model (paper 003 eqs 34-37): ln L = ln m - n ln P,
/// ln m = a F + b, n = c F + d, so F = (ln L - b + d ln P) / (a - c ln P),
/// L in mm, P in kPa, natural logarithms.
struct MuscleForceModel {
  double a = 0.07;     ///< 1/N, paper 003 eq 35
  double b = 4.2;      ///< ln(mm), paper 003 eq 35
  double c = 0.0113;   ///< 1/N, paper 003 eq 36
  double d = 0.07;     ///< dimensionless, paper 003 eq 36
  /// Pa: below it the muscle is taken as deflated (F = 0); ln P is undefined
  /// at 0 and with the paper's values the formula gives no force below about
  /// 4.5 kPa at 60 mm anyway.
  double pressure_min = 1.0e3;
  /// Pa: upper end of the valid range; pressures above are clamped here. The
  /// paper fitted 0-200 kPa and supplies 210 kPa; its formula diverges at
  /// exp(a / c) = 490 kPa.
  double pressure_max = 210.0e3;
  /// m: lengths beyond are clamped here (the paper's data span 46-60 mm; the
  /// stretched antagonist at -30 deg is 69.2 mm with the default geometry).
  double length_max = 0.075;
};

/// "" when the model is usable, else "KEY: what". Rejects non-finite
/// coefficients, pressure_min <= 0, pressure_max <= pressure_min,
/// length_max <= 0, and any pressure limit at which the denominator
/// a - c ln P of eq 37 is <= 0 (the formula diverges or the force falls as
/// the muscle is stretched).
std::string validateForceModel(const MuscleForceModel& m);

/// paper 003 eq 37: muscle tension (N, >= 0) at length L (m) and gauge
/// pressure P (Pa). P is clamped to pressure_max, L to length_max; P <
/// pressure_min or a negative formula value give 0 (a muscle only pulls).
double muscleForce(const MuscleForceModel& m, double L, double P);
/// paper 003 eq 37 without clamping (N, any sign), L in m, P in Pa (> 0).
double muscleForceUnclamped(const MuscleForceModel& m, double L, double P);
/// paper 003 eqs 34-36: length (m) of a muscle of tension F (N) at P (Pa > 0).
double muscleLengthAtForce(const MuscleForceModel& m, double F, double P);
/// paper 003 eqs 34-36 solved for P: the pressure (Pa) at which a muscle at
/// length L (m) pulls with F (N); ln P = (a F + b - ln L) / (c F + d).
/// Needs c F + d > 0.
double pressureForForce(const MuscleForceModel& m, double L, double F);

/// How the valves are commanded.
enum class MuscleCommand {
  /// (a) paper 003 sec. 4.3, Fig. 10: the left valve of joint i is open
  /// while the travelling wave s_i(t) = sin(2 pi t / period -+ (i-1) delta)
  /// is positive, the right one while it is negative.
  kWaveSign,
  /// (b) a table of valve states over time (zero-order hold).
  kTable,
  /// (c) proportional valves: each muscle gets the pressure at which it
  /// pulls `preload_force` at the length eq 3 gives for the joint reference
  /// phi*_i = amplitude s_i(t) (the inverse of eqs 3 and 37).
  kProportional,
};

/// Travelling wave of valve switching. Direction: kTailToHead (paper 003
/// sec. 6.3, the locomotion test of Fig. 27) gives joint i the phase
/// -(i-1) delta, kHeadToTail (sec. 4.3) +(i-1) delta.
struct MuscleWave {
  enum class Direction { kTailToHead, kHeadToTail };
  double period = 0.9226;        ///< s, one full cycle of each valve (docs/muscle.md: from the paper's 2.27 rad/s)
  double delta = 1.047198;       ///< rad, phase lag between neighbouring joints (serpenoid K_n = 1 on 6 links: 2 pi / 6)
  Direction direction = Direction::kTailToHead;
  double amplitude = 0.523599;   ///< rad, joint reference amplitude (kProportional only)
};

/// Valve states over time: row k holds from time[k] until time[k+1] (the
/// last row holds on, or the table repeats with `repeat_period` > 0).
/// state has 2 (n-1) entries per row, ordered 1L, 1R, 2L, 2R, ... (0 closed,
/// 1 open).
struct MuscleValveTable {
  std::vector<double> time;           ///< s, strictly increasing, time[0] >= 0
  std::vector<std::vector<int>> state;
  double repeat_period = 0.0;         ///< s; 0 = no repeat
};

struct PneumaticMuscleParams {
  static constexpr const char* kTag = "pneumatic_muscle";  ///< robot.actuators.type
  MuscleGeometry geometry;
  MuscleForceModel force;
  /// m, unpressurised length at phi = 0, only checked against the geometry
  /// (paper Fig. 15: 60.0 mm); <= 0 skips the check.
  double rest_length = 0.060;
  double supply_pressure = 210.0e3;   ///< Pa (paper 003 sec. 4.3: 210 kPa, 30 psi)
  double time_constant = 0.1;         ///< s, first-order pressure lag (paper 003 sec. 4.3: 0.1 s to fill or vent)
  double joint_limit = 0.523599;      ///< rad, end stop at +-30 deg (paper 003 sec. 6.1)
  double stop_stiffness = 20.0;       ///< N m/rad beyond the limit
  double stop_damping = 0.04;         ///< N m s/rad beyond the limit
  /// Whether this element applies the end stops itself (the element used on
  /// its own). A scenario sets it false and builds the stops as the robot's
  /// JointLimit (environment/joint_limit.hpp), one mechanism for every joint
  /// type: from joint_limit, stop_stiffness and stop_damping when
  /// robot.joint_limit is not given (scenario/build.cpp). Not a scenario key.
  bool end_stops = true;
  MuscleCommand command = MuscleCommand::kWaveSign;
  MuscleWave wave;
  MuscleValveTable table;
  double preload_force = 0.0;         ///< N, kProportional: tension at the reference length
};

class Archive;
/// The scenario keys of robot.actuators for type pneumatic_muscle (docs/muscle.md):
/// geometry (from the contraction 60.0 -> 46.7 mm at 30 deg, or h2 and w),
/// force_model, supply_pressure, time_constant, end stops and valves; then
/// validatePneumaticMuscleParams for robot.links, reported at the scenario key.
void describe(Archive& a, PneumaticMuscleParams& p);

/// "" or "KEY: what" for the whole parameter set, for a robot with njoint
/// joints (table width 2 njoint, time-ordered rows, supply pressure inside
/// the force model's range, positive time constant, ...).
std::string validatePneumaticMuscleParams(const PneumaticMuscleParams& p, int njoint);

/// The muscles of every joint as one force element. Each muscle's tension
/// acts along the line between its two attachment points, as point forces
/// on both links (paper 003 eqs 22-25; body wrench (p x F, F)), the end
/// stops as a joint spring-damper that only pushes. States in data.act
/// (numStates = 2 (n-1) + 3): the pressures P_1L, P_1R, ... (Pa) with
/// dP/dt = (P_cmd - P) / time_constant, then the muscles' net work
/// int sum F (-d_dot) dt (J), their absolute joint work int sum_i |tau_i
/// phi_i'| dt with tau_i from eq 38 (J), and the end stops' work (J).
class PneumaticMuscles final : public ForceElement {
 public:
  /// Throws std::invalid_argument("KEY: what") for invalid parameters.
  PneumaticMuscles(PneumaticMuscleParams params, int njoint);
  std::string name() const override { return "pneumatic_muscles"; }
  int numStates(const Model& model) const override;
  void apply(const Model& model, Data& data, int act_offset) const override;
  /// pressure_<i>_<L|R>_Pa, muscle_length_<i>_<L|R>_m, muscle_force_<i>_<L|R>_N,
  /// valve_<i>_<L|R> (0/1; the commanded fraction of supply for proportional
  /// valves), muscle_torque_<i>_Nm (eq 38, both muscles), stop_torque_<i>_Nm,
  /// then muscle_work_J, muscle_work_abs_J, stop_work_J (the stop columns
  /// only when end_stops is set; else the robot's joint_limit_* columns).
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;
  /// The muscles are the joints' actuators: actuatorTorque is jointTorque
  /// (eq 38 over the pair), so the metrics' power is sum F (-d') per joint.
  bool actuatesJoints() const override { return true; }
  /// Every muscle as the line between its attachment points, coloured by
  /// its pressure column from vented (0 Pa) to supply pressure.
  std::vector<DrawnLine> drawnLines(const Model& model) const override;
  double actuatorTorque(const Model& model, const Data& data, int act_offset, int joint) const override {
    return jointTorque(model, data, joint, act_offset);
  }
  /// Energy the own end stops took (J): minus their work; 0 without end_stops.
  double endStopEnergy(const Model& model, const Data& data, int act_offset) const override;

  const PneumaticMuscleParams& params() const { return p_; }
  /// Commanded pressure (Pa) of the muscle on `side` of joint j at time t.
  double commandedPressure(int joint, MuscleSide side, double t) const;
  /// Valve state column value (0/1, or P_cmd / supply) of that muscle at t.
  double valveState(int joint, MuscleSide side, double t) const;
  /// Attachment points of joint j's muscle on `side`, in the frames of link
  /// j (p_P) and link j+1 (p_Q), for link j of length h1 (m).
  void attachmentPoints(double h1, MuscleSide side, Vec2& p_P, Vec2& p_Q) const;
  /// Length (m) of joint j's muscle on `side` from the attachment points'
  /// world positions (needs forwardKinematics).
  double lengthFromPoints(const Model& model, const Data& data, int joint, MuscleSide side) const;
  /// Tension (N) of that muscle at the current state.
  double force(const Model& model, const Data& data, int joint, MuscleSide side, int act_offset) const;
  /// Net muscle torque of joint j (eq 38 summed over both muscles, N m).
  double jointTorque(const Model& model, const Data& data, int joint, int act_offset) const;
  /// End-stop torque of joint j (N m, in the sense of phi), <= 0 beyond the
  /// upper limit, >= 0 beyond the lower one: jointLimitTorque
  /// (environment/joint_limit.hpp) on [-joint_limit, joint_limit]; 0 when
  /// end_stops is false.
  double stopTorque(const Model& model, const Data& data, int joint) const;
  /// Joint reference phi*_j(t) of the wave (rad): amplitude s_j(t).
  double waveReference(int joint, double t) const;
  /// Offset of the work states after act_offset: muscle, absolute, stop.
  int workStateOffset() const { return 2 * njoint_; }

 private:
  double wave(int joint, double t) const;
  int tableRow(double t, double& t_local) const;
  PneumaticMuscleParams p_;
  int njoint_;
  double a_ = 0.0, b_ = 0.0;          // h2 - l sin(alpha), w + l cos(alpha) (m)
  MuscleLengthCoefficients k_[2];     // eq 3 per side (m^2)
};

}  // namespace snakesim

#pragma once
/// Gaits: joint references phi*(t), phi*'(t), phi*''(t) for the n-1 joints
/// (joint i between link i and link i+1, link 0 the tail), or open-loop joint
/// torques. Joint angle phi_i = theta_{i+1} - theta_i.
///
/// Every gait is a parameter struct (its scenario keys, `describe`) and a
/// class behind the Gait interface, registered by tag in gaitRegistry()
/// (src/gaits/registry.cpp, one line per gait). Adding a gait: one file with
/// the struct, its describe() and its Gait class, plus one registration line.
#include <any>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "snakesim/model/data.hpp"
#include "snakesim/schema/registry.hpp"

namespace snakesim {

/// What a gait gives the controller.
enum class GaitOutput {
  kNone,     ///< nothing: joints held at zero (or free with open loop)
  kAngles,   ///< joint angle references (tracked by a controller)
  kTorques,  ///< open-loop joint torques (ref.tau)
};

/// A gait built for one model (its number of links and body length fixed).
class Gait {
 public:
  virtual ~Gait() = default;
  /// The tag it is registered under.
  virtual std::string type() const = 0;
  virtual GaitOutput output() const = 0;
  /// The reference at time t (s) into ref (preallocated for njoint). Allocates nothing.
  virtual void reference(double t, JointReference& ref) const = 0;
  /// Period (s), if the gait has one (for averaging over whole cycles).
  virtual std::optional<double> period() const = 0;
};

/// No gait: joints held at zero by the controller (or free with open loop).
struct NoGait {
  static constexpr const char* kTag = "none";
};

/// Serpenoid curve (paper 002 eqs 1-5, paper 004 eqs 7-8). The virtual
/// displacement s(t) of the tail along the curve moves at `speed`, or, with
/// accel > 0 and duration T, follows paper 004's trapezoidal profile
/// (s'' = a for t < T/10, 0 until 9T/10, -a after).
struct SerpenoidGait {
  static constexpr const char* kTag = "serpenoid";
  double alpha = 0.5;       ///< initial winding angle alpha_0 (rad)
  double K_n = 1.0;         ///< number of S-shapes (undulations) along the body
  double body_length = 0;   ///< L (m); 0 = the sum of the link lengths
  double speed = 0.1;       ///< s' (m/s) when accel == 0
  double accel = 0.0;       ///< a (m/s^2) of paper 004's profile; 0 = constant speed
  double profile_T = 8.0;   ///< T (s) of paper 004's profile
  /// Phase of joint i (key phase_reference): paper 002 eq 3 integrates the
  /// curvature over link i (phase 2 K_n pi i / n - K_n pi / n); paper 004
  /// eq 8 integrates it mid-link to mid-link (phase 2 K_n pi i / n).
  enum class PhaseReference { kPaper002, kPaper004 };
  PhaseReference phase_reference = PhaseReference::kPaper002;
};

/// General sinusoid (paper 001 eq 22): phi_i* = alpha g(i,n) sin(omega t + (i-1) delta) + phi_0
/// with g = 1 (lateral undulation) or g = (n-i)/(n+1) (eel-like), i = 1..n-1.
struct SinusoidGait {
  static constexpr const char* kTag = "sinusoid";
  enum class Scaling { kLateralUndulation, kEelLike };
  double alpha = 0.5;   ///< rad
  double omega = 2.0;   ///< rad/s
  double delta = 0.5;   ///< rad, phase shift between joints
  double phi0 = 0.0;    ///< rad, joint offset (turning)
  Scaling scaling = Scaling::kLateralUndulation;
};

/// Travelling torque wave (paper 004 eq 14): tau_i = tau_max sin(2 pi i / n - omega t),
/// i = 1..n-1. Open loop: no joint reference.
struct TorqueWaveGait {
  static constexpr const char* kTag = "torque_wave";
  double tau_max = 0.8;  ///< N m (paper 004)
  double omega = 3.0;    ///< rad/s (paper 004 does not state it: see experiments/)
};

/// paper 002 eq 3 with derivatives (eqs 4-5 as derived; see gaits/serpenoid.cpp).
/// n: number of links, L: body length (m).
void serpenoidReference(const SerpenoidGait& g, int n, double L, double t, JointReference& ref);

/// paper 001 eq 22 and its time derivatives.
void sinusoidReference(const SinusoidGait& g, int n, double t, JointReference& ref);

/// paper 004 eq 14; writes ref.tau, zeroes the angle references.
void torqueWaveReference(const TorqueWaveGait& g, int n, double t, JointReference& ref);

/// Virtual displacement s(t), s'(t), s''(t) of the serpenoid curve.
struct CurveMotion { double s, s_dot, s_ddot; };
CurveMotion serpenoidCurveMotion(const SerpenoidGait& g, double t);

/// Period of the gait (s), if it has one (for averaging over whole cycles).
std::optional<double> gaitPeriod(const SerpenoidGait& g, double L);
std::optional<double> gaitPeriod(const SinusoidGait& g);
std::optional<double> gaitPeriod(const TorqueWaveGait& g);

/// Scenario keys of each gait (schema/schema.hpp).
void describe(Archive& a, NoGait& g);
void describe(Archive& a, SerpenoidGait& g);
void describe(Archive& a, SinusoidGait& g);
void describe(Archive& a, TorqueWaveGait& g);

/// A registered gait: its keys, what it outputs, and how to build it for a model.
struct GaitEntry : RegistryEntryBase {
  GaitOutput output = GaitOutput::kAngles;
  std::function<std::unique_ptr<Gait>(const std::any& params, const Model& model)> build;
};

/// Makes the entry of parameter struct P (with P::kTag and describe(Archive&, P&))
/// built as G(P, model).
template <class P, class G>
GaitEntry makeGaitEntry(std::string meaning, GaitOutput output) {
  GaitEntry e;
  e.tag = P::kTag;
  e.meaning = std::move(meaning);
  e.output = output;
  describeWith<P>(e);
  e.build = [](const std::any& p, const Model& m) -> std::unique_ptr<Gait> {
    return std::make_unique<G>(std::any_cast<const P&>(p), m);
  };
  return e;
}

/// The gaits by tag (filled on first use with the built-in ones).
Registry<GaitEntry>& gaitRegistry();

/// Builds the gait of `spec` for `model`. Throws std::invalid_argument on an
/// unknown tag or parameters the gait cannot use.
std::unique_ptr<Gait> makeGait(const ComponentSpec& spec, const Model& model);

}  // namespace snakesim

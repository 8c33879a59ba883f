#pragma once
/// The ODE interface the integrators and simulate() see. A system's state is
/// (q, v, act) in a Data, with q' = v; forward() evaluates the right-hand
/// side (writes data.qacc and data.act_dot) and the stage outputs the
/// trajectory and metrics read. Two systems implement it: the multibody
/// System (system/system.hpp) and paper 001's control-oriented swimmer
/// (system/control_oriented_001.hpp).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "snakesim/metrics/metrics.hpp"
#include "snakesim/model/data.hpp"

namespace snakesim {

/// The columns every system writes first (docs/output_formats.md) for
/// njoint joints: time; base pose x, y, heading; CoM x, y, vx, vy; forward
/// velocity; phi_i, phi_dot_i, tau_i, phi_ref_i per joint; actuator power;
/// kinetic and potential energy.
std::vector<std::string> standardTrajectoryColumns(int njoint);

/// A position or velocity entry beyond this magnitude (m, rad, m/s, rad/s)
/// means the run diverged, as MuJoCo's mjMAXVAL (1e10) does for qpos and
/// qvel: no snake robot gets there, and the metrics of a state that far out
/// would be numbers without meaning.
inline constexpr double kDivergenceBound = 1e10;

/// Whether x is finite and within kDivergenceBound.
inline bool soundValue(double x) { return std::abs(x) <= kDivergenceBound; }  // false for NaN too

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  /// Number of positions = velocities (q' = v).
  virtual int nv() const = 0;
  /// Number of first-order states (force laws, controllers).
  virtual int na() const = 0;
  /// A Data sized for this system. Allocates: call outside steps.
  virtual Data makeData() const = 0;
  /// Throws std::invalid_argument naming the first array of data whose size
  /// does not fit this system, with both sizes (a Data of another system).
  /// This default compares q, v, qacc (nv) and act, act_dot (na); System
  /// compares every model-sized array (model/data.hpp check). O(number of
  /// arrays); simulate() and the Python module call it at entry.
  virtual void check(const Data& data) const;
  /// Right-hand side at data.time, q, v, act: writes data.qacc, data.act_dot
  /// and the stage outputs. Allocates nothing.
  virtual void forward(Data& data) const = 0;
  /// Event updates after an accepted step, at data's (sound) state: the
  /// force elements' data.memory (ForceElement::updateMemory). simulate()
  /// calls it after every step; a caller that steps by hand should too.
  /// May overwrite the stage outputs (kinematics). Allocates nothing.
  virtual void acceptStep(Data& /*data*/) const {}

  // ---- what simulate() records --------------------------------------------
  /// Columns of one trajectory row (docs/output_formats.md).
  virtual std::vector<std::string> trajectoryColumns() const = 0;
  /// Appends one row at data's state (forward() evaluated there).
  virtual void appendRow(const Data& data, const Vec2& forward, std::vector<double>& out) const = 0;
  /// The first state entry that is not finite or whose magnitude exceeds
  /// kDivergenceBound, named, or "" when all are sound.
  virtual std::string firstBadQuantity(const Data& data) const = 0;
  /// What the metrics integrate, at data's state (forward() evaluated there).
  virtual LocomotionSample sample(const Data& data) const = 0;
  /// The initial forward direction of the metrics (unit vector).
  virtual Vec2 initialForward(const Data& data) const = 0;
  /// The gait's period, if any (s).
  virtual std::optional<double> gaitPeriod() const = 0;
  /// Total weight m g (N), for the cost of transport.
  virtual double weight() const = 0;
  /// The chain's centre-line points for the self-intersection check
  /// (metrics/self_intersection.hpp chainPoints), at data's state (forward()
  /// evaluated there); false when the system has no link geometry.
  virtual bool chainPoints(const Data& /*data*/, std::vector<Vec2>& /*points*/) const { return false; }
  /// Energy the joint end stops have taken so far (J), at data's state.
  virtual double endStopEnergy(const Data& /*data*/) const { return 0.0; }
};

/// Makes data's stage outputs (qacc, act_dot, kinematics, memory) those of
/// its state exactly as simulate() does before its first step: forward(),
/// then acceptStep() when the state is sound (the initial state is the first
/// accepted one), then markStageCurrent(data). When the stage is already
/// current (stageCurrent(data): nothing written since) it does nothing,
/// unless `always`. Returns whether it recomputed. Allocates nothing.
bool prepareState(const OdeSystem& system, Data& data, bool always = false);

}  // namespace snakesim

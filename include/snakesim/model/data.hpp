#pragma once
/// Data: state, inputs, stage outputs and workspace for one Model (MuJoCo
/// mjData). Preallocated by the constructor; nothing in a step allocates.
/// One Data per thread makes parallel sweeps safe.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "snakesim/model/model.hpp"

namespace snakesim {

/// Joint reference of a gait for the n-1 joints (preallocated workspace).
struct JointReference {
  Eigen::VectorXd phi, phi_dot, phi_ddot;  ///< (njoint) rad, rad/s, rad/s^2
  Eigen::VectorXd tau;                     ///< (njoint) open-loop torques, N m
  void resize(int njoint);
};

struct Data {
  /// Sized for a compiled model: every array, act included (model.na).
  explicit Data(const Model& model);
  /// A state without bodies, for an ODE system that is not a multibody tree
  /// (paper 001's control-oriented model): q, v, qacc, qfrc_actuator (nv),
  /// act, act_dot (na) and the joint references (njoint).
  Data(int nv, int na, int njoint);

  // ---- state ---------------------------------------------------------------
  double time = 0.0;
  Eigen::VectorXd q;         ///< (nv) x, y, heading of link 0, then joint angles (rad)
  Eigen::VectorXd v;         ///< (nv) their rates
  Eigen::VectorXd act;       ///< (na) states of force laws and controllers
  /// (nmemory) event-updated states of force elements: written by the
  /// element's apply() at each right-hand-side evaluation from the state it
  /// sees there, never integrated (the contact face a point entered through,
  /// paper 000 sec. 2.3). System::setInitialState sets their start values.
  Eigen::VectorXd memory;

  // ---- inputs --------------------------------------------------------------
  Eigen::VectorXd qfrc_actuator;  ///< (nv) generalised actuator forces (N m at joints)
  Eigen::VectorXd qfrc_passive;   ///< (nv) springs and dampers between dofs
  /// (nbody) external wrench on each body, body coordinates at body origin.
  std::vector<Vec3> f_ext;

  // ---- stage outputs -------------------------------------------------------
  std::vector<Transform2> X_parent;  ///< (nbody) body in parent at current q
  std::vector<Transform2> X_world;   ///< (nbody) body in world
  std::vector<Vec3> V;               ///< (nbody) body twist in body coordinates
  Eigen::VectorXd qacc;              ///< (nv) accelerations
  Eigen::VectorXd act_dot;           ///< (na)
  /// (nv, nv) mass matrix, sized and written by crba() only: empty (no O(nv^2)
  /// memory) unless an algorithm that needs it is asked for.
  Eigen::MatrixXd M;

  // ---- workspace -----------------------------------------------------------
  std::vector<Vec3> c;               ///< velocity-product accelerations
  std::vector<Vec3> a;               ///< body accelerations
  std::vector<Mat3> IA;              ///< articulated inertias
  std::vector<Vec3> pA;              ///< articulated bias forces
  std::vector<Vec3> U;
  Eigen::VectorXd D_inv, u;         ///< (nbody) ABA: 1 / (S^T IA S) and tau - S^T pA
  std::vector<Vec3> f;               ///< RNEA body forces
  std::vector<Mat3> Ic;              ///< CRBA composite inertias
  /// (nv) hybrid dynamics: 1 where the dof's acceleration is prescribed.
  std::vector<char> prescribed;
  JointReference ref;                ///< gait reference at data.time
  JointReference ref_ctl;            ///< the controller's own (adapted) reference, if it keeps one
  Eigen::VectorXd qacc_cmd;          ///< (nv) commanded accelerations (hybrid solve)
  Eigen::VectorXd tau_hybrid;        ///< (nv) generalised forces from the hybrid solve

  // ---- stage -----------------------------------------------------------------
  /// The state the stage outputs (qacc, act_dot, kinematics, ...) were made
  /// current for by prepareState() (system/ode_system.hpp) or a step: time,
  /// q (nv), v (nv), act (na), memory (nmemory), as MuJoCo's stage and
  /// Drake's cache. A copy of the state, not a flag set by writers: the
  /// state's arrays are written in place (integrators, NumPy views), and only
  /// comparing with this copy catches every such write. Sized with the state;
  /// nothing allocates when it is written.
  struct Stage {
    bool valid = false;  ///< false: never made current (a new Data) or invalidated
    /// Who made it current, for a stepper that keeps state of its own
    /// (0 = markStageCurrent; the Python module numbers the states its step() leaves).
    std::uint64_t serial = 0;
    double time = 0.0;
    Eigen::VectorXd q, v, act, memory;
  } stage;

  /// Sizes the act vectors (force-law and controller states) for a force
  /// element used on its own, outside a System. Never inside a step.
  void resizeAct(int na);
  /// Sizes data.memory (nmemory values, NaN) for a force element used on its own.
  void resizeMemory(int nmemory);
};

/// The first array of data whose size does not match the model, named with
/// both sizes ("act has 32 entries, the model needs 0 (na)"), or "" when
/// every one fits (Pinocchio's model.check(data)). Every model-sized array
/// is compared: state (q, v, act, memory), inputs, stage outputs, body
/// arrays, workspace, the joint references, M (empty or nv x nv) and the
/// stage copy; with_states false leaves out act, act_dot, memory and their
/// stage copies (the force elements' states, which a Data used with one
/// element on its own sizes with resizeAct/resizeMemory). O(number of
/// arrays); allocates nothing when everything fits.
std::string dataMismatch(const Model& model, const Data& data, bool with_states = true);

/// Throws std::invalid_argument "Data does not fit the model: " +
/// dataMismatch(model, data) when an array does not fit. System's entry
/// points (System::check) call it.
void check(const Model& model, const Data& data);

/// check() without the force elements' states (dataMismatch with_states
/// false): what the dynamics algorithms read and write. crba and rnea call
/// it at entry; aba, abaHybrid and forwardKinematics, on the hot path, in
/// debug builds only (SNAKESIM_DEBUG_CHECK).
void checkDynamics(const Model& model, const Data& data);

#ifdef NDEBUG
#define SNAKESIM_DEBUG_CHECK(model, data) ((void)0)
#else
#define SNAKESIM_DEBUG_CHECK(model, data) ::snakesim::checkDynamics(model, data)
#endif

/// Whether data.stage holds data's current state bit for bit (time, q, v,
/// act, memory; NaN memory entries compare by their bits), i.e. whether the
/// stage outputs are those of the state. O(nv + na + nmemory).
bool stageCurrent(const Data& data);

/// Records data's state in data.stage (valid): its stage outputs are now
/// declared those of the state. Allocates nothing when the sizes match.
void markStageCurrent(Data& data);

}  // namespace snakesim

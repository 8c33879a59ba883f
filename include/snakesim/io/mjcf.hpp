#pragma once
/// MuJoCo MJCF export of a snakesim robot and what MuJoCo can express of its
/// environment (docs/mjcf.md). Writes text only: no MuJoCo is needed to
/// build or call it (the tests and bench/ load the result with libmujoco).
///
/// What the file holds, from the Model (so masses, CoM offsets, rotational
/// inertias, lengths and gears are the same by construction):
///   - a static body "plane" whose local x, y are the plane of motion (the
///     world XY for a horizontal snake; the world XZ, rotated +90 deg about
///     x, for a vertical one), so the rest is written once for both;
///   - the tail link as root body with slide base_x, slide base_y, (a slide
///     base_z along the plane normal when there is ground contact in the
///     horizontal plane) and hinge base_heading: snakesim's dofs x, y,
///     heading of the tail link;
///   - link i (0 = tail) a body at the distal end of link i-1 with hinge
///     "joint<i>" (joints numbered 1..n-1 from the tail, as in scenario files),
///     a capsule along its x axis and an explicit inertial (mass, CoM,
///     in-plane inertia = snakesim's; the two out-of-plane inertias, which no
///     dof feels, are those of a box of the capsule's cross-section, so
///     MuJoCo's inertia-box fluid model sees the link's width);
///   - a rotor (series elastic actuator, paper 000) a body at its joint on the
///     proximal link with hinge "rotor<i>": MuJoCo's coordinate is the rotor
///     angle relative to its carrier, gear * snakesim's beta_i (qpos_scale),
///     and its spring K (beta - phi) + c (beta' - phi') a fixed tendon
///     "spring<i>" of length beta - phi (coefficients 1/gear, -1);
///   - one motor per joint ("motor<i>", ctrl = snakesim's generalised force on
///     the actuated dof in N m: gear 1 on a rigid joint, 1/gear on a rotor);
///   - ground friction (Coulomb laws) as a floor plane with one explicit
///     contact pair per link carrying (mu_t, mu_n): MuJoCo's plane-capsule
///     contact frame has its first tangent along the capsule axis, so
///     friction[0] acts along the link and friction[1] across it;
///   - terrain polygons that are rectangles as boxes, paired with the links'
///     contact geometry (capsules, or spheres at paper 000's 2N+1 points);
///   - water as MuJoCo's inertia-box fluid model (option density, viscosity,
///     wind = the current), which is NOT paper 001's law;
///   - gravity along -z of the world; the initial state as keyframe "initial".
/// Everything else is listed in MjcfExport::unsupported and in a comment at
/// the top of the file, never dropped silently.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "snakesim/model/model.hpp"

namespace snakesim {

struct Data;
class System;
struct Scenario;

/// A solid box in the plane of motion (a rectangular terrain polygon).
struct MjcfBox {
  Vec2 center = Vec2::Zero();     ///< m, plane coordinates
  Vec2 half_size = Vec2::Zero();  ///< m, along the box's own axes
  double angle = 0.0;             ///< rad, box x axis against the plane's x
};

/// What the MJCF adds to a Model: contact geometry, friction, fluid, springs,
/// integrator, initial state, and the features it leaves out.
struct MjcfOptions {
  std::string name = "snakesim";            ///< model name
  double timestep = 1e-4;                   ///< s
  enum class Integrator { kEuler, kRK4 };   ///< MuJoCo's Euler is semi-implicit
  Integrator integrator = Integrator::kRK4;
  /// Capsule radius per link (m), one value for all or one per link. Sets no
  /// mass; it is the contact and fluid geometry.
  std::vector<double> radius = {0.01};

  // ---- ground friction in the horizontal plane ---------------------------
  bool floor = false;                       ///< floor plane, pairs and the base_z slide
  double mu_t = 0.0;                        ///< friction along the link (pair friction[0])
  double mu_n = 0.0;                        ///< friction across the link (pair friction[1])

  // ---- terrain (paper 000) -----------------------------------------------
  std::vector<MjcfBox> boxes;               ///< solid boxes in the plane
  double terrain_mu = 0.0;                  ///< pair friction with the boxes
  /// Contact geometry against the boxes: spheres of `point_radius` at the
  /// tail tip and at each link's centre and distal end (paper 000's 2N+1
  /// points) instead of the capsules.
  bool contact_points = false;
  double point_radius = 1e-3;               ///< m

  // ---- water --------------------------------------------------------------
  bool fluid = false;                       ///< MuJoCo's inertia-box fluid model
  double density = 1000.0;                  ///< kg/m^3
  double viscosity = 0.0009;                ///< Pa s
  Vec2 current = Vec2::Zero();              ///< m/s in the plane (MuJoCo's wind)

  // ---- actuators ------------------------------------------------------------
  /// Series elastic springs per joint (N m/rad, N m s/rad): empty, one for
  /// all, or one per joint; used where the joint has a rotor.
  std::vector<double> spring_stiffness, spring_damping;
  /// Symmetric ctrl limit of every motor (N m); 0 = unlimited.
  double ctrl_limit = 0.0;

  // ---- initial state ----------------------------------------------------------
  /// snakesim's q, v (size nv each) for keyframe "initial"; empty = none.
  Eigen::VectorXd key_q, key_v;

  /// Features of the source that MuJoCo cannot express (one line each).
  std::vector<std::string> unsupported;
};

/// The MJCF text and how its coordinates map to snakesim's.
struct MjcfExport {
  std::string xml;
  /// Everything that is not in the file (the top comment lists the same).
  std::vector<std::string> unsupported;
  /// (nv) MuJoCo joint name of each snakesim dof.
  std::vector<std::string> joint_name;
  /// (nv) qpos = qpos_scale * q and qvel = qpos_scale * v (the gear of a rotor, else 1).
  std::vector<double> qpos_scale;
  /// MuJoCo joint of the vertical slide (floor contact only), else "".
  std::string normal_slide;
};

/// MJCF of `model` with `options`. Writes the rigid bodies only: inertia the
/// environment added (model.inertia_added, paper 001's added mass) is listed
/// as unsupported. Throws std::invalid_argument for a model whose base is
/// not snakesim's slide x, slide y, revolute (buildSnake's), for sizes that
/// do not match, or non-positive radii.
MjcfExport writeMjcf(const Model& model, const MjcfOptions& options);

/// Options from a System: its force elements (GroundFriction,
/// TerrainContact, Hydrodynamics, SeriesElasticSpring; any other is listed as
/// unsupported), controller (torque limit), gait (listed: not in MJCF) and
/// the state in `initial` (keyframe). Sets no integrator or name.
MjcfOptions mjcfOptions(const System& system, const Data& initial);

/// The whole export of a scenario: buildSystem, initialData, mjcfOptions,
/// the scenario's name, integrator and step, then writeMjcf. Throws
/// InputError / std::invalid_argument as buildSystem does.
MjcfExport exportMjcf(const Scenario& scenario);

/// Writes export.xml to `path`. Throws std::runtime_error
/// "cannot write 'PATH': REASON" when the file cannot be opened or written.
void saveMjcf(const MjcfExport& export_, const std::string& path);

}  // namespace snakesim

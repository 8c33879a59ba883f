#pragma once
/// Model: parameters of a planar kinematic tree with a floating base. Never
/// written by the dynamics (MuJoCo mjModel, Pinocchio Model).
///
/// The floating base is three 1-dof joints: a slide along world x, a slide
/// along world y (both carried by massless virtual bodies 0 and 1) and a
/// revolute joint giving the first link's absolute heading. Every other
/// joint is revolute, optionally through a gear ratio (a rotor whose
/// angular rate relative to its carrier is gear * qdot). With every dof a
/// scalar, the ABA, RNEA and CRBA are one loop each over a tree of 1-dof
/// joints, and nq == nv.
#include <string>
#include <vector>

#include "snakesim/schema/schema.hpp"
#include "snakesim/spatial/spatial.hpp"

namespace snakesim {

enum class JointType { kSlideX, kSlideY, kRevolute };

/// Which plane the snake moves in. Horizontal: the XY plane, gravity normal
/// to it only sets the normal load of ground friction. Vertical: the XZ
/// plane (stored as the model's x, y), gravity acts in the plane along -y.
enum class Plane { kHorizontal, kVertical };

/// What a body is: a virtual base body, a link of the snake, or a rotor.
enum class BodyKind { kVirtual, kLink, kRotor };

struct Model {
  // ---- tree (sizes: nbody) -------------------------------------------------
  int nbody = 0;
  int nv = 0;                              ///< dofs == bodies (1 dof each)
  std::vector<int> parent;                 ///< parent body, -1 for the world
  std::vector<JointType> joint_type;
  std::vector<Transform2> X_tree;          ///< joint frame in parent at q = 0
  std::vector<double> gear;                ///< motion subspace scale (1 unless geared)
  std::vector<BodyKind> body_kind;
  std::vector<std::string> body_name;

  // ---- inertia (sizes: nbody) ----------------------------------------------
  std::vector<double> mass;                ///< kg
  std::vector<Vec2> com;                   ///< centre of mass in body frame, m
  std::vector<double> inertia_com;         ///< rotational inertia about the CoM, kg m^2
  std::vector<Mat3> inertia;               ///< rigid spatial inertia at body origin
  /// Inertia added by the environment (added mass of water, paper 001 eq 6),
  /// in body coordinates at the body origin. It enters M exactly; the velocity
  /// product it implies is the force law's job (see dynamics/aba.hpp).
  std::vector<Mat3> inertia_added;

  // ---- links of the snake (sizes: nlink) -----------------------------------
  int nlink = 0;
  std::vector<int> link_body;              ///< body index of link i (0 = tail)
  std::vector<double> link_length;         ///< m
  /// The joint between link i and link i+1 (size nlink-1): its dof index.
  std::vector<int> joint_dof;
  /// Rotors (series elastic actuators): body and dof of the rotor of joint i,
  /// -1 where the joint has none (size nlink-1).
  std::vector<int> rotor_dof;

  // ---- environment constants -----------------------------------------------
  Plane plane = Plane::kHorizontal;
  double g = 9.81;                         ///< magnitude of gravity, m/s^2
  /// Gravity in the plane of motion (m/s^2): zero for a horizontal plane.
  Vec2 gravity = Vec2::Zero();

  // ---- sizes set when a System compiles the model --------------------------
  /// Number of first-order states (force laws, then the controller) in data.act.
  int na = 0;
  /// Number of event-updated states of force elements in data.memory (not
  /// integrated: e.g. the terrain face a contact point entered through).
  int nmemory = 0;

  int njoint() const { return nlink - 1; }
  /// The dof that the actuator of joint i drives: its rotor (series elastic
  /// actuator) where it has one, else the joint itself.
  int actuatorDof(int i) const { return rotor_dof[i] >= 0 ? rotor_dof[i] : joint_dof[i]; }
  double totalMass() const;
  double totalLength() const;
  /// Throws std::invalid_argument naming the first inconsistent field.
  void validate() const;
};

/// A snake chain described by a few numbers or per-link lists.
struct SnakeParams {
  int links = 16;
  std::vector<double> length = {0.1};      ///< one value for all, or one per link (m)
  std::vector<double> mass = {0.1};        ///< kg
  /// Rotational inertia about the CoM (kg m^2); empty = uniform rod m L^2 / 12.
  std::vector<double> inertia;
  /// CoM distance from the link's proximal joint; empty = L / 2.
  std::vector<double> com_offset;
  Plane plane = Plane::kHorizontal;
  double g = 9.81;
};

/// Scenario keys of the chain (the `robot` map, besides `actuators`).
void describe(Archive& a, SnakeParams& p);

/// Builds the chain: tail link first (its proximal end is the base point),
/// joint i at the distal end of link i. Throws std::invalid_argument on
/// non-physical values.
Model buildSnake(const SnakeParams& p);

/// Adds a rotor body of mass m_r (at the joint) and rotational inertia J_r,
/// spinning at gear * qdot relative to the link it rides on (the proximal link
/// of joint i). Returns its dof. For series elastic actuators (paper 000).
int addRotor(Model& model, int joint, double m_r, double J_r, double gear);

}  // namespace snakesim

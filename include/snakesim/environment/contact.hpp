#pragma once
/// Spring-damper terrain contact with regularised Coulomb friction (paper 000
/// eqs 29-30), mapped to body wrenches through the contact point
/// (STYLE.md sec. 8: a force F at point P of link L is the wrench
/// (p_LoP x F, F) in L).
///
/// Normal law (paper 000 eq 29, sign rederived). The paper writes
/// f_N = max(k z - d z', 0) with z <= 0 in contact, which as printed can never
/// push; with the penetration depth delta = -z >= 0 and its rate
/// delta' = -z' the law is f_N = max(k delta + c delta', 0): the spring
/// pushes out, the damper resists approach and separation, and the max()
/// stops it from ever pulling.
///
/// Tangential law (paper 000 eq 30, regularised): f_T = -mu f_N sat(v_t / v_reg)
/// with sat(s) = s for |s| < 1 and sign(s) otherwise (the linear
/// regularisation of paper 002 eq 15): below the slip speed v_reg friction is
/// viscous with coefficient mu f_N / v_reg, so a body at rest feels no
/// chattering sign() and the right-hand side is Lipschitz for the integrator.
/// It never adds energy: f_T v_t <= 0.
///
/// Candidate points are data, not code paths:
///  - kPoints2N1: paper 000's 2N+1 points (link centres, joints, head and tail
///    tips), each a disc of radius `radius` (0 = the points themselves).
///  - kExact: each link is a capsule (its axis segment with radius `radius`).
///    Against a polygon face the depth is linear along the link, so the
///    deepest points are the link's ends: both ends get a contact when both
///    penetrate (one end only would make a link lying flat jump between its
///    ends). Against a polygon corner the deepest point is the point of the
///    axis closest to the corner, anywhere along the link: a stair edge under
///    the middle of a link is felt (the limitation paper 000 names).
/// Normal, face = nearest (the default): outward normal of the terrain at the
/// closest boundary point: on a side face of a stair it is horizontal, so the
/// force is horizontal; a point pushed past the middle of a corner switches
/// to the other face.
/// Normal, face = entry (paper 000 sec. 2.3: each face has its own frame
/// OX'Z'): a point's penetration is the depth below the face it entered
/// through, delta = radius - Z' (Z' = Terrain::faceDistance), along that
/// face's normal. The face is found when the point comes into contact, as
/// the first face line the segment from its previous position to its
/// current one crosses (Terrain::entryEdge; the nearest edge when there is
/// no previous position or no crossing), and kept while the point stays in
/// contact and below that face's line; the memory lives in data.memory (3
/// values per candidate slot: face, position at the last accepted step),
/// written by TerrainContact::updateMemory after each accepted step; the
/// stages of a step read it and write nothing.
/// Exact mode's corner contacts keep the corner's radial normal.
/// Friction (eq 30, from the contact point's tangential slip, as the paper's
/// "velocity of the point p_k" says) acts at the contact point (default), or,
/// friction_at = com, at the link's centre of mass as the paper's sec. 2.3
/// says ("assuming that these forces will be exerted on the centre of mass
/// of each link", its Q^c through the CoM Jacobian): then it has no moment
/// about the CoM, and, its slip being another point's, its power
/// f_t t.v_CoM is not bounded by 0 (friction can feed energy in).
#include <array>
#include <string>
#include <vector>

#include <optional>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/environment/terrain.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

struct ContactParams {
  enum class Mode { kPoints2N1, kExact };
  enum class Face { kNearest, kEntry };
  enum class FrictionAt { kContactPoint, kCom };
  double k = 350.0;        ///< N/m, paper 000
  double c = 15.0;         ///< N s/m, paper 000 ("d")
  double mu = 0.4;         ///< Coulomb coefficient, paper 000 mu_c
  double v_reg = 2e-3;     ///< m/s, friction regularisation slip speed (paper 000: sign())
  double radius = 0.0;     ///< m, link radius (exact mode needs > 0 for corners)
  Mode mode = Mode::kPoints2N1;
  Face face = Face::kNearest;                            ///< which face's frame measures the depth
  FrictionAt friction_at = FrictionAt::kContactPoint;    ///< where the friction force acts
};

/// paper 000 eqs 29-30 keys (environment.terrain.contact).
void describe(Archive& a, ContactParams& p);

/// environment.terrain of a scenario: flat ground, a stair or step block,
/// any closed polygons, and the contact law (paper 000 sec. 2.3, Fig. 10).
struct TerrainSpec {
  bool enabled = false;              ///< environment.terrain given
  bool flat_ground = true;           ///< ground: flat | none
  double ground_height = 0.0;        ///< m
  struct Stair { double x0 = 0.0, height = 0.06, width = 0.11; };  ///< paper 000: 6 cm x 11 cm
  struct Step { double x0 = 0.0, height = 0.05; };
  std::optional<Stair> stair;
  std::optional<Step> step;
  std::vector<std::vector<Vec2>> polygons;  ///< extra polygons (closed, validated)
  ContactParams contact;
  double max_initial_depth = 1e-3;   ///< m, deepest penetration a run may start with (scenario/initial_check)
};
void describe(Archive& a, TerrainSpec& t);
/// Every polygon of the terrain: the ground, the stair, the step, then the extra ones.
std::vector<std::vector<Vec2>> terrainPolygons(const TerrainSpec& t);

/// One active contact, world coordinates. Filled by findContacts (no default
/// initialisers, so a ContactSet on the stack costs nothing to make).
struct ContactPoint {
  int link;          ///< link index (0 = tail)
  Vec2 p_W;          ///< contact point on the link surface (m)
  Vec2 p_L;          ///< the same point in link coordinates (m)
  Vec2 normal_W;     ///< terrain outward normal
  double depth;      ///< penetration delta > 0 (m)
  double depth_rate; ///< delta' (m/s), > 0 approaching
  Vec2 v_W;          ///< velocity of the link's material point (m/s)
  Vec2 p_t_L;        ///< where the friction acts, link coordinates: p_L, or the link's CoM (m)
  int face;          ///< the polygon edge whose frame gives normal and depth (-1: a corner)
  double f_n;        ///< normal force >= 0 (N)
  double f_t;        ///< tangential force along t = (n_y, -n_x) (N)
  Vec2 F_W;          ///< total force on the link (N)
};

/// Most contacts one evaluation keeps (further ones are dropped and counted).
inline constexpr int kMaxContacts = 96;
/// Contact slots written to the trajectory (contact_<k>_...), k = 0..kContactOutputSlots-1.
inline constexpr int kContactOutputSlots = 8;

struct ContactSet {
  std::array<ContactPoint, kMaxContacts> c;
  int n = 0;
  int dropped = 0;
};

/// paper 000 eq 29 (sign rederived): normal force for depth delta, rate delta'.
double contactNormalForce(double depth, double depth_rate, const ContactParams& p);
/// paper 000 eq 30 regularised: tangential force for slip v_t and normal force f_n.
double contactFrictionForce(double v_t, double f_n, const ContactParams& p);

/// Values of entry-face memory findContacts keeps: 3 per candidate slot
/// (face index or NaN, previous x and y of the point, m), slots
/// 3 nlink npolygons.
int contactMemorySize(const Model& model, const Terrain& terrain);

/// Finds every active contact at data's kinematics (needs forwardKinematics)
/// and evaluates the force laws. Face = entry reads the faces entered from
/// `memory` (contactMemorySize values; nullptr: none known) and, if
/// memory_next is given, writes the updated memory there (it may be the same
/// array). Allocates nothing.
void findContacts(const Model& model, const Data& data, const Terrain& terrain, const ContactParams& p,
                  ContactSet& out, const double* memory = nullptr, double* memory_next = nullptr);

class TerrainContact final : public ForceElement {
 public:
  /// Throws std::invalid_argument for k < 0, c < 0, mu < 0, v_reg <= 0,
  /// radius < 0, or exact mode with radius 0.
  TerrainContact(Terrain terrain, ContactParams params);
  std::string name() const override { return "terrain_contact"; }
  /// Face = entry: contactMemorySize values of data.memory (faces entered).
  int numMemory(const Model& model) const override;
  void initialMemory(const Model& model, double* memory) const override;
  /// Adds the contact wrenches (face = entry: from the faces its data.memory
  /// holds, never writing them).
  void apply(const Model& model, Data& data, int act_offset) const override;
  /// Face = entry: the faces entered and the positions, at the accepted state.
  void updateMemory(const Model& model, Data& data) const override;
  /// contact_count, contact_fn_total_N, contact_fx_total_N, contact_fy_total_N,
  /// then per slot k: contact_<k>_x_m, contact_<k>_y_m, contact_<k>_fx_N,
  /// contact_<k>_fy_N (zeros for unused slots).
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;
  const Terrain& terrain() const { return terrain_; }
  const ContactParams& params() const { return params_; }
  /// Contact elastic energy sum k delta^2 / 2 (J) at data's kinematics.
  double elasticEnergy(const Model& model, const Data& data) const;

 private:
  /// Its entries of data.memory (face = entry), nullptr when it keeps none or data has none.
  const double* memoryOf(const Model& model, const Data& data) const;
  Terrain terrain_;
  ContactParams params_;
};

}  // namespace snakesim

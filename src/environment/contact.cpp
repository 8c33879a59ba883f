#include "snakesim/environment/contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

double contactNormalForce(double depth, double depth_rate, const ContactParams& p) {
  // paper 000 eq 29 with delta = -z: f_N = max(k delta + c delta', 0), never pulls
  return std::max(p.k * depth + p.c * depth_rate, 0.0);
}

double contactFrictionForce(double v_t, double f_n, const ContactParams& p) {
  // paper 000 eq 30, sign() regularised linearly below v_reg
  const double s = v_t / p.v_reg;
  const double sat = std::abs(s) < 1.0 ? s : (s > 0.0 ? 1.0 : -1.0);
  return -p.mu * f_n * sat;
}

namespace {

// Adds the contact of the link point on the axis at a_W (link coords a_L)
// with terrain outward normal `normal` and penetration `depth`, if it penetrates.
void addContact(const Model& model, const Data& data, int link, const Vec2& a_W, const Vec2& normal, double depth,
                int face, const ContactParams& p, ContactSet& out) {
  if (!(depth > 0.0)) return;
  if (out.n >= kMaxContacts) {
    ++out.dropped;
    return;
  }
  const int b = model.link_body[link];
  const Transform2& X = data.X_world[b];
  ContactPoint& c = out.c[out.n++];
  c.link = link;
  c.face = face;
  c.normal_W = normal;
  c.depth = depth;
  // the material point of the link surface nearest the terrain
  c.p_W = a_W - p.radius * normal;
  c.p_L = X.rotateInverse(c.p_W - X.r);
  // its velocity: v_o + w x p in link axes, then world axes
  const Vec3& V = data.V[b];
  c.v_W = X.rotate(Vec2(V[1] - V[0] * c.p_L.y(), V[2] + V[0] * c.p_L.x()));
  c.depth_rate = -normal.dot(c.v_W);
  // paper 000 eqs 29-30 in the terrain's (normal, tangent) frame, then world axes
  const Vec2 t(normal.y(), -normal.x());
  c.f_n = contactNormalForce(c.depth, c.depth_rate, p);
  // paper 000 eq 30: the slip is the contact point's tangential velocity
  c.f_t = contactFrictionForce(t.dot(c.v_W), c.f_n, p);
  // it acts there, or (paper 000 sec. 2.3, "exerted on the centre of mass of each link") at the link's CoM
  c.p_t_L = p.friction_at == ContactParams::FrictionAt::kContactPoint ? c.p_L : model.com[b];
  c.F_W = c.f_n * normal + c.f_t * t;
}

// face = nearest: the normal and depth of the closest boundary point
void addNearest(const Model& model, const Data& data, int link, const Vec2& a_W, const BoundaryPoint& bp,
                const ContactParams& p, ContactSet& out) {
  addContact(model, data, link, a_W, bp.normal, p.radius - bp.signed_distance, bp.edge, p, out);
}

constexpr int kMemoryPerSlot = 3;  // face index (NaN: none), previous x, previous y
constexpr int kSlotsPerLink = 3;   // tail end A, centre, head end B

int slotOf(int link, int which, int polygon, int npolygon) { return (link * kSlotsPerLink + which) * npolygon + polygon; }

// face = entry (paper 000 sec. 2.3, each face its own frame OX'Z'): the
// depth below the face the point entered through, remembered in its slot
void addEntry(const Model& model, const Data& data, const Terrain& terrain, int k, int link, int slot,
              const Vec2& a_W, const ContactParams& p, const double* memory, double* memory_next, ContactSet& out) {
  const BoundaryPoint bp = terrain.closest(k, a_W);
  const bool touching = p.radius - bp.signed_distance > 0.0;
  int face = -1;
  Vec2 prev(std::nan(""), std::nan(""));
  if (memory) {
    const double* m = memory + kMemoryPerSlot * slot;
    if (std::isfinite(m[0])) face = static_cast<int>(m[0]);
    prev = Vec2(m[1], m[2]);
  }
  if (!touching) {
    face = -1;
  } else {
    // a point that has left its face's half-plane loses that face's frame
    if (face >= 0 && !(p.radius - terrain.faceDistance(k, face, a_W) > 0.0)) face = -1;
    // coming into contact: the face the path from the previous position crossed, else the nearest edge
    if (face < 0) {
      face = terrain.entryEdge(k, prev, a_W, p.radius);
      if (face < 0 || !(p.radius - terrain.faceDistance(k, face, a_W) > 0.0)) face = bp.edge;
    }
  }
  if (memory_next) {
    double* m = memory_next + kMemoryPerSlot * slot;
    m[0] = face >= 0 ? static_cast<double>(face) : std::nan("");
    m[1] = a_W.x();
    m[2] = a_W.y();
  }
  if (face < 0) return;
  // paper 000 eq 29's depth delta = -Z' in the entered face's frame
  addContact(model, data, link, a_W, terrain.polygons()[k].edge_normal[face],
             p.radius - terrain.faceDistance(k, face, a_W), face, p, out);
}

// a slot out of reach of its polygon: no face, its position remembered
void forgetSlot(int slot, const Vec2& a_W, double* memory_next) {
  if (!memory_next) return;
  double* m = memory_next + kMemoryPerSlot * slot;
  m[0] = std::nan("");
  m[1] = a_W.x();
  m[2] = a_W.y();
}

bool boxesOverlap(const Vec2& lo1, const Vec2& hi1, const Vec2& lo2, const Vec2& hi2) {
  return lo1.x() <= hi2.x() && lo2.x() <= hi1.x() && lo1.y() <= hi2.y() && lo2.y() <= hi1.y();
}

}  // namespace

int contactMemorySize(const Model& model, const Terrain& terrain) {
  return kMemoryPerSlot * kSlotsPerLink * model.nlink * static_cast<int>(terrain.polygons().size());
}

void findContacts(const Model& model, const Data& data, const Terrain& terrain, const ContactParams& p,
                  ContactSet& out, const double* memory, double* memory_next) {
  out.n = 0;
  out.dropped = 0;
  const int np = static_cast<int>(terrain.polygons().size());
  const Vec2 pad(p.radius, p.radius);
  const bool entry = p.face == ContactParams::Face::kEntry;
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    const double L = model.link_length[i];
    const Transform2& X = data.X_world[b];
    const Vec2 A = X.r;                                // proximal joint (tail side)
    const Vec2 B = X.transformPoint(Vec2(L, 0.0));     // distal end
    const Vec2 mid = 0.5 * (A + B);
    const Vec2 lo = A.cwiseMin(B) - pad, hi = A.cwiseMax(B) + pad;
    const Vec2* ends[kSlotsPerLink] = {&A, &mid, &B};
    for (int k = 0; k < np; ++k) {
      const TerrainPolygon& P = terrain.polygons()[k];
      if (!boxesOverlap(lo, hi, P.box_min, P.box_max)) {
        if (entry)
          for (int w = 0; w < kSlotsPerLink; ++w) forgetSlot(slotOf(i, w, k, np), *ends[w], memory_next);
        continue;
      }
      // the candidate points of the mode: (slot, point)
      auto point = [&](int w) {
        const Vec2& a_W = *ends[w];
        if (entry) addEntry(model, data, terrain, k, i, slotOf(i, w, k, np), a_W, p, memory, memory_next, out);
        else addNearest(model, data, i, a_W, terrain.closest(k, a_W), p, out);
      };
      if (p.mode == ContactParams::Mode::kPoints2N1) {
        // paper 000: link centre and distal joint (head tip for the last link), plus the tail tip
        point(1);
        point(2);
        if (i == 0) point(0);
        continue;
      }
      // exact: faces are deepest at the link's ends
      point(0);
      point(2);
      // corners: the axis point nearest each exposed vertex, inside the link
      const Vec2 AB = B - A;
      constexpr double kEndExclusion = 1e-9;
      for (size_t v = 0; v < P.vertices.size(); ++v) {
        if (!P.vertex_exposed[v]) continue;
        const Vec2& Vx = P.vertices[v];
        const double t = (Vx - A).dot(AB) / AB.squaredNorm();
        if (t <= kEndExclusion || t >= 1.0 - kEndExclusion) continue;
        const Vec2 C = A + t * AB;
        if ((C - Vx).squaredNorm() > 4.0 * p.radius * p.radius) continue;
        const BoundaryPoint bp = terrain.closest(k, C);
        // a corner contact only where the corner itself is the nearest terrain
        constexpr double kSameVertex = 1e-9;
        if ((bp.point - Vx).norm() > kSameVertex) continue;
        addContact(model, data, i, C, bp.normal, p.radius - bp.signed_distance, -1, p, out);
      }
    }
  }
}

TerrainContact::TerrainContact(Terrain terrain, ContactParams params)
    : terrain_(std::move(terrain)), params_(params) {
  if (params_.k < 0.0) throw std::invalid_argument(fmt::format("contact: stiffness k must be >= 0, got {}", params_.k));
  if (params_.c < 0.0) throw std::invalid_argument(fmt::format("contact: damping d must be >= 0, got {}", params_.c));
  if (params_.mu < 0.0) throw std::invalid_argument(fmt::format("contact: friction mu must be >= 0, got {}", params_.mu));
  if (!(params_.v_reg > 0.0))
    throw std::invalid_argument(fmt::format("contact: friction regularisation v_reg must be > 0, got {}", params_.v_reg));
  if (params_.radius < 0.0) throw std::invalid_argument(fmt::format("contact: radius must be >= 0, got {}", params_.radius));
  if (params_.mode == ContactParams::Mode::kExact && !(params_.radius > 0.0))
    throw std::invalid_argument("contact: exact mode needs a link radius > 0");
}

int TerrainContact::numMemory(const Model& model) const {
  return params_.face == ContactParams::Face::kEntry ? contactMemorySize(model, terrain_) : 0;
}

void TerrainContact::initialMemory(const Model& model, double* memory) const {
  // no face entered and no previous position yet
  for (int j = 0; j < numMemory(model); ++j) memory[j] = std::nan("");
}

const double* TerrainContact::memoryOf(const Model& model, const Data& data) const {
  const int n = numMemory(model);
  if (n == 0 || data.memory.size() < memoryOffset() + n) return nullptr;
  return data.memory.data() + memoryOffset();
}

void TerrainContact::apply(const Model& model, Data& data, int /*act_offset*/) const {
  ContactSet cs;
  // face = entry: the faces entered by the last accepted step, read only (updateMemory writes them)
  findContacts(model, data, terrain_, params_, cs, memoryOf(model, data));
  for (int j = 0; j < cs.n; ++j) {
    const ContactPoint& c = cs.c[j];
    const int b = model.link_body[c.link];
    // force at a point as a wrench at the link origin, link axes
    const Vec2 F_L = data.X_world[b].rotateInverse(c.F_W);
    if (params_.friction_at == ContactParams::FrictionAt::kContactPoint) {
      data.f_ext[b] += wrenchAtOrigin(c.p_L, F_L);
      continue;
    }
    // friction at the CoM: the normal part at the contact point, the tangential part at the CoM
    const Vec2 n_L = data.X_world[b].rotateInverse(c.f_n * c.normal_W);
    data.f_ext[b] += wrenchAtOrigin(c.p_L, n_L) + wrenchAtOrigin(c.p_t_L, F_L - n_L);
  }
}

void TerrainContact::updateMemory(const Model& model, Data& data) const {
  if (!memoryOf(model, data)) return;
  double* mem = data.memory.data() + memoryOffset();
  ContactSet cs;
  // the faces entered at the accepted state, and its positions, for the next step
  findContacts(model, data, terrain_, params_, cs, mem, mem);
}

void TerrainContact::outputColumns(const Model& /*model*/, std::vector<std::string>& names) const {
  names.push_back("contact_count");
  names.push_back("contact_fn_total_N");
  names.push_back("contact_fx_total_N");
  names.push_back("contact_fy_total_N");
  for (int k = 0; k < kContactOutputSlots; ++k) {
    names.push_back(fmt::format("contact_{}_x_m", k));
    names.push_back(fmt::format("contact_{}_y_m", k));
    names.push_back(fmt::format("contact_{}_fx_N", k));
    names.push_back(fmt::format("contact_{}_fy_N", k));
  }
}

void TerrainContact::outputValues(const Model& model, const Data& data, int /*act_offset*/,
                                  std::vector<double>& out) const {
  ContactSet cs;
  findContacts(model, data, terrain_, params_, cs, memoryOf(model, data));
  double fn = 0.0;
  Vec2 F = Vec2::Zero();
  for (int j = 0; j < cs.n; ++j) {
    fn += cs.c[j].f_n;
    F += cs.c[j].F_W;
  }
  out.push_back(cs.n);
  out.push_back(fn);
  out.push_back(F.x());
  out.push_back(F.y());
  for (int k = 0; k < kContactOutputSlots; ++k) {
    if (k < cs.n) {
      out.push_back(cs.c[k].p_W.x());
      out.push_back(cs.c[k].p_W.y());
      out.push_back(cs.c[k].F_W.x());
      out.push_back(cs.c[k].F_W.y());
    } else {
      for (int z = 0; z < 4; ++z) out.push_back(0.0);
    }
  }
}

double TerrainContact::elasticEnergy(const Model& model, const Data& data) const {
  ContactSet cs;
  findContacts(model, data, terrain_, params_, cs, memoryOf(model, data));
  double E = 0.0;
  for (int j = 0; j < cs.n; ++j) E += 0.5 * params_.k * cs.c[j].depth * cs.c[j].depth;
  return E;
}

void describe(Archive& a, ContactParams& p) {
  a.number("k", p.k, Bound::kNonNegative, {"N/m", "contact stiffness (paper 000: 350)", "paper 000 eq 29"});
  a.number("d", p.c, Bound::kNonNegative, {"N s/m", "contact damping (paper 000: 15)", "paper 000 eq 29"});
  a.number("mu", p.mu, Bound::kNonNegative, {"", "Coulomb coefficient mu_c (paper 000: 0.4)", "paper 000 eq 30"});
  a.number("v_reg", p.v_reg, Bound::kPositive,
           {"m/s", "slip speed below which friction is viscous (regularised sign; paper 000: sign())", "paper 000 eq 30"});
  enumeration(a, "mode", p.mode,
              {{"points_2n1", ContactParams::Mode::kPoints2N1}, {"exact", ContactParams::Mode::kExact}},
              {"", "points_2n1: paper 000's 2N+1 candidate points; exact: each link a capsule", "paper 000 sec. 2.3"});
  enumeration(a, "face", p.face, {{"nearest", ContactParams::Face::kNearest}, {"entry", ContactParams::Face::kEntry}},
              {"", "nearest: depth and normal from the closest face; entry: from the face the point entered through "
                   "(each face its own frame OX'Z', tracked from the previous step)", "paper 000 sec. 2.3"});
  enumeration(a, "friction_at", p.friction_at,
              {{"contact_point", ContactParams::FrictionAt::kContactPoint}, {"com", ContactParams::FrictionAt::kCom}},
              {"", "contact_point: eq 30's friction acts at the contact point; com: the same force acts on the link's "
                   "centre of mass (no moment about it)", "paper 000 sec. 2.3"});
  if (p.mode == ContactParams::Mode::kExact && p.radius == 0.0) p.radius = 0.01;
  a.number("radius", p.radius, Bound::kNonNegative,
           {"m", "link radius (exact mode: > 0, default 0.01; points: disc radius, default 0)", ""});
  if (p.mode == ContactParams::Mode::kExact && !(p.radius > 0.0))
    a.fail("radius", "exact contact models each link as a capsule: radius must be > 0 m");
}

void describe(Archive& a, TerrainSpec& t) {
  std::string ground = t.flat_ground ? "flat" : "none";
  a.choice("ground", ground, {"flat", "none"}, {"", "flat: the surface y = ground_height; none: no ground", ""});
  t.flat_ground = ground == "flat";
  a.number("ground_height", t.ground_height, Bound::kAny, {"m", "height of the flat ground", ""});
  bool has_stair = t.stair.has_value(), has_step = t.step.has_value();
  TerrainSpec::Stair stair = t.stair.value_or(TerrainSpec::Stair{});
  TerrainSpec::Step step = t.step.value_or(TerrainSpec::Step{});
  a.section("stair", [&](Archive& s) {
    s.number("x0", stair.x0, Bound::kAny, {"m", "front face of the block", "paper 000 Fig. 10"});
    s.number("height", stair.height, Bound::kPositive, {"m", "block height (paper 000: 0.06)", "paper 000 Fig. 10"});
    s.number("width", stair.width, Bound::kPositive, {"m", "block width (paper 000: 0.11)", "paper 000 Fig. 10"});
  }, {"", "a stair-type block on the ground (paper 000)", ""}, &has_stair);
  a.section("step", [&](Archive& s) {
    s.number("x0", step.x0, Bound::kAny, {"m", "where the ground steps up", ""});
    s.number("height", step.height, Bound::kPositive, {"m", "step height", ""});
  }, {"", "a step up: the ground at height from x0 on", ""}, &has_step);
  t.stair = has_stair ? std::optional<TerrainSpec::Stair>(stair) : std::nullopt;
  t.step = has_step ? std::optional<TerrainSpec::Step>(step) : std::nullopt;
  a.polygons("polygons", t.polygons, {"m", "closed polygons [[x, y], ...] (the last vertex repeats the first)", ""});
  a.section("contact", [&](Archive& c) { describe(c, t.contact); },
            {"", "spring-damper contact with regularised Coulomb friction", "paper 000 eqs 29-30"});
  a.number("max_initial_depth", t.max_initial_depth, Bound::kNonNegative,
           {"m", "deepest the robot may start inside the terrain (along its links' centre lines, less the contact "
                 "radius); a deeper start is refused",
            ""});
  // the whole terrain must be valid polygons
  try {
    Terrain check(terrainPolygons(t));
  } catch (const std::invalid_argument& e) {
    a.fail(a.has("polygons") ? "polygons" : "stair", e.what());
  }
}

std::vector<std::vector<Vec2>> terrainPolygons(const TerrainSpec& t) {
  std::vector<std::vector<Vec2>> polys;
  const double h0 = t.ground_height;
  if (t.flat_ground) polys.push_back(flatGroundPolygon(h0));
  if (t.stair) {
    polys.push_back(stairPolygon(t.stair->x0, h0 + t.stair->height, t.stair->width, h0 + 0.05));
    // the block's base sits below the ground surface (buried corners)
    polys.back()[0].y() = polys.back()[1].y() = h0 - 0.05;
  }
  if (t.step) {
    auto P = stepPolygon(t.step->x0, h0 + t.step->height);
    P[0].y() = P[1].y() = h0 - 1.0;
    polys.push_back(P);
  }
  for (const auto& P : t.polygons) polys.push_back(P);
  return polys;
}

}  // namespace snakesim

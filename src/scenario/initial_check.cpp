// The initial state a run may start from: not inside the terrain, no two
// non-adjacent links crossing (scenario.hpp checkInitialState).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/terrain.hpp"
#include "snakesim/metrics/self_intersection.hpp"
#include "snakesim/scenario/scenario.hpp"

namespace snakesim {

namespace {

// Points tested along each link's centre line besides the projections of
// the polygons' vertices: the depth between two of them is off by at most
// the link length / kSamplesPerLink times the face's slope.
constexpr int kSamplesPerLink = 32;

// A piece of a polygon's edge that no other polygon covers: the terrain's
// outer boundary (the stair's base and the ground under it are buried).
struct Piece {
  Vec2 a, b;       // ends (m)
  int polygon;     // terrainPolygons' index
  Vec2 normal;     // outward unit normal of its edge
};

// Parameter s in (0, 1) where segment p0-p1 crosses segment q0-q1, or -1.
double crossing(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  const Vec2 r = p1 - p0, d = q1 - q0;
  const double den = r.x() * d.y() - r.y() * d.x();
  if (std::abs(den) < 1e-15) return -1.0;  // parallel (an overlap is split by the other edges' ends)
  const Vec2 w = q0 - p0;
  const double s = (w.x() * d.y() - w.y() * d.x()) / den, u = (w.x() * r.y() - w.y() * r.x()) / den;
  return s > 0.0 && s < 1.0 && u >= 0.0 && u <= 1.0 ? s : -1.0;
}

bool insideOther(const Terrain& t, int k, const Vec2& x) {
  for (int j = 0; j < static_cast<int>(t.polygons().size()); ++j)
    if (j != k && t.inside(j, x)) return true;
  return false;
}

// Every edge cut where other polygons' edges cross it; the cuts whose middle
// lies inside another polygon are buried and left out.
std::vector<Piece> exposedBoundary(const Terrain& t) {
  std::vector<Piece> pieces;
  const int np = static_cast<int>(t.polygons().size());
  for (int k = 0; k < np; ++k) {
    const TerrainPolygon& P = t.polygons()[k];
    const int nv = static_cast<int>(P.vertices.size());
    for (int e = 0; e < nv; ++e) {
      const Vec2 A = P.vertices[e], B = P.vertices[(e + 1) % nv];
      std::vector<double> cuts = {0.0, 1.0};
      for (int j = 0; j < np; ++j) {
        if (j == k) continue;
        const auto& Q = t.polygons()[j].vertices;
        for (size_t f = 0; f < Q.size(); ++f)
          if (const double s = crossing(A, B, Q[f], Q[(f + 1) % Q.size()]); s > 0.0) cuts.push_back(s);
      }
      std::sort(cuts.begin(), cuts.end());
      for (size_t c = 0; c + 1 < cuts.size(); ++c) {
        const double s0 = cuts[c], s1 = cuts[c + 1];
        if (s1 - s0 < 1e-12) continue;
        if (insideOther(t, k, A + 0.5 * (s0 + s1) * (B - A))) continue;
        pieces.push_back({A + s0 * (B - A), A + s1 * (B - A), k, P.edge_normal[e]});
      }
    }
  }
  return pieces;
}

// The deepest point found so far.
struct Deepest {
  double depth = -INFINITY;  // m, contact radius plus the distance inside the terrain
  int link = -1;
  Vec2 point = Vec2::Zero();
  const Piece* face = nullptr;  // the exposed boundary piece nearest to it
  Vec2 nearest = Vec2::Zero();  // the point of that piece nearest to it
  bool corner = false;          // nearest is an end of its piece: a corner of the terrain
  int polygon = -1;             // the polygon it is in (the last of several), else the nearest piece's
};

// The polygons in terrainPolygons' order: their names and the keys that place them.
struct PolygonName {
  std::string name;
  std::string key;
};
std::vector<PolygonName> polygonNames(const TerrainSpec& t) {
  std::vector<PolygonName> names;
  if (t.flat_ground)
    names.push_back({fmt::format("the ground (y = {} m)", t.ground_height), "environment.terrain.ground_height"});
  if (t.stair) names.push_back({"the stair", "environment.terrain.stair"});
  if (t.step) names.push_back({"the step", "environment.terrain.step"});
  for (size_t j = 0; j < t.polygons.size(); ++j)
    names.push_back({fmt::format("polygon {} of environment.terrain.polygons", j + 1), "environment.terrain.polygons"});
  return names;
}

// "a face facing -x at x = 0.47 m": the free surface nearest a point, by its outward normal.
std::string faceText(const Deepest& d) {
  if (d.corner) return fmt::format("the corner at ({:.4g}, {:.4g}) m", d.nearest.x(), d.nearest.y());
  constexpr double kAxis = 0.999;  // cosine within which a face counts as axis-aligned
  const Vec2& n = d.face->normal;
  if (n.x() < -kAxis) return fmt::format("a face facing -x at x = {:.4g} m", d.nearest.x());
  if (n.x() > kAxis) return fmt::format("a face facing +x at x = {:.4g} m", d.nearest.x());
  if (n.y() > kAxis) return fmt::format("the top at y = {:.4g} m", d.nearest.y());
  if (n.y() < -kAxis) return fmt::format("the underside at y = {:.4g} m", d.nearest.y());
  return fmt::format("the face with outward normal ({:.3f}, {:.3f}) at ({:.4g}, {:.4g}) m", n.x(), n.y(),
                     d.nearest.x(), d.nearest.y());
}

// Of the keys that place two things, the one to blame: the last --set that
// names one of them, else the first given in the file, else the first.
std::string blame(const KeySource& src, const std::vector<std::string>& keys) {
  for (auto it = src.overrides.rbegin(); it != src.overrides.rend(); ++it)
    for (const auto& k : keys)
      if (k == it->key || k.rfind(it->key + ".", 0) == 0 || it->key.rfind(k + ".", 0) == 0) return k;
  for (const auto& k : keys)
    if (src.given(k)) return k;
  return keys.front();
}

}  // namespace

void checkInitialState(const Scenario& sc, const System& system, const Data& data) {
  const Model& model = system.model();
  Data d = data;
  forwardKinematics(model, d);
  // link centre lines: link i from its proximal joint to its distal end (world, m)
  std::vector<Vec2> chain;
  chainPoints(model, d, chain);

  // the deepest point of any link's centre line inside the terrain (the union of its polygons)
  if (sc.terrain.enabled) {
    const Terrain terrain(terrainPolygons(sc.terrain));
    const std::vector<Piece> boundary = exposedBoundary(terrain);
    const double radius = sc.terrain.contact.radius;
    const int np = static_cast<int>(terrain.polygons().size());
    Deepest deepest;
    int links_in = 0;
    for (int i = 0; i < model.nlink; ++i) {
      const Vec2 A = chain[i], B = chain[i + 1];
      const Vec2 AB = B - A;
      bool in = false;
      auto test = [&](double s) {
        const Vec2 x = A + s * AB;
        // distance to the outer boundary, and its nearest piece
        Deepest here;
        double dist = INFINITY;
        for (const Piece& pc : boundary) {
          const Vec2 ab = pc.b - pc.a;
          const double u = std::clamp((x - pc.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          const Vec2 c = pc.a + u * ab;
          // (a tie goes to the later polygon: a block on the ground before the ground)
          if (const double dd = (x - c).norm(); dd < dist - 1e-12 || (dd <= dist + 1e-12 && here.face &&
                                                                       pc.polygon > here.face->polygon)) {
            dist = std::min(dist, dd);
            here.face = &pc;
            here.nearest = c;
            // (within round-off of an end: the cut points are computed)
            constexpr double kAtEnd = 1e-9;  // m
            here.corner = u * ab.norm() < kAtEnd || (1.0 - u) * ab.norm() < kAtEnd;
          }
        }
        int contain = -1;
        for (int k = 0; k < np; ++k)
          if (terrain.inside(k, x)) contain = k;
        const bool inside = contain >= 0;
        here.polygon = inside ? contain : here.face ? here.face->polygon : -1;
        // depth: the capsule's radius plus the distance inside (minus the distance outside)
        here.depth = radius + (inside ? dist : -dist);
        here.link = i;
        here.point = x;
        if (here.depth > sc.terrain.max_initial_depth) in = true;
        if (here.face && here.depth > deepest.depth) deepest = here;
      };
      for (int j = 0; j <= kSamplesPerLink; ++j) test(static_cast<double>(j) / kSamplesPerLink);
      // the boundary's vertices projected on the link (a corner under a link's middle)
      for (const Piece& pc : boundary)
        for (const Vec2& v : {pc.a, pc.b}) {
          const double s = AB.squaredNorm() > 0.0 ? (v - A).dot(AB) / AB.squaredNorm() : 0.0;
          if (s > 0.0 && s < 1.0) test(s);
        }
      if (in) ++links_in;
    }
    if (deepest.face && deepest.depth > sc.terrain.max_initial_depth) {
      const PolygonName where = polygonNames(sc.terrain).at(deepest.polygon);
      const std::string key = blame(sc.source, {where.key, "initial.pose", "robot.link_length"});
      sc.source.fail(
          key, fmt::format("at t = 0 link {}{} starts {:.3g} mm inside {} (deepest at x = {:.4g} m, y = {:.4g} m, "
                           "{} m from the nearest free surface, {}; contact radius {} m), deeper than environment.terrain.max_initial_depth ({} mm): the run "
                           "would start with a contact force it did not earn. Move the robot (initial.pose, "
                           "robot.link_length) or the terrain ({})",
                           deepest.link + 1, links_in > 1 ? fmt::format(" (and {} more)", links_in - 1) : "",
                           1e3 * deepest.depth, where.name, deepest.point.x(), deepest.point.y(),
                           fmt::format("{:.4g}", (deepest.point - deepest.nearest).norm()), faceText(deepest), radius,
                           1e3 * sc.terrain.max_initial_depth, where.key));
    }
  }

  // two non-adjacent links that cross (metrics/self_intersection.hpp)
  SelfIntersectionCheck self;
  const auto [i, j] = self.firstCrossingPair(chain);
  if (i >= 0) {
    const std::string key = blame(sc.source, {"initial.joints", "gait", "initial.pose"});
    sc.source.fail(key, fmt::format("at t = 0 links {} and {} cross (their centre lines intersect): the robot starts "
                                    "inside itself. Start straight (initial.joints: straight) or with a smaller gait "
                                    "amplitude (gait)",
                                    i + 1, j + 1));
  }
}

}  // namespace snakesim

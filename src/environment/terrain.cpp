#include "snakesim/environment/terrain.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Proper or touching intersection of segments ab and cd.
bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto onSeg = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return (d1 == 0 && onSeg(a, b, c)) || (d2 == 0 && onSeg(a, b, d)) || (d3 == 0 && onSeg(c, d, a)) ||
         (d4 == 0 && onSeg(c, d, b));
}

}  // namespace

Terrain::Terrain(std::vector<std::vector<Vec2>> polygons) {
  for (size_t k = 0; k < polygons.size(); ++k) {
    std::vector<Vec2> v = polygons[k];
    // a closing vertex equal to the first is accepted
    if (v.size() >= 2 && (v.front() - v.back()).norm() == 0.0) v.pop_back();
    if (v.size() < 3)
      throw std::invalid_argument(fmt::format("terrain polygon {}: needs at least 3 distinct vertices, got {}", k, v.size()));
    const size_t n = v.size();
    for (size_t i = 0; i < n; ++i) {
      if (!v[i].allFinite()) throw std::invalid_argument(fmt::format("terrain polygon {}: vertex {} is not finite", k, i));
      if ((v[i] - v[(i + 1) % n]).norm() == 0.0)
        throw std::invalid_argument(fmt::format("terrain polygon {}: vertices {} and {} coincide", k, i, (i + 1) % n));
    }
    // non-adjacent edges must not meet (simple polygon)
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;
        if (segmentsIntersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
          throw std::invalid_argument(
              fmt::format("terrain polygon {}: self-intersects (edge {}-{} crosses edge {}-{})", k, i, (i + 1) % n, j,
                          (j + 1) % n));
      }
    // signed area (shoelace); store counter-clockwise
    double area2 = 0.0;
    for (size_t i = 0; i < n; ++i) area2 += cross2(v[i], v[(i + 1) % n]);
    if (std::abs(area2) < 1e-14) throw std::invalid_argument(fmt::format("terrain polygon {}: zero area", k));
    if (area2 < 0) std::reverse(v.begin(), v.end());
    TerrainPolygon P;
    P.vertices = v;
    P.box_min = v[0];
    P.box_max = v[0];
    for (size_t i = 0; i < n; ++i) {
      const Vec2 d = (v[(i + 1) % n] - v[i]).normalized();
      // CCW: the outward normal is the edge direction turned clockwise
      P.edge_normal.push_back(Vec2(d.y(), -d.x()));
      P.box_min = P.box_min.cwiseMin(v[i]);
      P.box_max = P.box_max.cwiseMax(v[i]);
    }
    P.vertex_exposed.assign(n, 1);
    polygons_.push_back(std::move(P));
  }
  // a vertex inside or on another polygon is not a corner of the terrain
  constexpr double kOnBoundary = 1e-9;
  for (size_t k = 0; k < polygons_.size(); ++k)
    for (size_t i = 0; i < polygons_[k].vertices.size(); ++i)
      for (size_t o = 0; o < polygons_.size(); ++o) {
        if (o == k) continue;
        const BoundaryPoint b = closest(static_cast<int>(o), polygons_[k].vertices[i]);
        if (b.signed_distance < kOnBoundary) polygons_[k].vertex_exposed[i] = 0;
      }
}

std::vector<std::vector<Vec2>> Terrain::polygonVertices() const {
  std::vector<std::vector<Vec2>> out;
  for (const auto& P : polygons_) out.push_back(P.vertices);
  return out;
}

bool Terrain::inside(int k, const Vec2& x) const {
  const auto& v = polygons_[k].vertices;
  const size_t n = v.size();
  bool in = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    // crossing number along +x
    if ((v[i].y() > x.y()) != (v[j].y() > x.y())) {
      const double xc = v[j].x() + (x.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (x.x() < xc) in = !in;
    }
  }
  return in;
}

BoundaryPoint Terrain::closest(int k, const Vec2& x) const {
  const TerrainPolygon& P = polygons_[k];
  const size_t n = P.vertices.size();
  BoundaryPoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = P.vertices[i];
    const Vec2& b = P.vertices[(i + 1) % n];
    const Vec2 ab = b - a;
    // closest point on edge i: a + t (b - a), t clamped to [0, 1]
    const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec2 q = a + t * ab;
    const double d2 = (x - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.point = q;
      best.vertex = t <= 0.0 ? static_cast<int>(i) : (t >= 1.0 ? static_cast<int>((i + 1) % n) : -1);
      best.normal = P.edge_normal[i];
      best.edge = static_cast<int>(i);
    }
  }
  const bool in = inside(k, x);
  const double dist = std::sqrt(best_d2);
  best.signed_distance = in ? -dist : dist;
  // at a vertex the normal is radial (outward), inside an edge it is the edge normal
  constexpr double kTiny = 1e-12;
  if (best.vertex >= 0 && dist > kTiny) best.normal = (in ? (best.point - x) : (x - best.point)) / dist;
  return best;
}

double Terrain::faceDistance(int k, int e, const Vec2& x) const {
  const TerrainPolygon& P = polygons_[k];
  return P.edge_normal[e].dot(x - P.vertices[e]);
}

int Terrain::entryEdge(int k, const Vec2& from, const Vec2& to, double offset) const {
  if (!from.allFinite()) return -1;
  const TerrainPolygon& P = polygons_[k];
  const size_t n = P.vertices.size();
  int best = -1;
  double best_s = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = P.vertices[i];
    const Vec2 ab = P.vertices[(i + 1) % n] - a;
    // heights above the offset face line at both ends of the segment
    const double h0 = P.edge_normal[i].dot(from - a) - offset;
    const double h1 = P.edge_normal[i].dot(to - a) - offset;
    if (!(h0 >= 0.0 && h1 < 0.0)) continue;
    // where the segment crosses the line, and whether that is on the (widened) edge
    const double s = h0 / (h0 - h1);
    const Vec2 y = from + s * (to - from);
    const double len = ab.norm();
    const double u = (y - a).dot(ab) / len;
    if (u < -offset || u > len + offset) continue;
    if (s < best_s) {
      best_s = s;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<Vec2> flatGroundPolygon(double height, double x_min, double x_max, double depth) {
  return {Vec2(x_min, height - depth), Vec2(x_max, height - depth), Vec2(x_max, height), Vec2(x_min, height)};
}

std::vector<Vec2> stepPolygon(double x0, double h, double x_max, double depth) {
  return {Vec2(x0, -depth), Vec2(x_max, -depth), Vec2(x_max, h), Vec2(x0, h)};
}

std::vector<Vec2> stairPolygon(double x0, double h, double w, double depth) {
  return {Vec2(x0, -depth), Vec2(x0 + w, -depth), Vec2(x0 + w, h), Vec2(x0, h)};
}

}  // namespace snakesim

#pragma once
/// Terrain: solid polygons in the plane of motion (paper 000 sec. "Pedal wave
/// motion on uneven terrain": flat ground plus a stair-type obstacle). In the
/// vertical plane the model's (x, y) are the world's (X, Z). Geometry only:
/// the contact law is in environment/contact.hpp.
#include <string>
#include <vector>

#include "snakesim/spatial/spatial.hpp"

namespace snakesim {

/// One simple (closed, not self-intersecting) polygon, stored counter-clockwise
/// (the constructor reorders). Solid inside.
struct TerrainPolygon {
  std::vector<Vec2> vertices;        ///< CCW, first vertex not repeated (m)
  std::vector<Vec2> edge_normal;     ///< outward unit normal of edge k (vertex k -> k+1)
  std::vector<char> vertex_exposed;  ///< 0 where the vertex lies inside/on another polygon
  Vec2 box_min = Vec2::Zero(), box_max = Vec2::Zero();  ///< bounding box
};

/// Closest point of a polygon's boundary to x, with the signed distance
/// (negative inside) and the outward unit normal there: the edge normal when
/// the closest point is inside an edge, the radial direction at a vertex.
struct BoundaryPoint {
  Vec2 point = Vec2::Zero();
  Vec2 normal = Vec2::UnitY();
  double signed_distance = 0.0;  ///< m, < 0 inside the solid
  int vertex = -1;               ///< the vertex it is at, or -1 (inside an edge)
  int edge = -1;                 ///< the edge the point lies on (vertex k -> k+1; the first of two at a vertex)
};

class Terrain {
 public:
  Terrain() = default;
  /// Throws std::invalid_argument (naming the polygon and vertex) for fewer
  /// than 3 vertices, repeated points, zero area, or self-intersection. A
  /// closing vertex equal to the first is accepted and dropped.
  explicit Terrain(std::vector<std::vector<Vec2>> polygons);

  const std::vector<TerrainPolygon>& polygons() const { return polygons_; }
  bool empty() const { return polygons_.empty(); }
  /// Polygons as given (CCW), for writers and reports.
  std::vector<std::vector<Vec2>> polygonVertices() const;

  /// Closest boundary point of polygon k to x. O(vertices).
  BoundaryPoint closest(int k, const Vec2& x) const;
  /// Whether x is inside polygon k (crossing number).
  bool inside(int k, const Vec2& x) const;
  /// Signed distance of x from the line of edge e of polygon k along that
  /// edge's outward normal (m): the coordinate Z' of the face's own frame
  /// OX'Z' (paper 000 sec. 2.3), < 0 on the solid's side.
  double faceDistance(int k, int e, const Vec2& x) const;
  /// The edge through which the segment from -> to enters polygon k grown
  /// outward by `offset` (m): the first edge line, offset by `offset` along
  /// its normal, that the segment crosses from outside to inside at a point
  /// within the edge (widened by `offset` at each end). -1 when it crosses
  /// none (from already inside, or no finite from). O(vertices).
  int entryEdge(int k, const Vec2& from, const Vec2& to, double offset) const;

 private:
  std::vector<TerrainPolygon> polygons_;
};

/// Flat ground: the surface y = height from x_min to x_max, solid below to
/// height - depth (m).
std::vector<Vec2> flatGroundPolygon(double height = 0.0, double x_min = -50.0, double x_max = 50.0,
                                    double depth = 1.0);
/// A step up of height h at x0 (ground at 0 before, at h after, to x_max).
std::vector<Vec2> stepPolygon(double x0, double h, double x_max = 50.0, double depth = 1.0);
/// A stair-type block (paper 000: 6 cm high, 11 cm wide) on ground level 0,
/// from x0 to x0 + w, height h; its bottom reaches `depth` below the ground so
/// its lower corners are buried in the ground polygon.
std::vector<Vec2> stairPolygon(double x0, double h, double w, double depth = 0.05);

}  // namespace snakesim

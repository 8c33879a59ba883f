#pragma once
/// Self-intersection of the body: two non-adjacent links (|i - j| >= 2)
/// whose centre lines cross. The model has no link radius (the capsule
/// radius of terrain contact belongs to the contact law, not the body), so
/// the test is segment against segment on the links' centre lines: a pair
/// that touches (shares a point, collinear overlap included) counts.
/// Adjacent links always share their joint and are never tested.
///
/// Broad phase: sort and sweep on the links' x extents (O(N log N) plus the
/// pairs whose boxes overlap), then the exact segment test; simulate() runs
/// it at every trajectory row (output rate), not every step.
#include <utility>
#include <vector>

#include "snakesim/model/data.hpp"

namespace snakesim {

/// True when the closed segments [a0, a1] and [b0, b1] (m) share a point.
bool segmentsIntersect(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1);

/// The chain's N + 1 centre-line points (m, world): the tail end of link 1,
/// the N - 1 joints, the head tip. Needs forwardKinematics. points is resized.
void chainPoints(const Model& model, const Data& data, std::vector<Vec2>& points);

/// Counts crossing pairs of a chain given by its points (link i from
/// points[i] to points[i + 1]). Keeps its scratch between calls.
class SelfIntersectionCheck {
 public:
  /// Number of pairs (i, j), j >= i + 2, whose segments share a point.
  int crossingPairs(const std::vector<Vec2>& points);
  /// The crossing pair (i, j), j >= i + 2, smallest in (i, j) order, or (-1, -1) when none.
  std::pair<int, int> firstCrossingPair(const std::vector<Vec2>& points);
  /// The same with the O(N^2) all-pairs loop (the reference the broad phase is tested against).
  static int crossingPairsBruteForce(const std::vector<Vec2>& points);

 private:
  struct Box {
    double x_lo, x_hi, y_lo, y_hi;
    int link;
  };
  std::vector<Box> boxes_;
};

}  // namespace snakesim

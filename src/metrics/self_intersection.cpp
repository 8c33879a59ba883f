#include "snakesim/metrics/self_intersection.hpp"

#include <algorithm>

namespace snakesim {

namespace {

// twice the signed area of (a, b, c): > 0 when c is left of a -> b
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// c on the segment [a, b], given that the three are collinear
bool onSegment(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

}  // namespace

bool segmentsIntersect(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  // the orientation test: each segment's ends lie on both sides of the other's line
  const int d1 = sign(orient(b0, b1, a0)), d2 = sign(orient(b0, b1, a1));
  const int d3 = sign(orient(a0, a1, b0)), d4 = sign(orient(a0, a1, b1));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  // touching or collinear: an end on the other segment
  return (d1 == 0 && onSegment(b0, b1, a0)) || (d2 == 0 && onSegment(b0, b1, a1)) ||
         (d3 == 0 && onSegment(a0, a1, b0)) || (d4 == 0 && onSegment(a0, a1, b1));
}

void chainPoints(const Model& model, const Data& data, std::vector<Vec2>& points) {
  points.resize(model.nlink + 1);
  for (int i = 0; i < model.nlink; ++i) points[i] = data.X_world[model.link_body[i]].r;
  const int head = model.link_body.back();
  points[model.nlink] = data.X_world[head].transformPoint(Vec2(model.link_length.back(), 0.0));
}

int SelfIntersectionCheck::crossingPairs(const std::vector<Vec2>& points) {
  const int n = static_cast<int>(points.size()) - 1;
  if (n < 3) return 0;
  boxes_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Vec2 &a = points[i], &b = points[i + 1];
    boxes_[i] = {std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y()), i};
  }
  std::sort(boxes_.begin(), boxes_.end(), [](const Box& p, const Box& q) { return p.x_lo < q.x_lo; });
  int count = 0;
  for (int k = 0; k < n; ++k) {
    const Box& p = boxes_[k];
    // every later box starts at or right of p's start: stop once one starts past p's end
    for (int m = k + 1; m < n && boxes_[m].x_lo <= p.x_hi; ++m) {
      const Box& q = boxes_[m];
      if (std::abs(p.link - q.link) < 2 || q.y_lo > p.y_hi || p.y_lo > q.y_hi) continue;
      if (segmentsIntersect(points[p.link], points[p.link + 1], points[q.link], points[q.link + 1])) ++count;
    }
  }
  return count;
}

std::pair<int, int> SelfIntersectionCheck::firstCrossingPair(const std::vector<Vec2>& points) {
  std::pair<int, int> first{-1, -1};
  if (crossingPairs(points) == 0) return first;
  // the same sweep as crossingPairs (boxes_ sorted by it), keeping the smallest pair
  const int n = static_cast<int>(boxes_.size());
  for (int k = 0; k < n; ++k) {
    const Box& p = boxes_[k];
    for (int m = k + 1; m < n && boxes_[m].x_lo <= p.x_hi; ++m) {
      const Box& q = boxes_[m];
      if (std::abs(p.link - q.link) < 2 || q.y_lo > p.y_hi || p.y_lo > q.y_hi) continue;
      if (!segmentsIntersect(points[p.link], points[p.link + 1], points[q.link], points[q.link + 1])) continue;
      const std::pair<int, int> pair{std::min(p.link, q.link), std::max(p.link, q.link)};
      if (first.first < 0 || pair < first) first = pair;
    }
  }
  return first;
}

int SelfIntersectionCheck::crossingPairsBruteForce(const std::vector<Vec2>& points) {
  const int n = static_cast<int>(points.size()) - 1;
  int count = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j)
      if (segmentsIntersect(points[i], points[i + 1], points[j], points[j + 1])) ++count;
  return count;
}

}  // namespace snakesim

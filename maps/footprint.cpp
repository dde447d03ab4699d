// SPDX-License-Identifier: Apache-2.0
// Band footprints, padding, wall strips and the cell cover of a convex
// polygon (row by row: the polygon's x-range within each row's strip).
#include "maps/footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace semap::maps {
namespace {

// Appends the points where segment a-b crosses the plane z = zc (strictly
// between its ends).
void AddCrossing(const Vec3& a, const Vec3& b, double zc,
                 std::vector<Vec2>* out) {
  if ((a.z() < zc && b.z() > zc) || (a.z() > zc && b.z() < zc)) {
    const double s = (zc - a.z()) / (b.z() - a.z());
    const Vec3 p = a + s * (b - a);
    out->emplace_back(p.x(), p.y());
  }
}

// The x-range of the convex polygon within the strip y0 <= y <= y1; false
// when they do not meet.
bool StripRange(const std::vector<Vec2>& poly, double y0, double y1,
                double* xmin, double* xmax) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = poly[i];
    Vec2 b = poly[(i + 1) % n];
    if (a.y() > b.y()) std::swap(a, b);
    if (b.y() < y0 || a.y() > y1) continue;
    const double dy = b.y() - a.y();
    const auto x_at = [&](double y) {
      return dy > 0.0 ? a.x() + (b.x() - a.x()) * (y - a.y()) / dy : a.x();
    };
    const double ya = std::max(a.y(), y0);
    const double yb = std::min(b.y(), y1);
    const double xa = dy > 0.0 ? x_at(ya) : std::min(a.x(), b.x());
    const double xb = dy > 0.0 ? x_at(yb) : std::max(a.x(), b.x());
    lo = std::min({lo, xa, xb});
    hi = std::max({hi, xa, xb});
  }
  *xmin = lo;
  *xmax = hi;
  return lo <= hi;
}

// The first cell whose open interval ends after `offset` (the offset of a
// range's low end from the grid's origin), clamped to [0, n].
int64_t FirstCell(double offset, double res, uint32_t n) {
  const double c = std::floor(offset / res + kCellEpsilon);
  return static_cast<int64_t>(std::clamp(c, 0.0, static_cast<double>(n)));
}

// One past the last cell whose open interval starts before `offset` (a
// range's high end), clamped to [0, n].
int64_t EndCell(double offset, double res, uint32_t n) {
  const double c = std::ceil(offset / res - kCellEpsilon);
  return static_cast<int64_t>(std::clamp(c, 0.0, static_cast<double>(n)));
}

}  // namespace

std::vector<Vec2> BandFootprint(const GeometrySet& body, double z0,
                                double z1) {
  if (body.aabb3.is_empty() || body.aabb3.min.z() >= z1 ||
      body.aabb3.max.z() <= z0) {
    return {};
  }
  if (body.aabb3.min.z() >= z0 && body.aabb3.max.z() <= z1) {
    return body.hull2.points;  // the whole body lies in the band
  }
  const TriangleMesh& hull = body.hull3.get().mesh;
  std::vector<Vec2> points;
  for (const Vec3& v : hull.vertices) {
    if (v.z() >= z0 && v.z() <= z1) points.emplace_back(v.x(), v.y());
  }
  for (const auto& t : hull.triangles) {
    for (int e = 0; e < 3; ++e) {
      const Vec3& a = hull.vertices[t[e]];
      const Vec3& b = hull.vertices[t[(e + 1) % 3]];
      AddCrossing(a, b, z0, &points);
      AddCrossing(a, b, z1, &points);
    }
  }
  if (points.size() < 3) return {};
  return ComputeConvexHull2(points).points;
}

std::vector<Vec2> PadFootprint(const std::vector<Vec2>& footprint,
                               double pad) {
  if (pad <= 0.0 || footprint.empty()) return footprint;
  const double step = 2.0 * std::numbers::pi / kPadSegments;
  const double r = pad / std::cos(step / 2.0);  // circumscribed polygon
  std::vector<Vec2> points;
  points.reserve(footprint.size() * kPadSegments);
  for (const Vec2& v : footprint) {
    for (int k = 0; k < kPadSegments; ++k) {
      const double a = (k + 0.5) * step;
      points.emplace_back(v.x() + r * std::cos(a), v.y() + r * std::sin(a));
    }
  }
  return ComputeConvexHull2(points).points;
}

std::vector<std::vector<Vec2>> WallStrips(const std::vector<Vec2>& outline,
                                          double thickness) {
  std::vector<std::vector<Vec2>> strips;
  const double h = thickness / 2.0;
  for (size_t i = 0; i < outline.size(); ++i) {
    const Vec2& a = outline[i];
    const Vec2& b = outline[(i + 1) % outline.size()];
    const double len = (b - a).norm();
    if (!(len > 0.0)) continue;
    const Vec2 u = (b - a) / len;
    const Vec2 n(-u.y(), u.x());
    const Vec2 p = a - h * u;
    const Vec2 q = b + h * u;
    strips.push_back({p - h * n, q - h * n, q + h * n, p + h * n});
  }
  return strips;
}

void CoverCells(const std::vector<Vec2>& convex, const GridFrame& grid,
                std::vector<uint32_t>* cells) {
  if (convex.size() < 3 || grid.width == 0 || grid.height == 0) return;
  double ymin = convex[0].y(), ymax = ymin;
  for (const Vec2& p : convex) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const double res = grid.resolution;
  const int64_t r0 = FirstCell(ymin - grid.origin_y, res, grid.height);
  const int64_t r1 = EndCell(ymax - grid.origin_y, res, grid.height);
  for (int64_t r = r0; r < r1; ++r) {
    const double y0 = grid.origin_y + static_cast<double>(r) * res;
    double xmin = 0.0, xmax = 0.0;
    if (!StripRange(convex, y0, y0 + res, &xmin, &xmax)) continue;
    const int64_t c0 = FirstCell(xmin - grid.origin_x, res, grid.width);
    const int64_t c1 = EndCell(xmax - grid.origin_x, res, grid.width);
    for (int64_t c = c0; c < c1; ++c) {
      cells->push_back(static_cast<uint32_t>(r * grid.width + c));
    }
  }
}

}  // namespace semap::maps

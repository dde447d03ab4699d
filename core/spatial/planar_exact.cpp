// SPDX-License-Identifier: Apache-2.0
// The exact union of triangles in the plane, for footprints that
// Boost.Geometry's floating-point overlay cannot union (it throws, or
// returns overlapping or empty polygons on nearly degenerate input): CGAL's
// Boolean set operations (Polygon_set_2) on the exact-constructions kernel,
// rounded to doubles at the end. This is the only file of core/spatial that
// includes CGAL's 2D Boolean operations.
#include <vector>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include "core/spatial/planar_internal.h"

namespace semap::internal {
namespace {

using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPoint = ExactKernel::Point_2;
using ExactPolygon = CGAL::Polygon_2<ExactKernel>;
using ExactPolygonWithHoles = CGAL::Polygon_with_holes_2<ExactKernel>;

// The ring rounded to doubles; *exact stays true while every coordinate is
// a double already (then rounding changed nothing).
PlaneRing Round(const ExactPolygon& ring, bool* exact) {
  PlaneRing out;
  out.reserve(ring.size());
  for (auto it = ring.vertices_begin(); it != ring.vertices_end(); ++it) {
    const Vec2 p(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
    *exact = *exact && ExactKernel::FT(p.x()) == it->x() &&
             ExactKernel::FT(p.y()) == it->y();
    out.push_back(p);
  }
  return out;
}

}  // namespace

ExactUnion ExactUnionOfTriangles(
    const std::vector<std::array<Vec2, 3>>& triangles) {
  std::vector<ExactPolygon> parts;
  parts.reserve(triangles.size());
  for (const auto& t : triangles) {
    ExactPolygon p;
    for (const Vec2& v : t) p.push_back(ExactPoint(v.x(), v.y()));
    if (p.orientation() == CGAL::COLLINEAR) continue;
    if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
    parts.push_back(std::move(p));
  }
  CGAL::Polygon_set_2<ExactKernel> set;
  set.join(parts.begin(), parts.end());
  std::vector<ExactPolygonWithHoles> pieces;
  set.polygons_with_holes(std::back_inserter(pieces));
  ExactUnion out;
  for (const ExactPolygonWithHoles& piece : pieces) {
    PlanePolygon poly;
    poly.push_back(Round(piece.outer_boundary(), &out.exact));
    for (auto h = piece.holes_begin(); h != piece.holes_end(); ++h) {
      poly.push_back(Round(*h, &out.exact));
    }
    out.polygons.push_back(std::move(poly));
  }
  return out;
}

}  // namespace semap::internal

// SPDX-License-Identifier: Apache-2.0
// The 2D half of the metric and topological tests, on footprints in the xy
// plane (Boost.Geometry in planar.cpp). Called by metric.cpp and topology.cpp
// after they checked that both operands are 2D kinds. Also the union of
// projected triangles that footprints are made of (Boost.Geometry, with
// CGAL's exact union in planar_exact.cpp when Boost fails), in plain types.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/spatial/metric.h"
#include "core/spatial/topology.h"

namespace semap::internal {

double MinDistance2d(const Operand& a, const Operand& b);
double MaxDistance2d(const Operand& a, const Operand& b);
ShortestLine ShortestLine2d(const Operand& a, const Operand& b);
bool Inside2d(const Operand& subject, const Operand& object);  // ST_Within
bool Intersects2d(const Operand& a, const Operand& b);
bool Touches2d(const Operand& a, const Operand& b);
bool Equals2d(const Operand& a, const Operand& b);
std::string Relate2dMatrix(const Operand& a, const Operand& b);

/** A closed ring without the repeated closing point. */
using PlaneRing = std::vector<Vec2>;
/** Outer ring (counter-clockwise) first, then the holes (clockwise). */
using PlanePolygon = std::vector<PlaneRing>;

/**
 * The union of the triangles as polygons with pairwise disjoint interiors:
 * Boost.Geometry's cascaded union, or CGAL's exact one when Boost throws or
 * its result is not valid (overlapping, self-intersecting or empty).
 * Triangles of zero area (determinant 0) are skipped.
 * @throws Error kBadMesh when even the exact union, rounded to doubles, is
 * not a valid polygon set; the message gives the triangles.
 */
std::vector<PlanePolygon> UnionOfTriangles(
    const std::vector<std::array<Vec2, 3>>& triangles);

/** The exact union (planar_exact.cpp), rounded to doubles. */
struct ExactUnion {
  std::vector<PlanePolygon> polygons;
  /** True when every vertex of the exact union is a double (no rounding). */
  bool exact = true;
};
ExactUnion ExactUnionOfTriangles(
    const std::vector<std::array<Vec2, 3>>& triangles);

}  // namespace semap::internal

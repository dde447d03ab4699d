// SPDX-License-Identifier: Apache-2.0
// Metric tests (paper 3.5, Table 2): minimum and maximum distance, within
// range, fully within range and the shortest line, for every geometry kind in
// 2D (footprints, Boost.Geometry) and 3D (points, boxes, hulls, meshes). Both
// operands must be 2D or both 3D. Distances are Euclidean, 0 when the operands
// intersect (also when one is inside the other, as in PostGIS: solids, not
// surfaces, so a mug inside a room is at distance 0 from it).
#pragma once

#include <utility>

#include "core/spatial/operand.h"

namespace semap {

/** Closest points (on a, on b); equal when the operands intersect. */
struct ShortestLine {
  Vec3 from = Vec3::Zero();  // 2D results have z = 0
  Vec3 to = Vec3::Zero();
  double length() const { return (to - from).norm(); }
};

/**
 * @throws Error kBadValue when one operand is 2D and the other 3D, or an
 * operand has no geometry.
 */
double MinDistance(const Operand& a, const Operand& b);
/** Largest distance between a point of a and a point of b (ST_MaxDistance). */
double MaxDistance(const Operand& a, const Operand& b);
ShortestLine ComputeShortestLine(const Operand& a, const Operand& b);
/** MinDistance <= range (ST_DWithin / ST_3DDWithin). */
bool WithinRange(const Operand& a, const Operand& b, double range);
/** MaxDistance <= range (ST_DFullyWithin). */
bool FullyWithinRange(const Operand& a, const Operand& b, double range);

}  // namespace semap

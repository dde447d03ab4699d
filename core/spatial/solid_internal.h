// SPDX-License-Identifier: Apache-2.0
// The 3D half of the metric and topological tests, on points, boxes, hulls
// and meshes (solid.cpp: closed forms for boxes, GJK/EPA through libccd or
// FCL for convex shapes, FCL BVHs for meshes, CGAL's Side_of_triangle_mesh for
// point- and mesh-in-mesh). Called by metric.cpp and topology.cpp after they
// checked that both operands are 3D kinds.
#pragma once

#include "core/spatial/metric.h"
#include "core/spatial/topology.h"

namespace semap::internal {

double MinDistance3d(const Operand& a, const Operand& b);
double MaxDistance3d(const Operand& a, const Operand& b);
ShortestLine ShortestLine3d(const Operand& a, const Operand& b);
bool Inside3d(const Operand& subject, const Operand& object);  // strict
bool Intersects3d(const Operand& a, const Operand& b);
bool Touches3d(const Operand& a, const Operand& b);
bool Equals3d(const Operand& a, const Operand& b);

}  // namespace semap::internal

// SPDX-License-Identifier: Apache-2.0
// Topological tests (paper 3.5, Table 3; Fig. 7): inside, contains,
// intersects, touches, equals. Operands are closed point sets (solids in 3D,
// regions in 2D; a hull or mesh is the solid it bounds; a point is a point).
// 2D answers equal PostGIS/GEOS (DE-9IM through Boost.Geometry's relate);
// 3D answers follow the same DE-9IM definitions on solids:
//   intersects(a,b): a ∩ b ≠ ∅
//   inside(a,b) strict (ST_Within): a ⊆ b and interior(a) ∩ interior(b) ≠ ∅
//     (a box resting on a room's floor is inside; a point on the boundary
//     is not)
//   inside(a,b) relaxed: inside strict or intersects (paper Fig. 7)
//   touches(a,b): a ∩ b ≠ ∅ and interior(a) ∩ interior(b) = ∅
//   equals(a,b): a ⊆ b and b ⊆ a
// Exact predicates on doubles, no tolerance; docs/tests.md states every case.
#pragma once

#include <string>

#include "core/spatial/operand.h"

namespace semap {

enum class Mode { kStrict, kRelaxed };

/** subject inside object; relaxed also accepts intersecting. */
bool Inside(const Operand& subject, const Operand& object, Mode mode);
/** Converse of Inside: object inside subject. */
bool Contains(const Operand& subject, const Operand& object, Mode mode);
bool Intersects(const Operand& a, const Operand& b);
bool Touches(const Operand& a, const Operand& b);
bool Equals(const Operand& a, const Operand& b);

/** DE-9IM matrix of two 2D operands, e.g. "2FF1FF212" (ST_Relate). */
std::string Relate2d(const Operand& a, const Operand& b);

}  // namespace semap

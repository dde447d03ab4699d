// SPDX-License-Identifier: Apache-2.0
// Dispatch of the topological tests (topology.h): the same operand checks
// as metric.cpp (both 2D or both 3D, each with a geometry set), then the
// planar half (planar.cpp) or the solid half (solid.cpp); relaxed inside is
// strict inside or intersects, contains is inside with the operands swapped.
#include "core/spatial/topology.h"

#include <string>

#include "core/common/error.h"
#include "core/spatial/planar_internal.h"
#include "core/spatial/solid_internal.h"

namespace semap {
namespace internal {
bool CheckOperands(const char* test, const Operand& a, const Operand& b);
std::string DescribeOperand(const Operand& op);
}  // namespace internal

namespace {

bool IntersectsChecked(bool planar, const Operand& a, const Operand& b) {
  return planar ? internal::Intersects2d(a, b) : internal::Intersects3d(a, b);
}

}  // namespace

bool Inside(const Operand& subject, const Operand& object, Mode mode) {
  const bool planar = internal::CheckOperands("inside", subject, object);
  const bool strict = planar ? internal::Inside2d(subject, object)
                             : internal::Inside3d(subject, object);
  if (strict || mode == Mode::kStrict) return strict;
  return IntersectsChecked(planar, subject, object);
}

bool Contains(const Operand& subject, const Operand& object, Mode mode) {
  return Inside(object, subject, mode);
}

bool Intersects(const Operand& a, const Operand& b) {
  return IntersectsChecked(internal::CheckOperands("intersects", a, b), a, b);
}

bool Touches(const Operand& a, const Operand& b) {
  return internal::CheckOperands("touches", a, b) ? internal::Touches2d(a, b)
                                                  : internal::Touches3d(a, b);
}

bool Equals(const Operand& a, const Operand& b) {
  return internal::CheckOperands("equals", a, b) ? internal::Equals2d(a, b)
                                                 : internal::Equals3d(a, b);
}

std::string Relate2d(const Operand& a, const Operand& b) {
  if (!internal::CheckOperands("relate", a, b)) {
    throw Error(ErrorCode::kBadValue, "relate",
                "relate: operands " + internal::DescribeOperand(a) + " and " +
                    internal::DescribeOperand(b) +
                    " are 3D; the DE-9IM matrix is defined for 2D operands "
                    "only");
  }
  return internal::Relate2dMatrix(a, b);
}

}  // namespace semap

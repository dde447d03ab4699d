// SPDX-License-Identifier: Apache-2.0
// Dispatch of the metric tests (metric.h): checks that both operands have a
// geometry set and are both 2D or both 3D, then calls the planar half
// (planar.cpp) or the solid half (solid.cpp). Also owns the argument checks
// of the range tests.
#include "core/spatial/metric.h"

#include <cmath>
#include <string>

#include "core/common/error.h"
#include "core/spatial/planar_internal.h"
#include "core/spatial/solid_internal.h"

namespace semap {
namespace internal {

std::string DescribeOperand(const Operand& op) {
  return "\"" + (op.name.empty() ? std::string("<unnamed>") : op.name) +
         "\" (" + ToString(op.kind) + ")";
}

// Both operands usable and of the same dimension; returns true for 2D.
// Shared with topology.cpp.
bool CheckOperands(const char* test, const Operand& a, const Operand& b) {
  for (const Operand* op : {&a, &b}) {
    if (op->set == nullptr) {
      throw Error(ErrorCode::kBadValue, test,
                  std::string(test) + ": operand " + DescribeOperand(*op) +
                      " has no geometry set");
    }
  }
  if (a.is_2d() != b.is_2d()) {
    throw Error(ErrorCode::kBadValue, test,
                std::string(test) + ": operands " + DescribeOperand(a) +
                    " and " + DescribeOperand(b) +
                    " mix 2D and 3D geometry kinds; both must be 2D or "
                    "both 3D");
  }
  return a.is_2d();
}

}  // namespace internal

namespace {

void CheckRange(const char* test, double range) {
  if (std::isnan(range) || range < 0.0) {
    throw Error(ErrorCode::kBadValue, test,
                std::string(test) + ": range must be a non-negative number, "
                                    "got " + std::to_string(range));
  }
}

}  // namespace

double MinDistance(const Operand& a, const Operand& b) {
  return internal::CheckOperands("min_distance", a, b)
             ? internal::MinDistance2d(a, b)
             : internal::MinDistance3d(a, b);
}

double MaxDistance(const Operand& a, const Operand& b) {
  return internal::CheckOperands("max_distance", a, b)
             ? internal::MaxDistance2d(a, b)
             : internal::MaxDistance3d(a, b);
}

ShortestLine ComputeShortestLine(const Operand& a, const Operand& b) {
  return internal::CheckOperands("shortest_line", a, b)
             ? internal::ShortestLine2d(a, b)
             : internal::ShortestLine3d(a, b);
}

bool WithinRange(const Operand& a, const Operand& b, double range) {
  CheckRange("within_range", range);
  const bool planar = internal::CheckOperands("within_range", a, b);
  return (planar ? internal::MinDistance2d(a, b)
                 : internal::MinDistance3d(a, b)) <= range;
}

bool FullyWithinRange(const Operand& a, const Operand& b, double range) {
  CheckRange("fully_within_range", range);
  const bool planar = internal::CheckOperands("fully_within_range", a, b);
  return (planar ? internal::MaxDistance2d(a, b)
                 : internal::MaxDistance3d(a, b)) <= range;
}

}  // namespace semap

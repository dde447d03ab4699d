// SPDX-License-Identifier: Apache-2.0
// Operand: one geometry kind of one body in world coordinates, the thing a
// spatial test reads. It borrows the body's GeometrySet (owned by the World's
// cache); 2D kinds read the footprint on the xy plane.
#pragma once

#include <string>

#include "core/geometry/geometry_set.h"

namespace semap {

struct Operand {
  const GeometrySet* set = nullptr;  // world coordinates, borrowed
  GeometryKind kind = GeometryKind::kAabb3d;
  std::string name;  // for error messages only; may be empty

  bool is_2d() const { return Is2d(kind); }
};

}  // namespace semap

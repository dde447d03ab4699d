// SPDX-License-Identifier: Apache-2.0
// The axes of CGAL's optimal oriented bounding box of a point set, on its
// own so that the build can compile CGAL's search apart from semap's code
// (the sanitizer build compiles this file optimised and uninstrumented:
// the search is CGAL's code, and under instrumentation it took 97 % of
// grounding the office). Internal to core/geometry; free of CGAL.
#pragma once

#include <vector>

#include "core/common/pose.h"

namespace semap::internal {

// The rotation whose columns are the box axes CGAL's evolutionary search
// finds for `points` (at least four, not all coplanar), from a fixed seed so
// results are repeatable. Not orthonormalised: the caller re-fits the box.
Mat3 SearchBoxAxes(const std::vector<Vec3>& points, unsigned int seed);

}  // namespace semap::internal

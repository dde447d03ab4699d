// SPDX-License-Identifier: Apache-2.0
// CGAL's optimal oriented bounding box search (see box_search.h).
#include "core/geometry/box_search.h"

// The optimal bounding box needs CGAL's Eigen support; Eigen is a public
// dependency of semap_core anyway.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED
#endif
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

namespace semap::internal {

Mat3 SearchBoxAxes(const std::vector<Vec3>& points, unsigned int seed) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_3> search;
  search.reserve(points.size());
  for (const Vec3& p : points) search.emplace_back(p.x(), p.y(), p.z());
  Kernel::Aff_transformation_3 X;
  CGAL::oriented_bounding_box(
      search, X, CGAL::parameters::use_convex_hull(false).random_seed(seed));
  // X maps points into the box frame, so the box axes are the rows of X.
  Mat3 axes;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) axes(b, a) = X.m(a, b);
  }
  return axes;
}

}  // namespace semap::internal

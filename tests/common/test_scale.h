// SPDX-License-Identifier: Apache-2.0
// The size of the heaviest randomized tests: SEMAP_TEST_SCALE (a factor in
// (0, 1], default 1) scales their iteration counts. The sanitizer build
// (scripts/sanitize-env.sh) runs a tenth: the same draws from the same
// seeds, fewer of them, where every check runs ten times slower; the
// Release build runs them in full.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>

namespace semap::testing {

/** `n` scaled by SEMAP_TEST_SCALE, at least 1. */
inline int Scaled(int n) {
  const char* env = std::getenv("SEMAP_TEST_SCALE");
  const double f = env != nullptr ? std::atof(env) : 1.0;
  if (!(f > 0.0) || f >= 1.0) return n;
  return std::max(1, static_cast<int>(std::lround(n * f)));
}

/** A stride over exhaustive grids, widened by 1 / SEMAP_TEST_SCALE (plus
 * one, so the sample does not fall on the grid's period). */
inline size_t ScaledStride(size_t stride) {
  const int k = static_cast<int>(std::lround(100.0 / Scaled(100)));
  return k > 1 ? stride * static_cast<size_t>(k) + 1 : stride;
}

}  // namespace semap::testing

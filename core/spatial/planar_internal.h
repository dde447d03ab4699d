// SPDX-License-Identifier: Apache-2.0
// The 2D half of the metric and topological tests, on footprints in the xy
// plane (Boost.Geometry in planar.cpp). Called by metric.cpp and topology.cpp
// after they checked that both operands are 2D kinds.
#pragma once

#include <string>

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

}  // namespace semap::internal

// SPDX-License-Identifier: Apache-2.0
// Footprints and their cells (docs/navmap.md): the xy footprint of the part
// of a body that lies in a height band, padding by a disc, the wall strips
// of a room's outline, and the cells a convex footprint overlaps (a cell
// counts when the footprint's interior meets the cell's open square).
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/pose.h"
#include "core/geometry/geometry_set.h"

namespace semap::maps {

/** Where a grid lies: cell (c, r) is [ox + c*res, ox + (c+1)*res) x ... */
struct GridFrame {
  double origin_x = 0.0;
  double origin_y = 0.0;
  double resolution = 0.05;
  uint32_t width = 0;
  uint32_t height = 0;
};

/** Overlaps narrower than this fraction of a cell are rounding and count
 * as touching (a box edge computed as 0.15 / 0.05 = 2.9999999999999996). */
inline constexpr double kCellEpsilon = 1e-9;

/**
 * The footprint of the part of `body` (its convex hull) with z in the band
 * [z0, z1]: the convex hull, counter-clockwise, of the hull's vertices in
 * the band and the points where its edges cross z0 and z1. Empty when the
 * body's box does not meet the open band (z0, z1).
 */
std::vector<Vec2> BandFootprint(const GeometrySet& body, double z0,
                                double z1);

/**
 * The convex footprint grown by a disc of radius `pad`, approximated by a
 * circumscribed polygon of kPadSegments sides (so never smaller than the
 * disc, and within 2 % of `pad` larger). `pad` 0 gives `footprint`.
 */
std::vector<Vec2> PadFootprint(const std::vector<Vec2>& footprint,
                               double pad);
inline constexpr int kPadSegments = 16;

/**
 * The walls of a closed outline (its points in order, the last joined to
 * the first): one rectangle per edge, `thickness` wide and centred on the
 * edge, extended by thickness / 2 beyond both ends so corners close.
 * Zero-length edges give nothing.
 */
std::vector<std::vector<Vec2>> WallStrips(const std::vector<Vec2>& outline,
                                          double thickness);

/**
 * Appends the index (row * width + col) of every cell of `grid` whose open
 * square the convex polygon's interior meets; polygons of zero area cover
 * no cell. Cells are appended row by row, columns ascending.
 */
void CoverCells(const std::vector<Vec2>& convex, const GridFrame& grid,
                std::vector<uint32_t>* cells);

}  // namespace semap::maps

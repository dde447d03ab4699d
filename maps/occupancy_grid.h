// SPDX-License-Identifier: Apache-2.0
// OccupancyGrid: a navigation map as ROS's nav_msgs/msg/OccupancyGrid and
// nav2's map_server hold it. A plain value type shared by the map writer
// (map.pgm + map.yaml), the live map on rt/map and the web view's overlay.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace semap::maps {

/** Cell values, as nav_msgs/msg/OccupancyGrid defines them. */
inline constexpr int8_t kFree = 0;
inline constexpr int8_t kOccupied = 100;
inline constexpr int8_t kUnknown = -1;

/**
 * A 2D grid of square cells in the map frame, axis-aligned (no yaw).
 * Invariant: data.size() == width * height. Row-major with row 0 at the
 * lowest y: cell (col, row) covers x in [origin_x + col * resolution,
 * origin_x + (col + 1) * resolution), y likewise from origin_y, which is
 * nav_msgs' layout (map.pgm stores rows top first, so its writer flips).
 */
struct OccupancyGrid {
  std::string frame_id = "map";
  std::string level;        // the floor the grid cuts ("" when one floor)
  double resolution = 0.05;  // m per cell edge
  double origin_x = 0.0;     // m, the lower-left corner of cell (0, 0)
  double origin_y = 0.0;
  double origin_z = 0.0;     // the floor's height
  uint32_t width = 0;        // cells along x
  uint32_t height = 0;       // cells along y
  std::vector<int8_t> data;  // kFree, kOccupied or kUnknown per cell

  int8_t at(uint32_t col, uint32_t row) const {
    return data[static_cast<size_t>(row) * width + col];
  }
};

/** A rectangle of cells, [col0, col1) x [row0, row1); empty when either
 * range is. What a live update re-rasterised and republishes. */
struct CellRect {
  uint32_t col0 = 0, row0 = 0, col1 = 0, row1 = 0;
  bool empty() const { return col0 >= col1 || row0 >= row1; }
};

}  // namespace semap::maps

// SPDX-License-Identifier: Apache-2.0
// nav2 map_server files of an OccupancyGrid (docs/navmap.md): the image as
// binary PGM (P5, rows top first, occupied 0, free 254, unknown 205, the
// values nav2's map_saver writes in trinary mode) and the map.yaml that
// map_server's loader reads (image, mode, resolution, origin, negate,
// occupied_thresh, free_thresh).
#pragma once

#include <string>
#include <vector>

#include "maps/occupancy_grid.h"

namespace semap::maps {

/** Pixel values of the trinary image. */
inline constexpr unsigned char kPgmOccupied = 0;
inline constexpr unsigned char kPgmFree = 254;
inline constexpr unsigned char kPgmUnknown = 205;

/** The thresholds written to map.yaml. free_thresh is below
 * 1 - 205/255 = 0.19608, so that map_server reads 205 back as unknown
 * (with map_saver's default 0.25 it reads unknown cells as free). */
inline constexpr double kOccupiedThresh = 0.65;
inline constexpr double kFreeThresh = 0.196;

/** The grid as a binary PGM (P5): header `P5\n<width> <height>\n255\n`,
 * then one byte per cell, the row of largest y first. */
std::string ToPgm(const OccupancyGrid& grid);

/** map.yaml for the grid, naming `image` (a file beside it). */
std::string ToMapYaml(const OccupancyGrid& grid, const std::string& image);

/**
 * The file stem of a level's pair: `map` when the map has one level,
 * `map_<level>` otherwise, with characters other than letters, digits, `-`
 * and `_` in the level's name written `_`.
 */
std::string MapFileStem(const OccupancyGrid& grid, bool several_levels);

/**
 * Writes `<stem>.pgm` and `<stem>.yaml` for every grid into `dir` (which
 * must exist). Each file is written beside its name first and renamed into
 * place once every file is written, so a failure leaves no new file.
 * @returns the paths written, yaml after pgm, level by level.
 * @throws Error kFileNotFound when `dir` is not a directory or a file
 *   cannot be written; kDuplicateName when two levels give one stem.
 */
std::vector<std::string> WriteMapFiles(const std::vector<OccupancyGrid>& grids,
                                       const std::string& dir);

}  // namespace semap::maps

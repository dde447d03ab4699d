// SPDX-License-Identifier: Apache-2.0
// NavMapOptions: what a navigation map cuts and how (docs/navmap.md): the
// height band above each level's floor, the cell size, an optional fixed
// extent, per-class padding, and the rooms' walls. Parsing the command
// line's text forms (`0.05:1.8`, `Chair=0.3`, `X,Y`) lives here too, so the
// CLI and other front ends report the same errors.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/pose.h"

namespace semap::maps {

/** Padding of every obstacle whose class is-a `class_name` (taxonomy). */
struct ClassPadding {
  std::string class_name;
  double metres = 0.0;
};

/** Whether rooms' footprints become walls. */
enum class WallMode {
  /** Walls when the world has at least one Door instance. */
  kAuto,
  kOn,
  kOff,
};

/** Options of a navigation map. Copyable value type. */
struct NavMapOptions {
  /** The band, in metres above each level's floor: geometry in the open
   * interval (band_z0, band_z1) is an obstacle. */
  double band_z0 = 0.05;
  double band_z1 = 1.8;
  /** Cell edge, metres. */
  double resolution = 0.05;
  /** Lower-left corner of cell (0, 0); default from the level's extent. */
  std::optional<Vec2> origin;
  /** Width and height in metres (rounded up to whole cells); default from
   * the level's extent. */
  std::optional<Vec2> size;
  /** Per-class padding; the entry of the most specific class wins. */
  std::vector<ClassPadding> padding;
  /** Thickness of a room's walls, centred on its footprint's boundary. */
  double wall_thickness = 0.1;
  WallMode walls = WallMode::kAuto;
};

/**
 * Checks the numbers (finite, resolution > 0, band_z0 < band_z1, size > 0,
 * padding >= 0 and non-empty class names, wall thickness > 0, at most
 * kMaxCells cells when a size is given).
 * @throws Error kBadValue / kNotANumber naming the option.
 */
void ValidateOptions(const NavMapOptions& options);

/** The largest grid a level may have (cells), 2^28. */
inline constexpr double kMaxCells = 268435456.0;

/** `Z0:Z1` -> band. @throws Error kBadValue naming `--band`. */
void ParseBand(const std::string& text, NavMapOptions* options);
/** `X,Y` -> two finite numbers. @throws Error kBadValue naming `option`. */
Vec2 ParsePair(const std::string& text, const std::string& option);
/** `Class=M` -> padding. @throws Error kBadValue naming `--pad`. */
ClassPadding ParsePadding(const std::string& text);
/** `auto`, `on`, `off`. @throws Error kBadValue naming `--walls`. */
WallMode ParseWallMode(const std::string& text);

}  // namespace semap::maps

// SPDX-License-Identifier: Apache-2.0
// The navigation map's options as command-line flags, shared by
// `semap navmap` (--band, --resolution, ...) and semapd (the same names
// after `map-`: --map-band, --map-resolution, ...). Parsing and checking
// are maps/nav_map_options.h's, so both report the same errors.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "maps/nav_map_options.h"

namespace semap::apps {

struct NavMapFlags {
  std::string band;
  double resolution = 0.05;
  std::string origin;
  std::string size;
  std::vector<std::string> pads;
  double wall_thickness = 0.1;
  std::string walls = "auto";

  /** Adds the flags to `cmd`, each named `--` + prefix + its name. */
  void Add(CLI::App& cmd, const std::string& prefix = "") {
    const std::string p = "--" + prefix;
    cmd.add_option(p + "band", band,
                   "Height band above each floor, metres (default 0.05:1.8)")
        ->type_name("Z0:Z1");
    cmd.add_option(p + "resolution", resolution,
                   "Cell edge in metres (default 0.05)")
        ->type_name("M");
    cmd.add_option(p + "origin", origin,
                   "Lower-left corner of the grid (default: the level's "
                   "extent)")
        ->type_name("X,Y");
    cmd.add_option(p + "size", size,
                   "Width and height in metres (default: the level's extent)")
        ->type_name("W,H");
    cmd.add_option(p + "pad", pads,
                   "Grow obstacles of a class (and its subclasses) by M "
                   "metres; repeatable")
        ->type_name("CLASS=M");
    cmd.add_option(p + "wall-thickness", wall_thickness,
                   "Thickness of the rooms' walls (default 0.1)")
        ->type_name("M");
    cmd.add_option(p + "walls", walls,
                   "Walls from room footprints: auto (when the scene has a "
                   "Door), on, off")
        ->type_name("MODE");
  }

  /** The options. @throws Error kBadValue / kNotANumber naming the flag. */
  maps::NavMapOptions Get() const {
    maps::NavMapOptions o;
    if (!band.empty()) maps::ParseBand(band, &o);
    o.resolution = resolution;
    if (!origin.empty()) o.origin = maps::ParsePair(origin, "--origin");
    if (!size.empty()) o.size = maps::ParsePair(size, "--size");
    for (const std::string& pad : pads) {
      o.padding.push_back(maps::ParsePadding(pad));
    }
    o.wall_thickness = wall_thickness;
    o.walls = maps::ParseWallMode(walls);
    maps::ValidateOptions(o);
    return o;
  }
};

}  // namespace semap::apps

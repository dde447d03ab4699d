// SPDX-License-Identifier: Apache-2.0
// Validation of NavMapOptions and the text forms of the command line.
#include "maps/nav_map_options.h"

#include <cmath>
#include <cstdlib>
#include <string>

#include "core/common/error.h"

namespace semap::maps {
namespace {

// A whole-string finite number, or an error naming `option`.
double ParseNumber(const std::string& text, const std::string& option) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size()) {
    throw Error(ErrorCode::kBadValue, option,
                "\"" + text + "\" is not a number");
  }
  if (!std::isfinite(value)) {
    throw Error(ErrorCode::kNotANumber, option,
                "\"" + text + "\" is not a finite number");
  }
  return value;
}

void Demand(bool ok, const std::string& option, const std::string& what) {
  if (!ok) throw Error(ErrorCode::kBadValue, option, what);
}

void DemandFinite(double v, const std::string& option) {
  if (!std::isfinite(v)) {
    throw Error(ErrorCode::kNotANumber, option, "not a finite number");
  }
}

}  // namespace

void ValidateOptions(const NavMapOptions& o) {
  DemandFinite(o.band_z0, "--band");
  DemandFinite(o.band_z1, "--band");
  Demand(o.band_z0 < o.band_z1, "--band",
         "the band's bottom " + std::to_string(o.band_z0) +
             " is not below its top " + std::to_string(o.band_z1));
  DemandFinite(o.resolution, "--resolution");
  Demand(o.resolution > 0.0, "--resolution",
         "must be positive, got " + std::to_string(o.resolution));
  if (o.origin) {
    DemandFinite(o.origin->x(), "--origin");
    DemandFinite(o.origin->y(), "--origin");
  }
  if (o.size) {
    DemandFinite(o.size->x(), "--size");
    DemandFinite(o.size->y(), "--size");
    Demand(o.size->x() > 0.0 && o.size->y() > 0.0, "--size",
           "width and height must be positive");
    const double cells = std::ceil(o.size->x() / o.resolution) *
                         std::ceil(o.size->y() / o.resolution);
    Demand(cells <= kMaxCells, "--size",
           "the grid would have " + std::to_string(cells) +
               " cells, more than " + std::to_string(kMaxCells));
  }
  for (const ClassPadding& p : o.padding) {
    Demand(!p.class_name.empty(), "--pad", "empty class name");
    DemandFinite(p.metres, "--pad " + p.class_name);
    Demand(p.metres >= 0.0, "--pad " + p.class_name,
           "padding must not be negative, got " + std::to_string(p.metres));
  }
  DemandFinite(o.wall_thickness, "--wall-thickness");
  Demand(o.wall_thickness > 0.0, "--wall-thickness",
         "must be positive, got " + std::to_string(o.wall_thickness));
}

void ParseBand(const std::string& text, NavMapOptions* options) {
  const size_t colon = text.find(':');
  Demand(colon != std::string::npos, "--band",
         "\"" + text + "\" is not Z0:Z1");
  options->band_z0 = ParseNumber(text.substr(0, colon), "--band");
  options->band_z1 = ParseNumber(text.substr(colon + 1), "--band");
}

Vec2 ParsePair(const std::string& text, const std::string& option) {
  const size_t comma = text.find(',');
  Demand(comma != std::string::npos, option, "\"" + text + "\" is not X,Y");
  return Vec2(ParseNumber(text.substr(0, comma), option),
              ParseNumber(text.substr(comma + 1), option));
}

ClassPadding ParsePadding(const std::string& text) {
  const size_t eq = text.find('=');
  Demand(eq != std::string::npos && eq > 0, "--pad",
         "\"" + text + "\" is not Class=METRES");
  ClassPadding p;
  p.class_name = text.substr(0, eq);
  p.metres = ParseNumber(text.substr(eq + 1), "--pad " + p.class_name);
  return p;
}

WallMode ParseWallMode(const std::string& text) {
  if (text == "auto") return WallMode::kAuto;
  if (text == "on") return WallMode::kOn;
  if (text == "off") return WallMode::kOff;
  throw Error(ErrorCode::kBadValue, "--walls",
              "\"" + text + "\" is not auto, on or off");
}

}  // namespace semap::maps

// SPDX-License-Identifier: Apache-2.0
// The map frame of a scene with a geodetic origin (scene key
// `geodetic_origin: {lat, lon, alt}`, WGS84 degrees and metres above the
// ellipsoid): a local east-north-up Cartesian frame at the origin, x east,
// y north, z up, as GeographicLib's LocalCartesian defines it. GNSS fixes
// (latitude, longitude, altitude, heading in degrees clockwise from true
// north) become map-frame poses here. GeographicLib stays in the .cpp.
#pragma once

#include <optional>
#include <string>

#include "core/common/error.h"
#include "core/common/pose.h"

namespace semap {

/** The geodetic point of the map frame's origin (WGS84). */
struct GeodeticOrigin {
  double lat = 0.0;  // degrees, [-90, 90]
  double lon = 0.0;  // degrees, [-180, 180]
  double alt = 0.0;  // metres above the WGS84 ellipsoid

  friend bool operator==(const GeodeticOrigin&, const GeodeticOrigin&) = default;
};

/** A GNSS fix of a frame. */
struct GnssFix {
  double lat = 0.0;  // degrees, [-90, 90]
  double lon = 0.0;  // degrees, [-180, 180]
  double alt = 0.0;  // metres above the WGS84 ellipsoid
  /** Degrees clockwise from true north, any finite value; none: the fix
   * places the frame's origin only, and the frame keeps its orientation
   * (a receiver without a heading, e.g. ROS's NavSatFix). */
  std::optional<double> heading = 0.0;

  friend bool operator==(const GnssFix&, const GnssFix&) = default;
};

/** A geodetic point (degrees, degrees, metres). */
struct GeodeticPoint {
  double lat = 0.0;
  double lon = 0.0;
  double alt = 0.0;
};

/**
 * Checks a geodetic point: finite numbers (kNotANumber), latitude in
 * [-90, 90] and longitude in [-180, 180] (kBadValue), |alt| < 1e7 m.
 * `loc` goes into the error's location.
 */
Expected<void> CheckGeodetic(double lat, double lon, double alt,
                             const std::string& loc);

/** The map-frame point (east, north, up metres) of a geodetic point. */
Vec3 GeodeticToMap(const GeodeticOrigin& origin, double lat, double lon,
                   double alt);

/** The geodetic point of a map-frame point (the inverse). */
GeodeticPoint MapToGeodetic(const GeodeticOrigin& origin, const Vec3& p_M);

/**
 * The map-frame pose of a fix: the position of GeodeticToMap, and (for a
 * fix without heading, the identity rotation: the caller keeps the frame's
 * own) a
 * rotation about the map's z only (roll and pitch zero: the machine stands
 * level in the map's horizontal plane) that turns the frame's x (front,
 * REP-103) towards the heading: the direction at the fix that is
 * `heading` degrees clockwise from the local north, projected on the map's
 * xy plane. At the origin heading 0 is +y (north) and 90 is +x (east), so
 * yaw = 90 deg - heading there; elsewhere it differs by the meridian
 * convergence (about 0.01 deg per km east of the origin at mid latitudes).
 * @returns the pose, or the errors of CheckGeodetic and kNotANumber for a
 *   heading that is not finite.
 */
Expected<Transform> GnssPose(const GeodeticOrigin& origin, const GnssFix& fix,
                             const std::string& loc);

}  // namespace semap

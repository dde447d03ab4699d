// SPDX-License-Identifier: Apache-2.0
// Where and what a party is, as text: its world pose as JSON (xyz and quat
// [x, y, z, w]) and its footprint (hull2d in the map frame) as WKT or as a
// GeoJSON geometry (RFC 7946: rings closed and counter-clockwise). Used by
// `semap query --with-pose/--with-geometry` and `semap export --format
// geojson`.
#pragma once

#include <string>

#include "core/common/geodetic.h"
#include "core/common/pose.h"
#include "core/geometry/geometry_set.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"

namespace semap::apps {

/** Footprint text formats. */
enum class FootprintFormat { kWkt, kGeoJson };

/**
 * `wkt` or `geojson`.
 * @throws Error kBadValue naming `option` for any other name.
 */
FootprintFormat ParseFootprintFormat(const std::string& name,
                                     const std::string& option);

/** `{"xyz":[x,y,z],"quat":[x,y,z,w]}` of a world pose. */
std::string PoseJson(const Transform& X_WP);

/**
 * The hull as WKT: `POLYGON ((x y, ..., x y))` with the first point
 * repeated at the end, counter-clockwise; `POINT (x y)` for one point,
 * `LINESTRING (x y, x y)` for two, `POLYGON EMPTY` for none.
 */
std::string HullWkt(const ConvexHull2& hull);

/**
 * The hull as a GeoJSON geometry object: a Polygon with one closed,
 * counter-clockwise ring, or a Point / LineString for a degenerate hull,
 * or null for an empty one. Positions are map-frame [x, y] metres, or
 * WGS84 [longitude, latitude] degrees when `wgs84` gives the map frame's
 * geodetic origin (the ring stays counter-clockwise: east and north keep
 * their directions).
 */
std::string HullGeoJson(const ConvexHull2& hull,
                        const GeodeticOrigin* wgs84 = nullptr);

/** The world pose of a party: its instance frame, or its link's frame. */
const Transform& PartyPose(const World& world, const Party& party);

/** The footprint of a party (its geometry set's hull2d). */
const ConvexHull2& PartyFootprint(const World& world, const Party& party);

/** The footprint in `format`: a JSON string for WKT, an object for GeoJSON. */
std::string FootprintJson(const ConvexHull2& hull, FootprintFormat format);

/** The footprint in `format` as plain text (for tables). */
std::string FootprintText(const ConvexHull2& hull, FootprintFormat format);

/**
 * The world's instances as a GeoJSON FeatureCollection, one Feature per
 * instance (by name) with its footprint and the properties name, class
 * and model. Coordinates are the map frame's metres, or WGS84 longitude
 * and latitude when `wgs84`.
 * @throws Error kInvalidState when `wgs84` and the world has no geodetic
 *   origin.
 */
std::string WorldGeoJson(const World& world, bool wgs84 = false);

}  // namespace semap::apps

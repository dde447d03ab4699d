// SPDX-License-Identifier: Apache-2.0
// Pose and footprint text of footprint_format.h.
#include "apps/semap/footprint_format.h"

#include <algorithm>
#include <vector>

#include "core/common/error.h"
#include "core/query/query.h"

namespace semap::apps {
namespace {

std::string Coordinates(const Vec2& p, const char* sep) {
  return FormatNumber(p.x()) + sep + FormatNumber(p.y());
}

std::string WktPoints(const std::vector<Vec2>& points, bool close) {
  std::string out;
  for (const Vec2& p : points) {
    if (!out.empty()) out += ", ";
    out += Coordinates(p, " ");
  }
  if (close) out += ", " + Coordinates(points.front(), " ");
  return out;
}

// [x, y] in the map frame, or [longitude, latitude] (RFC 7946's order).
std::string JsonPosition(const Vec2& p, const GeodeticOrigin* wgs84) {
  if (wgs84 == nullptr) return "[" + Coordinates(p, ",") + "]";
  const GeodeticPoint g = MapToGeodetic(*wgs84, Vec3(p.x(), p.y(), 0.0));
  return "[" + FormatNumber(g.lon) + "," + FormatNumber(g.lat) + "]";
}

std::string JsonPositions(const std::vector<Vec2>& points, bool close,
                          const GeodeticOrigin* wgs84) {
  std::string out = "[";
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) out += ",";
    out += JsonPosition(points[i], wgs84);
  }
  if (close) out += "," + JsonPosition(points.front(), wgs84);
  return out + "]";
}

}  // namespace

FootprintFormat ParseFootprintFormat(const std::string& name,
                                     const std::string& option) {
  if (name == "wkt") return FootprintFormat::kWkt;
  if (name == "geojson") return FootprintFormat::kGeoJson;
  throw Error(ErrorCode::kBadValue, option,
              "unknown geometry format \"" + name + "\" (wkt or geojson)");
}

std::string PoseJson(const Transform& X_WP) {
  const Vec3 p = X_WP.translation();
  const Eigen::Quaterniond q(X_WP.rotation());
  return "{\"xyz\":[" + FormatNumber(p.x()) + "," + FormatNumber(p.y()) + "," +
         FormatNumber(p.z()) + "],\"quat\":[" + FormatNumber(q.x()) + "," +
         FormatNumber(q.y()) + "," + FormatNumber(q.z()) + "," +
         FormatNumber(q.w()) + "]}";
}

std::string HullWkt(const ConvexHull2& hull) {
  const std::vector<Vec2>& pts = hull.points;
  if (pts.empty()) return "POLYGON EMPTY";
  if (pts.size() == 1) return "POINT (" + Coordinates(pts[0], " ") + ")";
  if (pts.size() == 2) return "LINESTRING (" + WktPoints(pts, false) + ")";
  return "POLYGON ((" + WktPoints(pts, true) + "))";
}

std::string HullGeoJson(const ConvexHull2& hull, const GeodeticOrigin* wgs84) {
  const std::vector<Vec2>& pts = hull.points;
  if (pts.empty()) return "null";
  if (pts.size() == 1) {
    return "{\"type\":\"Point\",\"coordinates\":" + JsonPosition(pts[0], wgs84) +
           "}";
  }
  if (pts.size() == 2) {
    return "{\"type\":\"LineString\",\"coordinates\":" +
           JsonPositions(pts, false, wgs84) + "}";
  }
  return "{\"type\":\"Polygon\",\"coordinates\":[" +
         JsonPositions(pts, true, wgs84) + "]}";
}

const Transform& PartyPose(const World& world, const Party& party) {
  const Instance& inst = world.instance(party.instance);
  if (party.link < 0) return world.world_pose(party.instance);
  return world.frame_tree().world_pose(inst.link_frame(party.link));
}

const ConvexHull2& PartyFootprint(const World& world, const Party& party) {
  const GeometrySet* set = party.link < 0
                               ? world.geometry(party.instance)
                               : world.link_geometry(party.instance, party.link);
  static const ConvexHull2 kEmpty;
  return set ? set->hull2 : kEmpty;
}

std::string FootprintJson(const ConvexHull2& hull, FootprintFormat format) {
  return format == FootprintFormat::kWkt ? JsonQuote(HullWkt(hull))
                                         : HullGeoJson(hull);
}

std::string FootprintText(const ConvexHull2& hull, FootprintFormat format) {
  return format == FootprintFormat::kWkt ? HullWkt(hull) : HullGeoJson(hull);
}

std::string WorldGeoJson(const World& world, bool wgs84) {
  const GeodeticOrigin* origin = nullptr;
  if (wgs84) {
    if (!world.geodetic_origin()) {
      throw Error(ErrorCode::kInvalidState, "--wgs84",
                  "the scene has no geodetic_origin, so its map frame has no "
                  "WGS84 coordinates");
    }
    origin = &*world.geodetic_origin();
  }
  std::vector<InstanceId> ids(world.instances().begin(),
                              world.instances().end());
  std::sort(ids.begin(), ids.end(), [&](InstanceId a, InstanceId b) {
    return world.instance(a).name() < world.instance(b).name();
  });
  std::string out = "{\"type\":\"FeatureCollection\",\"features\":[";
  for (size_t i = 0; i < ids.size(); ++i) {
    const Instance& inst = world.instance(ids[i]);
    const Model& model = world.model(inst.model());
    if (i > 0) out += ",";
    out += "\n{\"type\":\"Feature\",\"id\":" + JsonQuote(inst.name()) +
           ",\"geometry\":" +
           HullGeoJson(PartyFootprint(world, {ids[i], -1}), origin) +
           ",\"properties\":{\"name\":" + JsonQuote(inst.name()) +
           ",\"class\":" + JsonQuote(model.class_name) +
           ",\"model\":" + JsonQuote(model.name) + "}}";
  }
  return out + "\n]}\n";
}

}  // namespace semap::apps

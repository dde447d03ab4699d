// SPDX-License-Identifier: Apache-2.0
// Geodetic conversions of geodetic.h through GeographicLib's LocalCartesian
// (WGS84).
#include "core/common/geodetic.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace semap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// Step (degrees) used to find the local north and east directions at a fix.
constexpr double kStepDeg = 1e-6;

GeographicLib::LocalCartesian Frame(const GeodeticOrigin& o) {
  return GeographicLib::LocalCartesian(o.lat, o.lon, o.alt);
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

Expected<void> CheckGeodetic(double lat, double lon, double alt,
                             const std::string& loc) {
  std::vector<ErrorInfo> errors;
  if (!std::isfinite(lat) || !std::isfinite(lon) || !std::isfinite(alt)) {
    errors.push_back({ErrorCode::kNotANumber, loc,
                      "lat, lon and alt must be finite numbers (got " +
                          Number(lat) + ", " + Number(lon) + ", " +
                          Number(alt) + ")"});
    return errors;
  }
  if (lat < -90.0 || lat > 90.0) {
    errors.push_back({ErrorCode::kBadValue, loc + ", lat",
                      "latitude " + Number(lat) +
                          " is outside [-90, 90] degrees"});
  }
  if (lon < -180.0 || lon > 180.0) {
    errors.push_back({ErrorCode::kBadValue, loc + ", lon",
                      "longitude " + Number(lon) +
                          " is outside [-180, 180] degrees"});
  }
  if (std::abs(alt) >= 1e7) {
    errors.push_back({ErrorCode::kBadValue, loc + ", alt",
                      "altitude " + Number(alt) +
                          " m is not within 1e7 m of the ellipsoid"});
  }
  if (!errors.empty()) return errors;
  return {};
}

Vec3 GeodeticToMap(const GeodeticOrigin& origin, double lat, double lon,
                   double alt) {
  double x = 0, y = 0, z = 0;
  Frame(origin).Forward(lat, lon, alt, x, y, z);
  return Vec3(x, y, z);
}

GeodeticPoint MapToGeodetic(const GeodeticOrigin& origin, const Vec3& p_M) {
  GeodeticPoint g;
  Frame(origin).Reverse(p_M.x(), p_M.y(), p_M.z(), g.lat, g.lon, g.alt);
  return g;
}

Expected<Transform> GnssPose(const GeodeticOrigin& origin, const GnssFix& fix,
                             const std::string& loc) {
  Expected<void> ok = CheckGeodetic(fix.lat, fix.lon, fix.alt, loc);
  if (!ok) return ok.errors();
  if (fix.heading && !std::isfinite(*fix.heading)) {
    return ErrorInfo{ErrorCode::kNotANumber, loc + ", heading",
                     "heading must be a finite number of degrees (got " +
                         Number(*fix.heading) + ")"};
  }
  const GeographicLib::LocalCartesian frame = Frame(origin);
  double x = 0, y = 0, z = 0;
  frame.Forward(fix.lat, fix.lon, fix.alt, x, y, z);
  const Vec3 p(x, y, z);
  Transform X = Transform::Identity();
  X.translation() = p;
  if (!fix.heading) return X;
  // Local north and east at the fix, as map-frame directions (a step
  // towards the pole is taken the other way at the poles themselves).
  const double dlat = fix.lat > 89.0 ? -kStepDeg : kStepDeg;
  double nx = 0, ny = 0, nz = 0, ex = 0, ey = 0, ez = 0;
  frame.Forward(fix.lat + dlat, fix.lon, fix.alt, nx, ny, nz);
  frame.Forward(fix.lat, fix.lon + kStepDeg, fix.alt, ex, ey, ez);
  Vec3 north = (Vec3(nx, ny, nz) - p) * (dlat > 0 ? 1.0 : -1.0);
  Vec3 east = Vec3(ex, ey, ez) - p;
  north.z() = 0.0;
  east.z() = 0.0;
  const double h = *fix.heading * kDegree;
  Vec3 dir = std::cos(h) * north.normalized() + std::sin(h) * east.normalized();
  const double yaw = std::atan2(dir.y(), dir.x());
  X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return X;
}

}  // namespace semap

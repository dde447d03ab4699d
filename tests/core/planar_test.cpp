// SPDX-License-Identifier: Apache-2.0
// Tests of the 2D metric and topological tests (core/spatial/planar.cpp):
// hand-checked cases for every kind pair and every function with the OGC
// boundary conventions (a box on the inner boundary is inside, a point on the
// boundary is not, touching squares touch, identical squares are equal, an
// object in the notch of an L-shaped room is outside the room but inside its
// hull), footprints of box, extruded-L, tilted and vertical-plane meshes,
// DE-9IM strings as PostGIS gives them, and randomized comparisons of the
// convex fast paths and the footprint path with Boost.Geometry used directly
// as an oracle (docs/tests.md, section "2D").
#include "core/spatial/planar_internal.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <variant>
#include <vector>

// Boost.Geometry's own code gives false -Wmaybe-uninitialized positives.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh.h"

namespace semap::internal {
namespace {

namespace bg = boost::geometry;
using GK = GeometryKind;

// Distances of the fast paths and of Boost may differ by rounding only.
constexpr double kDistanceTolerance = 1e-12;

constexpr GK kConvexKinds[] = {GK::kPosition2d, GK::kAabb2d, GK::kObb2d,
                               GK::kHull2d};
constexpr GK kAreaKinds[] = {GK::kAabb2d, GK::kObb2d, GK::kHull2d,
                             GK::kFootprint2d};

GeometrySet MakeSet(const TriangleMesh& mesh,
                    const Transform& X = Transform::Identity()) {
  return TransformGeometrySet(
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(mesh)), X);
}

Transform Pose(double x, double y, double z = 0.0, double roll = 0.0,
               double pitch = 0.0, double yaw = 0.0) {
  return MakeTransformRpy(Vec3(x, y, z), {roll, pitch, yaw});
}

TriangleMesh BoxMesh(double sx, double sy, double sz = 1.0) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(sx, sy, sz);
  return Tessellate(s);
}

// Axis-aligned box [x0,x1]x[y0,y1]x[0,1] as a set (box mesh, translated).
GeometrySet Rect(double x0, double y0, double x1, double y1) {
  return MakeSet(BoxMesh(x1 - x0, y1 - y0),
                 Pose(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5));
}

TriangleMesh PolygonMesh(const std::vector<Vec2>& pts, double height) {
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.polygon = pts;
  s.height = height;
  return Tessellate(s);
}

// The L-shaped room: [0,4]x[0,4] without the notch [2,4]x[2,4].
const std::vector<Vec2>& LPoints() {
  static const std::vector<Vec2> pts = {{0, 0}, {4, 0}, {4, 2},
                                        {2, 2}, {2, 4}, {0, 4}};
  return pts;
}

Operand Op(const GeometrySet& set, GK kind, std::string name = "") {
  return Operand{&set, kind, std::move(name)};
}

// A single point as a set (a one-vertex mesh), for position2d.
GeometrySet PointSet(double x, double y) {
  return MakeSet(BoxMesh(0.1, 0.1), Pose(x, y));
}

// ---------------------------------------------------------------------------
// The oracle: Boost.Geometry on its own point type, built from the raw data.

using OPoint = bg::model::d2::point_xy<double>;
using OPolygon = bg::model::polygon<OPoint>;  // clockwise, closed
using OLine = bg::model::linestring<OPoint>;
using OGeom = std::variant<OPoint, OLine, OPolygon>;

OGeom FromPoints(std::vector<Vec2> pts) {
  // Distinct points of a convex outline, in order.
  std::vector<Vec2> d;
  for (const Vec2& p : pts) {
    if (std::find(d.begin(), d.end(), p) == d.end()) d.push_back(p);
  }
  if (d.size() == 1) return OPoint(d[0].x(), d[0].y());
  if (d.size() == 2) {
    return OLine{OPoint(d[0].x(), d[0].y()), OPoint(d[1].x(), d[1].y())};
  }
  OPolygon poly;
  for (const Vec2& p : d) poly.outer().emplace_back(p.x(), p.y());
  bg::correct(poly);
  return poly;
}

OGeom Oracle(const GeometrySet& set, GK kind) {
  switch (kind) {
    case GK::kPosition2d:
      return OPoint(set.position.x(), set.position.y());
    case GK::kAabb2d:
      return FromPoints({set.aabb2.min, Vec2(set.aabb2.max.x(), set.aabb2.min.y()),
                         set.aabb2.max, Vec2(set.aabb2.min.x(), set.aabb2.max.y())});
    case GK::kObb2d: {
      const auto c = set.obb2.Corners();
      return FromPoints({c.begin(), c.end()});
    }
    case GK::kHull2d:
      return FromPoints(set.hull2.points);
    default:
      ADD_FAILURE() << "no oracle for " << ToString(kind);
      return OPoint(0, 0);
  }
}

std::string OracleMatrix(const OGeom& a, const OGeom& b) {
  return std::visit(
      [](const auto& x, const auto& y) { return bg::relation(x, y).str(); }, a,
      b);
}

double OracleDistance(const OGeom& a, const OGeom& b) {
  return std::visit(
      [](const auto& x, const auto& y) {
        return static_cast<double>(bg::distance(x, y));
      },
      a, b);
}

bool MatrixWithin(const std::string& m) {
  return m[0] != 'F' && m[2] == 'F' && m[5] == 'F';
}
bool MatrixIntersects(const std::string& m) {
  return m[0] != 'F' || m[1] != 'F' || m[3] != 'F' || m[4] != 'F';
}
bool MatrixTouches(const std::string& m) {
  return m[0] == 'F' && (m[1] != 'F' || m[3] != 'F' || m[4] != 'F');
}
bool MatrixEquals(const std::string& m) {
  return m[0] != 'F' && m[2] == 'F' && m[5] == 'F' && m[6] == 'F' &&
         m[7] == 'F';
}

// ---------------------------------------------------------------------------
// Hand-checked topology.

TEST(PlanarTopology, BoxOnInnerBoundaryIsInside) {
  const GeometrySet room = Rect(0, 0, 4, 4);
  const GeometrySet box = Rect(0, 1, 1, 2);  // rests on the wall x = 0
  for (GK rk : kAreaKinds) {
    for (GK bk : kAreaKinds) {
      SCOPED_TRACE(std::string(ToString(bk)) + " in " + ToString(rk));
      EXPECT_TRUE(Inside2d(Op(box, bk), Op(room, rk)));
      EXPECT_FALSE(Inside2d(Op(room, rk), Op(box, bk)));
      EXPECT_TRUE(Intersects2d(Op(box, bk), Op(room, rk)));
      EXPECT_FALSE(Touches2d(Op(box, bk), Op(room, rk)));
      EXPECT_FALSE(Equals2d(Op(box, bk), Op(room, rk)));
      EXPECT_EQ(Relate2dMatrix(Op(box, bk), Op(room, rk)), "2FF11F212");
    }
  }
}

TEST(PlanarTopology, PointOnBoundaryIsNotInsideButTouches) {
  const GeometrySet room = Rect(0, 0, 4, 4);
  const GeometrySet on_wall = PointSet(0, 2);
  const GeometrySet on_corner = PointSet(4, 4);
  const GeometrySet inner = PointSet(1, 3);
  const GeometrySet outer = PointSet(5, 3);
  for (GK rk : kAreaKinds) {
    SCOPED_TRACE(ToString(rk));
    const Operand r = Op(room, rk);
    for (const GeometrySet* p : {&on_wall, &on_corner}) {
      const Operand q = Op(*p, GK::kPosition2d);
      EXPECT_FALSE(Inside2d(q, r));
      EXPECT_TRUE(Touches2d(q, r));
      EXPECT_TRUE(Touches2d(r, q));
      EXPECT_TRUE(Intersects2d(q, r));
      EXPECT_EQ(MinDistance2d(q, r), 0.0);
      EXPECT_EQ(Relate2dMatrix(q, r), "F0FFFF212");
    }
    const Operand in = Op(inner, GK::kPosition2d);
    EXPECT_TRUE(Inside2d(in, r));
    EXPECT_FALSE(Touches2d(in, r));
    EXPECT_EQ(MinDistance2d(in, r), 0.0);  // solids: inside is distance 0
    EXPECT_EQ(Relate2dMatrix(in, r), "0FFFFF212");
    const Operand out = Op(outer, GK::kPosition2d);
    EXPECT_FALSE(Intersects2d(out, r));
    EXPECT_FALSE(Touches2d(out, r));
    EXPECT_DOUBLE_EQ(MinDistance2d(out, r), 1.0);
  }
}

TEST(PlanarTopology, PointsAndPoints) {
  const GeometrySet a = PointSet(1, 2), b = PointSet(1, 2), c = PointSet(4, 6);
  const Operand pa = Op(a, GK::kPosition2d), pb = Op(b, GK::kPosition2d),
                pc = Op(c, GK::kPosition2d);
  EXPECT_TRUE(Equals2d(pa, pb));
  EXPECT_TRUE(Inside2d(pa, pb));
  EXPECT_TRUE(Intersects2d(pa, pb));
  EXPECT_FALSE(Touches2d(pa, pb));  // points have no boundary
  EXPECT_EQ(Relate2dMatrix(pa, pb), "0FFFFFFF2");
  EXPECT_FALSE(Intersects2d(pa, pc));
  EXPECT_DOUBLE_EQ(MinDistance2d(pa, pc), 5.0);
  EXPECT_DOUBLE_EQ(MaxDistance2d(pa, pc), 5.0);
  EXPECT_EQ(Relate2dMatrix(pa, pc), "FF0FFF0F2");
}

TEST(PlanarTopology, TouchingSquaresTouch) {
  const GeometrySet a = Rect(0, 0, 1, 1);
  const GeometrySet edge = Rect(1, 0, 2, 1);
  const GeometrySet corner = Rect(1, 1, 2, 2);
  for (GK ka : kAreaKinds) {
    for (GK kb : kAreaKinds) {
      SCOPED_TRACE(std::string(ToString(ka)) + " / " + ToString(kb));
      for (const GeometrySet* b : {&edge, &corner}) {
        EXPECT_TRUE(Touches2d(Op(a, ka), Op(*b, kb)));
        EXPECT_TRUE(Intersects2d(Op(a, ka), Op(*b, kb)));
        EXPECT_FALSE(Inside2d(Op(a, ka), Op(*b, kb)));
        EXPECT_FALSE(Equals2d(Op(a, ka), Op(*b, kb)));
        EXPECT_EQ(MinDistance2d(Op(a, ka), Op(*b, kb)), 0.0);
      }
      EXPECT_EQ(Relate2dMatrix(Op(a, ka), Op(edge, kb)), "FF2F11212");
      EXPECT_EQ(Relate2dMatrix(Op(a, ka), Op(corner, kb)), "FF2F01212");
    }
  }
}

TEST(PlanarTopology, IdenticalSquaresAreEqual) {
  const GeometrySet a = Rect(0, 0, 2, 2);
  const GeometrySet b = MakeSet(BoxMesh(2, 2, 5), Pose(1, 1, 7));
  for (GK ka : kAreaKinds) {
    for (GK kb : kAreaKinds) {
      SCOPED_TRACE(std::string(ToString(ka)) + " / " + ToString(kb));
      EXPECT_TRUE(Equals2d(Op(a, ka), Op(b, kb)));
      EXPECT_TRUE(Inside2d(Op(a, ka), Op(b, kb)));  // equal sets are within
      EXPECT_TRUE(Intersects2d(Op(a, ka), Op(b, kb)));
      EXPECT_FALSE(Touches2d(Op(a, ka), Op(b, kb)));
      EXPECT_EQ(Relate2dMatrix(Op(a, ka), Op(b, kb)), "2FFF1FFF2");
    }
  }
}

TEST(PlanarTopology, De9imStringsAsPostgis) {
  const GeometrySet a = Rect(0, 0, 1, 1);
  const GeometrySet far = Rect(3, 0, 4, 1);
  const GeometrySet big = Rect(-1, -1, 3, 3);
  const GeometrySet half = Rect(0.5, 0.5, 1.5, 1.5);
  for (GK ka : kAreaKinds) {
    for (GK kb : kAreaKinds) {
      SCOPED_TRACE(std::string(ToString(ka)) + " / " + ToString(kb));
      EXPECT_EQ(Relate2dMatrix(Op(a, ka), Op(far, kb)), "FF2FF1212");
      EXPECT_EQ(Relate2dMatrix(Op(a, ka), Op(big, kb)), "2FF1FF212");
      EXPECT_EQ(Relate2dMatrix(Op(big, kb), Op(a, ka)), "212FF1FF2");
      EXPECT_EQ(Relate2dMatrix(Op(a, ka), Op(half, kb)), "212101212");
    }
  }
}

TEST(PlanarTopology, LShapedRoomNotch) {
  const GeometrySet room = MakeSet(PolygonMesh(LPoints(), 3.0));
  // In the notch [2,4]^2 and inside the hull (its edge x + y = 6).
  const GeometrySet notch = Rect(2.25, 2.25, 2.75, 2.75);
  const GeometrySet corner = Rect(1, 1, 1.5, 1.5);
  const GeometrySet across = Rect(1.5, 2.5, 2.5, 3.0);  // over the inner wall
  const Operand fp = Op(room, GK::kFootprint2d, "room");
  const Operand hull = Op(room, GK::kHull2d, "room");
  for (GK k : {GK::kPosition2d, GK::kAabb2d, GK::kObb2d, GK::kHull2d,
               GK::kFootprint2d}) {
    SCOPED_TRACE(ToString(k));
    const Operand n = Op(notch, k, "notch");
    EXPECT_FALSE(Inside2d(n, fp));
    EXPECT_FALSE(Intersects2d(n, fp));
    EXPECT_TRUE(Inside2d(n, hull));
    const double d = k == GK::kPosition2d ? 0.5 : 0.25;
    EXPECT_DOUBLE_EQ(MinDistance2d(n, fp), d);
    EXPECT_DOUBLE_EQ(ShortestLine2d(n, fp).length(), d);
    EXPECT_EQ(MinDistance2d(n, hull), 0.0);
    EXPECT_TRUE(Inside2d(Op(corner, k), fp));
    EXPECT_TRUE(Intersects2d(Op(across, k), fp));
    // (its centre (2, 2.75) lies on the inner wall, not inside either)
    EXPECT_FALSE(Inside2d(Op(across, k), fp));
    EXPECT_EQ(Relate2dMatrix(n, fp),
              k == GK::kPosition2d ? "FF0FFF212" : "FF2FF1212");
  }
  // The room is within its hull, not equal to it.
  EXPECT_TRUE(Inside2d(fp, hull));
  EXPECT_FALSE(Inside2d(hull, fp));
  EXPECT_FALSE(Equals2d(fp, hull));
  EXPECT_EQ(Relate2dMatrix(fp, hull), "2FF11F212");
}

TEST(PlanarTopology, DegenerateBoxesAreSegmentsAndPoints) {
  // A vertical plane x in [0, 2], y = 1: its aabb2/obb2/hull2 are a segment.
  TriangleMesh plane;
  plane.vertices = {{0, 1, 0}, {2, 1, 0}, {2, 1, 1}, {0, 1, 1}};
  plane.triangles = {{0, 1, 2}, {0, 2, 3}};
  const GeometrySet wall = MakeSet(plane);
  // A vertical line segment: every 2D kind is the point (3, 3).
  TriangleMesh pole;
  pole.vertices = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}};
  pole.triangles = {{0, 1, 2}};
  const GeometrySet post = MakeSet(pole, Pose(3, 3));
  const GeometrySet square = Rect(0, 0, 2, 2);  // wall crosses it: y = 1
  const GeometrySet below = Rect(0, 0, 2, 1);   // wall on its top edge
  for (GK k : {GK::kAabb2d, GK::kObb2d, GK::kHull2d, GK::kFootprint2d}) {
    SCOPED_TRACE(ToString(k));
    const Operand w = Op(wall, k, "wall");
    EXPECT_TRUE(Inside2d(w, Op(square, GK::kAabb2d)));
    EXPECT_EQ(Relate2dMatrix(w, Op(square, GK::kAabb2d)), "1FFF0F212");
    EXPECT_FALSE(Inside2d(w, Op(below, GK::kAabb2d)));
    EXPECT_TRUE(Touches2d(w, Op(below, GK::kAabb2d)));
    EXPECT_EQ(Relate2dMatrix(w, Op(below, GK::kAabb2d)), "F1FF0F212");
    EXPECT_TRUE(Equals2d(w, Op(wall, GK::kHull2d)));
    EXPECT_EQ(Relate2dMatrix(w, Op(wall, GK::kAabb2d)), "1FFF0FFF2");
    EXPECT_FALSE(Equals2d(w, Op(square, GK::kAabb2d)));
    EXPECT_DOUBLE_EQ(MaxDistance2d(w, Op(wall, GK::kHull2d)), 2.0);
    const Operand p = Op(post, k, "post");
    EXPECT_TRUE(Equals2d(p, Op(post, GK::kPosition2d)));
    EXPECT_EQ(Relate2dMatrix(p, Op(post, GK::kPosition2d)), "0FFFFFFF2");
    EXPECT_DOUBLE_EQ(MinDistance2d(p, w), std::hypot(1.0, 2.0));
    // Segment end points are its boundary; its middle is its interior.
    const GeometrySet end = PointSet(2, 1), mid = PointSet(1, 1);
    EXPECT_TRUE(Touches2d(Op(end, GK::kPosition2d), w));
    EXPECT_FALSE(Inside2d(Op(end, GK::kPosition2d), w));
    EXPECT_TRUE(Inside2d(Op(mid, GK::kPosition2d), w));
    EXPECT_FALSE(Touches2d(Op(mid, GK::kPosition2d), w));
  }
}

TEST(PlanarTopology, RoundingSliversAreSegments) {
  // A wall of length 2 yawed by pi/2 through roll-pitch-yaw: its aabb2 is
  // 2 long and cos(pi/2) * 2 = 1.2e-16 wide. Within the flatness tolerance
  // it is the segment it stands for, not a sliver polygon (Boost's relate
  // gives nonsense for such slivers).
  TriangleMesh plane;
  plane.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 0, 1}, {0, 0, 1}};
  plane.triangles = {{0, 1, 2}, {0, 2, 3}};
  const GeometrySet wall =
      MakeSet(plane, Pose(1, 0, 0, 0, 0, std::numbers::pi / 2));
  ASSERT_GT(wall.aabb2.max.x(), wall.aabb2.min.x());
  const GeometrySet room = Rect(-1, -1, 3, 3);
  const GeometrySet beside = Rect(1, 0, 2, 2);  // the wall on its edge x = 1
  for (GK k : {GK::kAabb2d, GK::kObb2d, GK::kHull2d, GK::kFootprint2d}) {
    SCOPED_TRACE(ToString(k));
    const Operand w = Op(wall, k);
    EXPECT_EQ(Relate2dMatrix(w, Op(room, GK::kAabb2d)), "1FF0FF212");
    EXPECT_TRUE(Inside2d(w, Op(room, GK::kAabb2d)));
    EXPECT_FALSE(Inside2d(Op(room, GK::kAabb2d), w));
  }
  // aabb2d collapses onto its min side, x = 1 exactly: on the edge of
  // `beside`. (The other kinds keep the rounded end point 2.2e-16 inside.)
  const Operand w = Op(wall, GK::kAabb2d);
  EXPECT_TRUE(Touches2d(w, Op(beside, GK::kAabb2d)));
  EXPECT_FALSE(Inside2d(w, Op(beside, GK::kAabb2d)));
  EXPECT_EQ(Relate2dMatrix(w, Op(beside, GK::kAabb2d)), "F1FF0F212");
}

// ---------------------------------------------------------------------------
// Metric tests.

TEST(PlanarMetric, DistancesOfSquares) {
  const GeometrySet a = Rect(0, 0, 1, 1);
  const GeometrySet b = Rect(2, 0, 3, 1);
  const GeometrySet c = Rect(4, 5, 5, 6);  // diagonal from a: (1,1)-(4,5)
  const GeometrySet inner = Rect(0.25, 0.25, 0.5, 0.5);
  for (GK ka : kAreaKinds) {
    for (GK kb : kAreaKinds) {
      SCOPED_TRACE(std::string(ToString(ka)) + " / " + ToString(kb));
      EXPECT_DOUBLE_EQ(MinDistance2d(Op(a, ka), Op(b, kb)), 1.0);
      EXPECT_DOUBLE_EQ(MaxDistance2d(Op(a, ka), Op(b, kb)), std::sqrt(10.0));
      EXPECT_DOUBLE_EQ(MinDistance2d(Op(a, ka), Op(c, kb)), 5.0);
      EXPECT_DOUBLE_EQ(MaxDistance2d(Op(a, ka), Op(c, kb)),
                       std::hypot(5.0, 6.0));
      EXPECT_EQ(MinDistance2d(Op(inner, ka), Op(a, kb)), 0.0);
      EXPECT_DOUBLE_EQ(MaxDistance2d(Op(inner, ka), Op(a, kb)),
                       std::hypot(0.75, 0.75));
      const ShortestLine l = ShortestLine2d(Op(a, ka), Op(c, kb));
      EXPECT_TRUE(l.from.isApprox(Vec3(1, 1, 0)));
      EXPECT_TRUE(l.to.isApprox(Vec3(4, 5, 0)));
      const ShortestLine m = ShortestLine2d(Op(a, ka), Op(b, kb));
      EXPECT_DOUBLE_EQ(m.from.x(), 1.0);
      EXPECT_DOUBLE_EQ(m.to.x(), 2.0);
      EXPECT_DOUBLE_EQ(m.from.y(), m.to.y());
      const ShortestLine o = ShortestLine2d(Op(inner, ka), Op(a, kb));
      EXPECT_EQ(o.from, o.to);
    }
  }
}

TEST(PlanarMetric, ShortestLineOfIntersectingOperandsIsACommonPoint) {
  const GeometrySet room = MakeSet(PolygonMesh(LPoints(), 3.0));
  const GeometrySet cross = Rect(1.5, -1, 1.75, 5);  // crosses the L, no
                                                     // vertex inside either
  for (GK k : {GK::kAabb2d, GK::kObb2d, GK::kHull2d, GK::kFootprint2d}) {
    SCOPED_TRACE(ToString(k));
    const ShortestLine l =
        ShortestLine2d(Op(cross, k), Op(room, GK::kFootprint2d));
    EXPECT_EQ(l.from, l.to);
    EXPECT_EQ(l.from.z(), 0.0);
    const GeometrySet p = PointSet(l.from.x(), l.from.y());
    EXPECT_TRUE(Intersects2d(Op(p, GK::kPosition2d), Op(cross, k)));
    EXPECT_TRUE(
        Intersects2d(Op(p, GK::kPosition2d), Op(room, GK::kFootprint2d)));
  }
}

TEST(PlanarMetric, PointInNotchIsNearestToInnerCorner) {
  const GeometrySet room = MakeSet(PolygonMesh(LPoints(), 3.0));
  const GeometrySet p = PointSet(3, 3);
  const Operand fp = Op(room, GK::kFootprint2d);
  const ShortestLine l = ShortestLine2d(Op(p, GK::kPosition2d), fp);
  EXPECT_DOUBLE_EQ(l.length(), 1.0);
  EXPECT_DOUBLE_EQ(MinDistance2d(Op(p, GK::kPosition2d), fp), 1.0);
  EXPECT_DOUBLE_EQ(MaxDistance2d(Op(p, GK::kPosition2d), fp),
                   std::hypot(3.0, 3.0));
  // Unaffected by the room's own hull, which covers the notch.
  EXPECT_EQ(MinDistance2d(Op(p, GK::kPosition2d), Op(room, GK::kHull2d)), 0.0);
}

// ---------------------------------------------------------------------------
// Footprints.

TEST(PlanarFootprint, BoxMeshFootprintIsItsRectangle) {
  const GeometrySet at_origin = MakeSet(BoxMesh(2, 1, 3));
  EXPECT_TRUE(Equals2d(Op(at_origin, GK::kFootprint2d),
                       Op(at_origin, GK::kAabb2d)));
  const GeometrySet placed = MakeSet(BoxMesh(2, 1, 3), Pose(5, -2, 1, 0, 0, 0.3));
  EXPECT_TRUE(
      Equals2d(Op(placed, GK::kFootprint2d), Op(placed, GK::kHull2d)));
  EXPECT_EQ(Relate2dMatrix(Op(placed, GK::kFootprint2d), Op(placed, GK::kHull2d)),
            "2FFF1FFF2");
  EXPECT_FALSE(
      Equals2d(Op(placed, GK::kFootprint2d), Op(placed, GK::kAabb2d)));
  EXPECT_TRUE(
      Inside2d(Op(placed, GK::kFootprint2d), Op(placed, GK::kAabb2d)));
  EXPECT_NEAR(MaxDistance2d(Op(placed, GK::kFootprint2d),
                            Op(placed, GK::kFootprint2d)),
              std::sqrt(5.0), 1e-12);
}

TEST(PlanarFootprint, ExtrudedLFootprintIsTheL) {
  // The same L as a flat single-sided mesh split differently (two
  // rectangles, four triangles) and as extruded rooms of other heights.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {0, 2, 0},
                   {2, 2, 0}, {2, 4, 0}, {0, 4, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}, {3, 4, 5}, {3, 5, 6}};
  const GeometrySet expected = MakeSet(flat);
  std::vector<Vec2> clockwise(LPoints().rbegin(), LPoints().rend());
  for (const auto& [pts, h] :
       {std::pair{LPoints(), 3.0}, std::pair{clockwise, 0.5}}) {
    const GeometrySet room = MakeSet(PolygonMesh(pts, h));
    EXPECT_TRUE(Equals2d(Op(room, GK::kFootprint2d),
                         Op(expected, GK::kFootprint2d)));
    EXPECT_FALSE(
        Equals2d(Op(room, GK::kFootprint2d), Op(room, GK::kHull2d)));
  }
  // Yawed and moved: the mapped footprint is the mapped L.
  const Transform X = Pose(10, 20, 0, 0, 0, std::numbers::pi / 2);
  const GeometrySet moved = MakeSet(PolygonMesh(LPoints(), 3.0), X);
  const GeometrySet moved_flat = MakeSet(flat, X);
  EXPECT_TRUE(Equals2d(Op(moved, GK::kFootprint2d),
                       Op(moved_flat, GK::kFootprint2d)));
  // Rotated by pi/2: the notch [2,4]^2 goes to [6,8]x[22,24].
  const GeometrySet in_notch = PointSet(7, 23), in_room = PointSet(9, 21);
  EXPECT_FALSE(Intersects2d(Op(in_notch, GK::kPosition2d),
                            Op(moved, GK::kFootprint2d)));
  EXPECT_TRUE(
      Inside2d(Op(in_room, GK::kPosition2d), Op(moved, GK::kFootprint2d)));
  // Upside down (roll pi keeps the z axis, mirrored footprint).
  const GeometrySet flipped =
      MakeSet(PolygonMesh(LPoints(), 3.0), Pose(0, 0, 3, std::numbers::pi));
  const GeometrySet mirror_notch = PointSet(3, -3), mirror_room = PointSet(1, -3);
  EXPECT_FALSE(Intersects2d(Op(mirror_notch, GK::kPosition2d),
                            Op(flipped, GK::kFootprint2d)));
  EXPECT_TRUE(Inside2d(Op(mirror_room, GK::kPosition2d),
                       Op(flipped, GK::kFootprint2d)));
}

TEST(PlanarFootprint, RoomWithCourtyardHasAHole) {
  // A ring-shaped building as two L's: the footprint has a hole.
  const std::vector<Vec2> l1 = {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}};
  const std::vector<Vec2> l2 = {{6, 0}, {6, 6}, {0, 6}, {0, 4},
                                {4, 4}, {4, 0}};
  TriangleMesh m = PolygonMesh(l1, 1.0);
  m.Append(PolygonMesh(l2, 2.0), Transform::Identity());
  const GeometrySet ring = MakeSet(m);
  const GeometrySet yard = Rect(2.5, 2.5, 3.5, 3.5);
  const GeometrySet full = Rect(2, 2, 4, 4);
  const Operand fp = Op(ring, GK::kFootprint2d);
  EXPECT_FALSE(Intersects2d(Op(yard, GK::kAabb2d), fp));
  EXPECT_DOUBLE_EQ(MinDistance2d(Op(yard, GK::kAabb2d), fp), 0.5);
  EXPECT_DOUBLE_EQ(ShortestLine2d(Op(yard, GK::kAabb2d), fp).length(), 0.5);
  EXPECT_TRUE(Touches2d(Op(full, GK::kAabb2d), fp));
  EXPECT_EQ(Relate2dMatrix(Op(full, GK::kAabb2d), fp), "FF2F1F212");
  EXPECT_TRUE(Inside2d(Op(yard, GK::kAabb2d), Op(ring, GK::kHull2d)));
}

TEST(PlanarFootprint, TiltedBodyFootprintFromMappedTriangles) {
  // Rolled 90 degrees the box (1, 2, 3) stands 3 wide in y; tilted 30
  // degrees its footprint is still its convex hull2d.
  const TriangleMesh box = BoxMesh(1, 2, 3);
  const GeometrySet rolled =
      MakeSet(box, Pose(0, 0, 0, std::numbers::pi / 2));
  EXPECT_TRUE(Equals2d(Op(rolled, GK::kFootprint2d), Op(rolled, GK::kAabb2d)));
  EXPECT_TRUE(Equals2d(Op(rolled, GK::kFootprint2d), Op(Rect(-0.5, -1.5, 0.5, 1.5), GK::kAabb2d)));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE(i);
    const GeometrySet tilted = MakeSet(
        box, Pose(1, 2, 3, angle(rng), angle(rng), angle(rng)));
    EXPECT_TRUE(
        Equals2d(Op(tilted, GK::kFootprint2d), Op(tilted, GK::kHull2d)));
  }
}

TEST(PlanarFootprint, VerticalPlaneFootprintIsALine) {
  // Two vertical walls meeting at a right angle, triangulated with a vertex
  // in the middle of one bottom edge: the footprint is the polyline
  // (0,0)-(2,0)-(2,1) (noded, so (1,0) is interior).
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {2, 0, 1},
                {2, 1, 0}, {2, 1, 1}};
  m.triangles = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}, {2, 5, 6}, {2, 6, 4}};
  const GeometrySet walls = MakeSet(m);
  const Operand fp = Op(walls, GK::kFootprint2d);
  const GeometrySet mid = PointSet(1, 0), corner = PointSet(2, 0),
                    end = PointSet(2, 1);
  EXPECT_TRUE(Inside2d(Op(mid, GK::kPosition2d), fp));
  EXPECT_TRUE(Inside2d(Op(corner, GK::kPosition2d), fp));
  EXPECT_TRUE(Touches2d(Op(end, GK::kPosition2d), fp));
  // hull2d is the triangle (0,0), (2,0), (2,1): the walls are two of its
  // edges, so they touch it and are not within it.
  EXPECT_FALSE(Inside2d(fp, Op(walls, GK::kHull2d)));
  EXPECT_TRUE(Touches2d(fp, Op(walls, GK::kHull2d)));
  EXPECT_EQ(Relate2dMatrix(fp, Op(walls, GK::kHull2d)), "F1FF0F212");
  EXPECT_DOUBLE_EQ(MaxDistance2d(fp, fp), std::sqrt(5.0));
}

TEST(PlanarFootprint, BodyWithoutTrianglesIsRejected) {
  TriangleMesh cloud;
  cloud.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const GeometrySet set = MakeSet(cloud);
  const GeometrySet other = Rect(0, 0, 1, 1);
  try {
    Intersects2d(Op(set, GK::kFootprint2d, "cloud"), Op(other, GK::kAabb2d));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cloud"));
  }
  GeometrySet empty;
  EXPECT_THROW(Inside2d(Op(empty, GK::kAabb2d), Op(other, GK::kAabb2d)),
               Error);
}

TEST(PlanarFootprint, CacheSurvivesMeshReplacement) {
  // A new mesh at possibly the same address must not see the old footprint.
  for (int i = 0; i < 50; ++i) {
    const double w = 1.0 + 0.1 * i;
    const GeometrySet s = MakeSet(BoxMesh(w, 1, 1));
    ASSERT_TRUE(Equals2d(Op(s, GK::kFootprint2d), Op(s, GK::kAabb2d))) << i;
  }
}

// ---------------------------------------------------------------------------
// Randomized comparison with Boost.Geometry.

// Yaw by q quarter turns with exact matrix entries (RotationFromRpy gives
// cos(pi/2) = 6e-17, which would move grid points off the grid).
Transform QuarterTurn(double x, double y, double z, int q) {
  const double c = q == 0 ? 1 : q == 2 ? -1 : 0;
  const double s = q == 1 ? 1 : q == 3 ? -1 : 0;
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return MakeTransform(Vec3(x, y, z), R);
}

// Random body: a box on a half-unit grid (often touching, equal or nested),
// sometimes yawed, sometimes a random point cloud hull or a vertical plane.
GeometrySet RandomSet(std::mt19937& rng) {
  std::uniform_int_distribution<int> grid(-4, 4), size(1, 4), pick(0, 9);
  const int choice = pick(rng);
  const double x = 0.5 * grid(rng), y = 0.5 * grid(rng);
  if (choice < 5) {
    return MakeSet(BoxMesh(0.5 * size(rng), 0.5 * size(rng)), Pose(x, y, 0.5));
  }
  if (choice < 6) {
    std::uniform_int_distribution<int> quarter(0, 3);
    return MakeSet(BoxMesh(0.5 * size(rng), 0.5 * size(rng)),
                   QuarterTurn(x, y, 0.5, quarter(rng)));
  }
  if (choice < 7) {
    std::uniform_real_distribution<double> yaw(-3.0, 3.0);
    return MakeSet(BoxMesh(0.5 * size(rng), 0.5 * size(rng)),
                   Pose(x, y, 0.5, 0, 0, yaw(rng)));
  }
  if (choice < 9) {
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    TriangleMesh m;
    for (int i = 0; i < 12; ++i) m.vertices.emplace_back(x + u(rng), y + u(rng), u(rng));
    for (uint32_t i = 0; i + 2 < 12; ++i) m.triangles.push_back({i, i + 1, i + 2});
    return MakeSet(m);
  }
  TriangleMesh plane;
  const double len = 0.5 * size(rng);
  plane.vertices = {{0, 0, 0}, {len, 0, 0}, {len, 0, 1}, {0, 0, 1}};
  plane.triangles = {{0, 1, 2}, {0, 2, 3}};
  std::uniform_int_distribution<int> quarter(0, 3);
  return MakeSet(plane, QuarterTurn(x, y, 0.0, quarter(rng)));
}

TEST(PlanarRandomized, ConvexFastPathsEqualBoost) {
  std::mt19937 rng(20240611);
  int touches = 0, insides = 0, equals = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const GeometrySet a = RandomSet(rng), b = RandomSet(rng);
    for (GK ka : kConvexKinds) {
      for (GK kb : kConvexKinds) {
        SCOPED_TRACE("iteration " + std::to_string(iter) + " " +
                     ToString(ka) + " / " + ToString(kb));
        const OGeom oa = Oracle(a, ka), ob = Oracle(b, kb);
        const std::string m = OracleMatrix(oa, ob);
        const Operand pa = Op(a, ka), pb = Op(b, kb);
        ASSERT_EQ(Relate2dMatrix(pa, pb), m);
        ASSERT_EQ(Inside2d(pa, pb), MatrixWithin(m)) << m;
        ASSERT_EQ(Intersects2d(pa, pb), MatrixIntersects(m)) << m;
        ASSERT_EQ(Touches2d(pa, pb), MatrixTouches(m)) << m;
        ASSERT_EQ(Equals2d(pa, pb), MatrixEquals(m)) << m;
        const double d = OracleDistance(oa, ob);
        ASSERT_NEAR(MinDistance2d(pa, pb), d, kDistanceTolerance * (1 + d));
        ASSERT_NEAR(ShortestLine2d(pa, pb).length(), d,
                    kDistanceTolerance * (1 + d));
        touches += MatrixTouches(m);
        insides += MatrixWithin(m);
        equals += MatrixEquals(m);
      }
    }
  }
  // The grid makes boundary cases common; make sure they were exercised.
  EXPECT_GT(touches, 100);
  EXPECT_GT(insides, 100);
  EXPECT_GT(equals, 10);
}

TEST(PlanarRandomized, GeneralPositionFastPathsEqualBoost) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-2.0, 2.0), s(0.1, 2.0),
      ang(-3.1, 3.1);
  for (int iter = 0; iter < 500; ++iter) {
    const GeometrySet a = MakeSet(BoxMesh(s(rng), s(rng)),
                                  Pose(u(rng), u(rng), 0, 0, 0, ang(rng)));
    const GeometrySet b = MakeSet(BoxMesh(s(rng), s(rng)),
                                  Pose(u(rng), u(rng), 0, 0, 0, ang(rng)));
    for (GK ka : kConvexKinds) {
      for (GK kb : kConvexKinds) {
        SCOPED_TRACE("iteration " + std::to_string(iter) + " " +
                     ToString(ka) + " / " + ToString(kb));
        const OGeom oa = Oracle(a, ka), ob = Oracle(b, kb);
        const std::string m = OracleMatrix(oa, ob);
        const Operand pa = Op(a, ka), pb = Op(b, kb);
        ASSERT_EQ(Inside2d(pa, pb), MatrixWithin(m)) << m;
        ASSERT_EQ(Intersects2d(pa, pb), MatrixIntersects(m)) << m;
        ASSERT_EQ(Touches2d(pa, pb), MatrixTouches(m)) << m;
        ASSERT_EQ(Equals2d(pa, pb), MatrixEquals(m)) << m;
        const double d = OracleDistance(oa, ob);
        ASSERT_NEAR(MinDistance2d(pa, pb), d, kDistanceTolerance * (1 + d));
      }
    }
  }
}

TEST(PlanarRandomized, FootprintPathEqualsBoostOnRooms) {
  // L rooms on the grid against grid boxes and points; the oracle is the L
  // polygon handed to Boost directly.
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> grid(-4, 4), quarter(0, 3);
  for (int iter = 0; iter < 200; ++iter) {
    const double rx = 0.5 * grid(rng), ry = 0.5 * grid(rng);
    const Transform X = QuarterTurn(rx, ry, 0.0, quarter(rng));
    const GeometrySet room = MakeSet(PolygonMesh(LPoints(), 2.5), X);
    OPolygon l;
    for (const Vec2& p : LPoints()) {
      const Vec3 q = X * Vec3(p.x(), p.y(), 0.0);
      l.outer().emplace_back(q.x(), q.y());
    }
    bg::correct(l);
    const OGeom ol = l;
    const GeometrySet b = RandomSet(rng);
    for (GK kb : kConvexKinds) {
      SCOPED_TRACE("iteration " + std::to_string(iter) + " " + ToString(kb));
      const OGeom ob = Oracle(b, kb);
      const Operand pr = Op(room, GK::kFootprint2d), pb = Op(b, kb);
      for (bool flip : {false, true}) {
        const Operand& x = flip ? pr : pb;
        const Operand& y = flip ? pb : pr;
        const std::string m = flip ? OracleMatrix(ol, ob) : OracleMatrix(ob, ol);
        ASSERT_EQ(Relate2dMatrix(x, y), m);
        ASSERT_EQ(Inside2d(x, y), MatrixWithin(m)) << m;
        ASSERT_EQ(Intersects2d(x, y), MatrixIntersects(m)) << m;
        ASSERT_EQ(Touches2d(x, y), MatrixTouches(m)) << m;
        ASSERT_EQ(Equals2d(x, y), MatrixEquals(m)) << m;
        const double d = OracleDistance(ob, ol);
        ASSERT_NEAR(MinDistance2d(x, y), d, kDistanceTolerance * (1 + d));
        ASSERT_NEAR(ShortestLine2d(x, y).length(), d,
                    kDistanceTolerance * (1 + d));
      }
    }
  }
}

TEST(PlanarRandomized, MaxDistanceIsTheLargestBoundaryPointDistance) {
  // Sampled along every edge of both operands (ends included), the largest
  // distance is MaxDistance2d; the footprint of a convex body gives the same
  // value as its hull2d.
  std::mt19937 rng(5);
  auto samples = [](const OGeom& g) {
    std::vector<Vec2> out;
    std::vector<Vec2> pts;
    std::visit(
        [&](const auto& x) {
          bg::for_each_point(x, [&](const OPoint& p) {
            pts.emplace_back(p.x(), p.y());
          });
        },
        g);
    out = pts;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      for (double t : {0.25, 0.5, 0.75}) {
        out.push_back((1 - t) * pts[i] + t * pts[i + 1]);
      }
    }
    return out;
  };
  for (int iter = 0; iter < 200; ++iter) {
    const GeometrySet a = RandomSet(rng), b = RandomSet(rng);
    for (GK ka : kConvexKinds) {
      for (GK kb : kConvexKinds) {
        SCOPED_TRACE("iteration " + std::to_string(iter) + " " +
                     ToString(ka) + " / " + ToString(kb));
        double best = 0.0;
        for (const Vec2& p : samples(Oracle(a, ka))) {
          for (const Vec2& q : samples(Oracle(b, kb))) {
            best = std::max(best, (p - q).norm());
          }
        }
        ASSERT_NEAR(MaxDistance2d(Op(a, ka), Op(b, kb)), best,
                    kDistanceTolerance * (1 + best));
      }
    }
    ASSERT_NEAR(MaxDistance2d(Op(a, GK::kFootprint2d), Op(b, GK::kHull2d)),
                MaxDistance2d(Op(a, GK::kHull2d), Op(b, GK::kHull2d)),
                kDistanceTolerance);
  }
}

}  // namespace
}  // namespace semap::internal

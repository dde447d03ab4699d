// SPDX-License-Identifier: Apache-2.0
// Tests of the 3D metric and topological tests (solid.cpp, solid_mesh.cpp)
// through the public dispatch (metric.h, topology.h): hand-checked cases for
// every pair of 3D kinds and every function with the boundary conventions
// of docs/tests.md ("## 3D"), the paper's teapot above a table, rejection of
// mixed 2D/3D operands, and randomized checks of every fast path (interval
// math, SAT, half-spaces, GJK, FCL on meshes) against plain references.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh.h"
#include "core/geometry/mesh_io.h"
#include "core/spatial/metric.h"
#include "core/spatial/topology.h"
#include "tests/common/expect_error.h"
#include "tests/common/mesh_reference.h"
#include "tests/common/test_scale.h"

namespace semap {
namespace {

using K = GeometryKind;
using test::BruteSurfaceDistance;
using test::ExpectError;
using test::WorldTriangles;

std::shared_ptr<const TriangleMesh> MeshOf(const Shape& shape) {
  return std::make_shared<const TriangleMesh>(Tessellate(shape));
}

Shape BoxShape(const Vec3& size) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = size;
  return s;
}

Shape CylinderShape(double r, double len) {
  Shape s;
  s.kind = ShapeKind::kCylinder;
  s.radius = r;
  s.length = len;
  return s;
}

Shape SphereShape(double r) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = r;
  return s;
}

GeometrySet SetOf(std::shared_ptr<const TriangleMesh> mesh,
                  const Transform& X = Transform::Identity()) {
  return TransformGeometrySet(ComputeGeometrySet(std::move(mesh)), X);
}

Transform At(double x, double y, double z, double yaw = 0.0,
             double pitch = 0.0, double roll = 0.0) {
  return MakeTransformRpy(Vec3(x, y, z), {roll, pitch, yaw});
}

Operand Op(const GeometrySet& s, K kind, const std::string& name = "x") {
  return Operand{&s, kind, name};
}

// An open mesh: the box without its top face.
std::shared_ptr<const TriangleMesh> OpenBoxMesh(const Vec3& size) {
  TriangleMesh m = Tessellate(BoxShape(size));
  m.triangles.erase(m.triangles.begin() + 2, m.triangles.begin() + 4);
  return std::make_shared<const TriangleMesh>(std::move(m));
}

// The oriented box as a closed box mesh in world coordinates.
TriangleMesh ObbMesh(const Obb3& box) {
  Mat3 R = box.axes;
  if (R.determinant() < 0) R.col(2) = -R.col(2);  // the box is symmetric
  return Tessellate(BoxShape(2.0 * box.half_extents))
      .Transformed(MakeTransform(box.center, R));
}

const std::vector<K> k3dKinds = {K::kPosition3d, K::kAabb3d, K::kObb3d,
                                 K::kHull3d, K::kBody};

// ---------------------------------------------------------------------------
// Plain references.

// Every undirected edge used by exactly two triangles, once each way.
bool IsClosedRef(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> count;
  for (const auto& t : m.triangles) {
    for (int i = 0; i < 3; ++i) ++count[{t[i], t[(i + 1) % 3]}];
  }
  for (const auto& [e, n] : count) {
    const auto it = count.find({e.second, e.first});
    if (n != 1 || it == count.end() || it->second != 1) return false;
  }
  return true;
}

// Point in a convex hull by its outward triangles, with a tolerance.
bool InHullRef(const TriangleMesh& hull, const Vec3& p, double tol) {
  for (const auto& t : hull.triangles) {
    const Vec3& a = hull.vertices[t[0]];
    const Vec3 n =
        (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    if (n.dot(p - a) > tol) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// Dispatch and errors.

TEST(SolidDispatch, MixedDimensionsAreRejectedNamingBothOperands) {
  const GeometrySet s = SetOf(MeshOf(BoxShape(Vec3(1, 1, 1))));
  const Operand a = Op(s, K::kAabb3d, "mug3");
  const Operand b = Op(s, K::kHull2d, "desk2");
  auto expect_bad = [&](const std::function<void()>& f) {
    ExpectError(f, ErrorCode::kBadValue, "", "mug3.*desk2|desk2.*mug3");
  };
  expect_bad([&] { MinDistance(a, b); });
  expect_bad([&] { MaxDistance(b, a); });
  expect_bad([&] { ComputeShortestLine(a, b); });
  expect_bad([&] { WithinRange(a, b, 1.0); });
  expect_bad([&] { FullyWithinRange(a, b, 1.0); });
  expect_bad([&] { Inside(a, b, Mode::kStrict); });
  expect_bad([&] { Contains(a, b, Mode::kRelaxed); });
  expect_bad([&] { Intersects(a, b); });
  expect_bad([&] { Touches(a, b); });
  expect_bad([&] { Equals(a, b); });
}

TEST(SolidDispatch, NullSetNegativeRangeAndRelate3dAreRejected) {
  const GeometrySet s = SetOf(MeshOf(BoxShape(Vec3(1, 1, 1))));
  const Operand good = Op(s, K::kAabb3d, "good");
  const Operand null_op{nullptr, K::kAabb3d, "ghost"};
  ExpectError([&] { MinDistance(good, null_op); }, ErrorCode::kBadValue, "",
              "ghost");
  EXPECT_THROW(Intersects(null_op, good), Error);
  EXPECT_THROW(WithinRange(good, good, -1.0), Error);
  EXPECT_THROW(WithinRange(good, good, std::nan("")), Error);
  ExpectError([&] { Relate2d(good, good); }, ErrorCode::kBadValue, "", "");
  GeometrySet no_body = s;
  no_body.body = nullptr;
  EXPECT_THROW(MinDistance(Op(no_body, K::kBody), good), Error);
}

// ---------------------------------------------------------------------------
// Hand-checked cases. The container is a 2 x 2 x 2 box centred at (0,0,1)
// (floor z = 0, ceiling z = 2).

class SolidRoomTest : public ::testing::Test {
 protected:
  SolidRoomTest()
      : room_(SetOf(MeshOf(BoxShape(Vec3(2, 2, 2))), At(0, 0, 1))),
        // Resting on the floor, inside.
        on_floor_(SetOf(MeshOf(BoxShape(Vec3(0.5, 0.5, 0.5))),
                        At(0, 0, 0.25))),
        // Face to face with the room's +x wall, outside.
        beside_(SetOf(MeshOf(BoxShape(Vec3(0.5, 0.5, 0.5))),
                      At(1.25, 0, 1))),
        // 1 m beyond the +x wall.
        away_(SetOf(MeshOf(BoxShape(Vec3(0.5, 0.5, 0.5))), At(2.25, 0, 1))),
        // Crossing the +x wall.
        crossing_(SetOf(MeshOf(BoxShape(Vec3(0.5, 0.5, 0.5))),
                        At(1.0, 0, 1))) {}

  GeometrySet room_, on_floor_, beside_, away_, crossing_;
};

TEST_F(SolidRoomTest, BoxRestingOnFloorIsInsideForEveryKindPair) {
  for (K sk : k3dKinds) {
    for (K ok : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
      SCOPED_TRACE(std::string(ToString(sk)) + " in " + ToString(ok));
      const Operand sub = Op(on_floor_, sk), obj = Op(room_, ok);
      EXPECT_TRUE(Inside(sub, obj, Mode::kStrict));
      EXPECT_TRUE(Contains(obj, sub, Mode::kStrict));
      EXPECT_TRUE(Intersects(sub, obj));
      EXPECT_FALSE(Touches(sub, obj));
      EXPECT_DOUBLE_EQ(MinDistance(sub, obj), 0.0);
      EXPECT_FALSE(Equals(sub, obj));
    }
  }
}

TEST_F(SolidRoomTest, FaceToFaceBoxesTouchAndAreNotInside) {
  for (K sk : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    for (K ok : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
      SCOPED_TRACE(std::string(ToString(sk)) + " vs " + ToString(ok));
      const Operand a = Op(beside_, sk), b = Op(room_, ok);
      EXPECT_TRUE(Intersects(a, b));
      EXPECT_TRUE(Touches(a, b));
      EXPECT_TRUE(Touches(b, a));
      EXPECT_FALSE(Inside(a, b, Mode::kStrict));
      EXPECT_TRUE(Inside(a, b, Mode::kRelaxed));
      EXPECT_NEAR(MinDistance(a, b), 0.0, 1e-12);
      EXPECT_TRUE(WithinRange(a, b, 0.0));
    }
  }
}

TEST_F(SolidRoomTest, CrossingBoxIntersectsButIsNotInsideNorTouching) {
  for (K sk : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    for (K ok : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
      SCOPED_TRACE(std::string(ToString(sk)) + " vs " + ToString(ok));
      const Operand a = Op(crossing_, sk), b = Op(room_, ok);
      EXPECT_TRUE(Intersects(a, b));
      EXPECT_FALSE(Touches(a, b));
      EXPECT_FALSE(Inside(a, b, Mode::kStrict));
      EXPECT_TRUE(Inside(a, b, Mode::kRelaxed));
      EXPECT_FALSE(Contains(a, b, Mode::kStrict));
    }
  }
}

TEST_F(SolidRoomTest, DistancesShortestLineAndRanges) {
  for (K sk : k3dKinds) {
    for (K ok : k3dKinds) {
      SCOPED_TRACE(std::string(ToString(sk)) + " vs " + ToString(ok));
      const Operand a = Op(away_, sk), b = Op(room_, ok);
      // position3d of `away` is its centre (2.25, 0, 1), of the room
      // (0, 0, 1); the boxes' near faces are x = 2 and x = 1.
      const double ax = sk == K::kPosition3d ? 2.25 : 2.0;
      const double bx = ok == K::kPosition3d ? 0.0 : 1.0;
      EXPECT_NEAR(MinDistance(a, b), ax - bx, 1e-9);
      EXPECT_NEAR(MinDistance(b, a), ax - bx, 1e-9);
      const ShortestLine line = ComputeShortestLine(a, b);
      EXPECT_NEAR(line.length(), ax - bx, 1e-9);
      EXPECT_NEAR(line.from.x(), ax, 1e-9);
      EXPECT_NEAR(line.to.x(), bx, 1e-9);
      EXPECT_TRUE(WithinRange(a, b, ax - bx + 1e-9));
      EXPECT_FALSE(WithinRange(a, b, ax - bx - 1e-6));
      EXPECT_FALSE(Intersects(a, b));
      EXPECT_FALSE(Touches(a, b));
      EXPECT_FALSE(Inside(a, b, Mode::kRelaxed));
    }
  }
}

TEST_F(SolidRoomTest, MaxDistanceIsAttainedAtCorners) {
  // away: x in [2, 2.5], y,z half 0.25 around (0,1); room x in [-1, 1].
  const double expected =
      Vec3(2.5 - -1.0, 0.25 + 1.0, 0.25 + 1.0).norm();
  for (K sk : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    for (K ok : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
      const Operand a = Op(away_, sk), b = Op(room_, ok);
      EXPECT_NEAR(MaxDistance(a, b), expected, 1e-9);
      EXPECT_TRUE(FullyWithinRange(a, b, expected + 1e-9));
      EXPECT_FALSE(FullyWithinRange(a, b, expected - 1e-6));
    }
  }
  EXPECT_NEAR(MaxDistance(Op(away_, K::kPosition3d), Op(room_, K::kPosition3d)),
              2.25, 1e-12);
}

TEST_F(SolidRoomTest, PointConventions) {
  // Position of `room` is its centre, strictly inside; position of a set
  // whose origin sits on the floor is on the boundary.
  for (K ok : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    SCOPED_TRACE(ToString(ok));
    const Operand centre = Op(room_, K::kPosition3d);
    EXPECT_TRUE(Inside(centre, Op(room_, ok), Mode::kStrict));
    EXPECT_FALSE(Touches(centre, Op(room_, ok)));
    GeometrySet on_floor = room_;
    on_floor.position = Vec3(0.3, -0.2, 0.0);  // on the floor face
    const Operand p = Op(on_floor, K::kPosition3d);
    EXPECT_FALSE(Inside(p, Op(room_, ok), Mode::kStrict));
    EXPECT_TRUE(Inside(p, Op(room_, ok), Mode::kRelaxed));
    EXPECT_TRUE(Touches(p, Op(room_, ok)));
    EXPECT_TRUE(Intersects(p, Op(room_, ok)));
    EXPECT_DOUBLE_EQ(MinDistance(p, Op(room_, ok)), 0.0);
    GeometrySet below = room_;
    below.position = Vec3(0.3, -0.2, -0.5);
    EXPECT_NEAR(MinDistance(Op(below, K::kPosition3d), Op(room_, ok)), 0.5,
                1e-9);
  }
  // Point vs point: equal points are equal, inside each other, not touching.
  const Operand c = Op(room_, K::kPosition3d);
  EXPECT_TRUE(Equals(c, c));
  EXPECT_TRUE(Inside(c, c, Mode::kStrict));
  EXPECT_FALSE(Touches(c, c));
  EXPECT_FALSE(Equals(c, Op(away_, K::kPosition3d)));
  // A box is never inside a point.
  EXPECT_FALSE(Inside(Op(on_floor_, K::kAabb3d), c, Mode::kStrict));
}

TEST_F(SolidRoomTest, EqualsSameSetAcrossKinds) {
  for (K k : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    EXPECT_TRUE(Equals(Op(room_, k), Op(room_, k))) << ToString(k);
    EXPECT_TRUE(Inside(Op(room_, k), Op(room_, k), Mode::kStrict));
    EXPECT_FALSE(Touches(Op(room_, k), Op(room_, k)));
  }
  // An axis-aligned box mesh: its aabb, obb, hull and body are one set.
  EXPECT_TRUE(Equals(Op(room_, K::kAabb3d), Op(room_, K::kHull3d)));
  EXPECT_TRUE(Equals(Op(room_, K::kHull3d), Op(room_, K::kBody)));
  EXPECT_TRUE(Equals(Op(room_, K::kBody), Op(room_, K::kAabb3d)));
  EXPECT_FALSE(Equals(Op(room_, K::kBody), Op(on_floor_, K::kBody)));
}

TEST(SolidObb, RotatedBoxAgainstAxisAlignedOne) {
  // A unit cube turned 45 degrees about z: its corners reach sqrt(0.5).
  const GeometrySet a = SetOf(MeshOf(BoxShape(Vec3(1, 1, 1))),
                              At(0, 0, 0, std::numbers::pi / 4));
  const double r = std::sqrt(0.5);
  const GeometrySet near = SetOf(MeshOf(BoxShape(Vec3(1, 1, 1))),
                                 At(r + 0.5 + 0.1, 0, 0));
  EXPECT_NEAR(MinDistance(Op(a, K::kObb3d), Op(near, K::kAabb3d)), 0.1, 1e-9);
  EXPECT_NEAR(MinDistance(Op(a, K::kHull3d), Op(near, K::kObb3d)), 0.1, 1e-9);
  EXPECT_NEAR(MinDistance(Op(a, K::kBody), Op(near, K::kBody)), 0.1, 1e-9);
  // The rotated cube's aabb is the [-r, r] box, so it is farther.
  EXPECT_NEAR(MinDistance(Op(a, K::kAabb3d), Op(near, K::kAabb3d)),
              0.1 + 0.5 - r + r - 0.5, 1e-9);
  const GeometrySet big = SetOf(MeshOf(BoxShape(Vec3(3, 3, 3))));
  EXPECT_TRUE(Inside(Op(a, K::kObb3d), Op(big, K::kObb3d), Mode::kStrict));
  EXPECT_TRUE(Inside(Op(a, K::kObb3d), Op(big, K::kAabb3d), Mode::kStrict));
  EXPECT_FALSE(Inside(Op(big, K::kObb3d), Op(a, K::kObb3d), Mode::kStrict));
}

TEST(SolidHull, CylinderHullAndFlatAndPointConventions) {
  const GeometrySet cyl = SetOf(MeshOf(CylinderShape(0.5, 1.0)), At(0, 0, 0.5));
  // Point on the axis at the bottom cap: on the boundary.
  GeometrySet p = cyl;
  p.position = Vec3(0, 0, 0);
  EXPECT_TRUE(Touches(Op(p, K::kPosition3d), Op(cyl, K::kHull3d)));
  EXPECT_FALSE(Inside(Op(p, K::kPosition3d), Op(cyl, K::kHull3d),
                      Mode::kStrict));
  p.position = Vec3(0, 0, 0.5);
  EXPECT_TRUE(Inside(Op(p, K::kPosition3d), Op(cyl, K::kHull3d),
                     Mode::kStrict));
  p.position = Vec3(0, 0, 2.0);
  EXPECT_NEAR(MinDistance(Op(p, K::kPosition3d), Op(cyl, K::kHull3d)), 1.0,
              1e-12);
  // A flat square (a two-sided hull) lying on the cylinder's top cap:
  // touches; lifted into the middle: inside.
  TriangleMesh sq;
  sq.vertices = {{-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0.1, 0.1, 0},
                 {-0.1, 0.1, 0}};
  sq.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto sq_mesh = std::make_shared<const TriangleMesh>(sq);
  const GeometrySet on_top = SetOf(sq_mesh, At(0, 0, 1.0));
  const GeometrySet mid = SetOf(sq_mesh, At(0, 0, 0.5));
  for (K k : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    SCOPED_TRACE(ToString(k));
    EXPECT_TRUE(Touches(Op(on_top, K::kHull3d), Op(cyl, K::kHull3d)));
    EXPECT_FALSE(Inside(Op(on_top, k), Op(cyl, K::kHull3d), Mode::kStrict));
    EXPECT_TRUE(Inside(Op(mid, k), Op(cyl, K::kHull3d), Mode::kStrict));
    EXPECT_TRUE(Inside(Op(mid, k), Op(cyl, K::kBody), Mode::kStrict));
    EXPECT_FALSE(Touches(Op(mid, k), Op(cyl, K::kBody)));
  }
  EXPECT_TRUE(Equals(Op(mid, K::kHull3d), Op(mid, K::kHull3d)));
  EXPECT_TRUE(Inside(Op(mid, K::kPosition3d), Op(mid, K::kHull3d),
                     Mode::kStrict));
}

TEST(SolidBody, OpenMeshBehavesAsItsHull) {
  // The box without its top: open, so it is the solid of its hull.
  const GeometrySet cup = SetOf(OpenBoxMesh(Vec3(1, 1, 1)), At(0, 0, 0.5));
  const GeometrySet ball =
      SetOf(MeshOf(SphereShape(0.2)), At(0, 0, 0.5));
  EXPECT_TRUE(Inside(Op(ball, K::kBody), Op(cup, K::kBody), Mode::kStrict));
  EXPECT_DOUBLE_EQ(MinDistance(Op(ball, K::kBody), Op(cup, K::kBody)), 0.0);
  EXPECT_TRUE(Equals(Op(cup, K::kBody), Op(cup, K::kHull3d)));
}

TEST(SolidBody, NonConvexClosedBodyIsNotItsHull) {
  // An L of two closed boxes with a 5 cm slit between them (components that
  // share vertices and edges are not 2-manifold, so they would be open): a
  // point in the notch is inside the hull but outside the body.
  TriangleMesh l = Tessellate(BoxShape(Vec3(2, 1, 1)));  // x,y in [-1,1]x[-.5,.5]
  l.Append(Tessellate(BoxShape(Vec3(1, 1, 1))), At(-0.5, 1.05, 0));
  const GeometrySet body = SetOf(std::make_shared<const TriangleMesh>(l));
  GeometrySet p = body;
  p.position = Vec3(0.2, 0.8, 0.0);  // 0.2 from x = 0, 0.3 from y = 0.5
  EXPECT_TRUE(Inside(Op(p, K::kPosition3d), Op(body, K::kHull3d),
                     Mode::kStrict));
  EXPECT_FALSE(Inside(Op(p, K::kPosition3d), Op(body, K::kBody),
                      Mode::kStrict));
  EXPECT_NEAR(MinDistance(Op(p, K::kPosition3d), Op(body, K::kBody)), 0.2,
              1e-9);
  // A small box in the notch, and one inside the first component.
  const GeometrySet in_notch =
      SetOf(MeshOf(BoxShape(Vec3(0.1, 0.1, 0.1))), At(0.2, 0.8, 0));
  for (K k : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    SCOPED_TRACE(ToString(k));
    EXPECT_FALSE(Intersects(Op(in_notch, k), Op(body, K::kBody)));
    EXPECT_NEAR(MinDistance(Op(in_notch, k), Op(body, K::kBody)), 0.15, 1e-9);
    EXPECT_TRUE(Inside(Op(in_notch, k), Op(body, K::kHull3d), Mode::kStrict));
  }
  const GeometrySet inner =
      SetOf(MeshOf(BoxShape(Vec3(0.2, 0.2, 0.2))), At(0.5, 0, 0));
  EXPECT_TRUE(Inside(Op(inner, K::kBody), Op(body, K::kBody), Mode::kStrict));
  EXPECT_TRUE(Inside(Op(inner, K::kObb3d), Op(body, K::kBody),
                     Mode::kStrict));
  EXPECT_DOUBLE_EQ(MinDistance(Op(inner, K::kBody), Op(body, K::kBody)), 0.0);
  EXPECT_FALSE(Inside(Op(body, K::kBody), Op(inner, K::kBody),
                      Mode::kStrict));
  EXPECT_TRUE(Contains(Op(body, K::kBody), Op(inner, K::kBody),
                       Mode::kStrict));
  // A box bridging the slit and crossing the second component's x = 0 wall.
  const GeometrySet bridge =
      SetOf(MeshOf(BoxShape(Vec3(0.8, 0.1, 0.2))), At(0.2, 0.8, 0));
  for (K k : {K::kObb3d, K::kHull3d, K::kBody}) {
    SCOPED_TRACE(ToString(k));
    EXPECT_FALSE(Inside(Op(bridge, k), Op(body, K::kBody), Mode::kStrict));
    EXPECT_TRUE(Intersects(Op(bridge, k), Op(body, K::kBody)));
    EXPECT_FALSE(Touches(Op(bridge, k), Op(body, K::kBody)));
  }
}

TEST(SolidBody, BoxesInAnLShapedRoomMatchThePolygonReference) {
  // An L-shaped room, [0,4]x[0,4] without the notch (2,4]x(2,4], 2.5 m
  // high, moved off the origin by a translation that keeps the grid exact.
  // Boxes on a 0.25 m grid rest on the floor, touch the walls and the inner
  // corner, cross them, or fill the notch; inside and intersects must match
  // the reference on the polygon (a box is in the L exactly when its
  // footprint stays out of the notch, and meets it unless its footprint is
  // in the notch or off the square), whether or not the body's interior
  // boxes decide the pair.
  Shape room;
  room.kind = ShapeKind::kPolygon;
  room.polygon = {Vec2(0, 0), Vec2(4, 0), Vec2(4, 2),
                  Vec2(2, 2), Vec2(2, 4), Vec2(0, 4)};
  room.height = 2.5;
  const Vec3 offset(8, -4, 0);
  const GeometrySet body = SetOf(MeshOf(room), At(offset.x(), offset.y(), 0));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(-2, 17), size(1, 6), zcell(-1, 10);
  int inside = 0, on_floor = 0;
  for (int i = 0; i < 600; ++i) {
    const Vec3 lo(0.25 * cell(rng), 0.25 * cell(rng), 0.25 * zcell(rng));
    const Vec3 hi = lo + 0.25 * Vec3(size(rng), size(rng), size(rng));
    SCOPED_TRACE("box " + std::to_string(lo.x()) + " " +
                 std::to_string(lo.y()) + " " + std::to_string(lo.z()));
    const bool in_square = lo.x() >= 0 && lo.y() >= 0 && hi.x() <= 4 &&
                           hi.y() <= 4;
    const bool covered = in_square && (hi.x() <= 2 || hi.y() <= 2) &&
                         lo.z() >= 0 && hi.z() <= 2.5;
    const bool meets = lo.x() <= 4 && lo.y() <= 4 && hi.x() >= 0 &&
                       hi.y() >= 0 && lo.z() <= 2.5 && hi.z() >= 0 &&
                       !(lo.x() > 2 && lo.y() > 2);
    const GeometrySet box = SetOf(MeshOf(BoxShape(hi - lo)),
                                  At(offset.x() + 0.5 * (lo.x() + hi.x()),
                                     offset.y() + 0.5 * (lo.y() + hi.y()),
                                     0.5 * (lo.z() + hi.z())));
    EXPECT_EQ(Inside(Op(box, K::kAabb3d), Op(body, K::kBody), Mode::kStrict),
              covered);
    EXPECT_EQ(Intersects(Op(box, K::kObb3d), Op(body, K::kBody)), meets);
    inside += covered;
    on_floor += covered && lo.z() == 0;
  }
  EXPECT_GT(inside, 50);  // the grid reaches every case
  EXPECT_GT(on_floor, 10);
}

TEST(SolidBody, TeapotHoveringAboveTableIsHalfAMetreAway) {
  // Paper Fig. 7/9: a table (top at 0.75 m) and a teapot hovering 0.5 m
  // above it; the teapot is a pot (cylinder) with a spout (box) and a lid
  // knob (sphere), several closed components in one body.
  TriangleMesh table = Tessellate(BoxShape(Vec3(1.2, 0.8, 0.05)));
  for (const Vec3& leg : {Vec3(0.55, 0.35, 0), Vec3(-0.55, 0.35, 0),
                          Vec3(0.55, -0.35, 0), Vec3(-0.55, -0.35, 0)}) {
    table.Append(Tessellate(BoxShape(Vec3(0.05, 0.05, 0.7))),
                 At(leg.x(), leg.y(), -0.375));
  }
  const GeometrySet table_set = SetOf(
      std::make_shared<const TriangleMesh>(table), At(0, 0, 0.725));
  TriangleMesh pot = Tessellate(CylinderShape(0.1, 0.15));
  pot.Append(Tessellate(BoxShape(Vec3(0.12, 0.03, 0.03))), At(0.14, 0, 0.03));
  pot.Append(Tessellate(SphereShape(0.02)), At(0, 0, 0.085));
  // Pot bottom at body z = -0.075: placed at 0.75 + 0.5 + 0.075.
  const GeometrySet teapot = SetOf(std::make_shared<const TriangleMesh>(pot),
                                   At(0.1, 0, 1.325, 0.3));
  for (K ka : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
    for (K kb : {K::kAabb3d, K::kObb3d, K::kHull3d, K::kBody}) {
      SCOPED_TRACE(std::string(ToString(ka)) + " vs " + ToString(kb));
      EXPECT_NEAR(MinDistance(Op(teapot, ka), Op(table_set, kb)), 0.5, 1e-9);
      EXPECT_FALSE(Intersects(Op(teapot, ka), Op(table_set, kb)));
      EXPECT_TRUE(WithinRange(Op(teapot, ka), Op(table_set, kb), 0.5 + 1e-9));
      const ShortestLine line =
          ComputeShortestLine(Op(teapot, ka), Op(table_set, kb));
      EXPECT_NEAR(line.from.z(), 1.25, 1e-9);
      EXPECT_NEAR(line.to.z(), 0.75, 1e-9);
    }
  }
}

// ---------------------------------------------------------------------------
// Randomized checks of the fast paths against plain references.

Transform RandomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::uniform_real_distribution<double> ang(-std::numbers::pi,
                                             std::numbers::pi);
  return At(u(rng), u(rng), u(rng), ang(rng), ang(rng), ang(rng));
}

TEST(SolidRandomized, AabbFastPathsMatchSampledReference) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grid(0, 4);
  for (int iter = 0; iter < testing::Scaled(150); ++iter) {
    SCOPED_TRACE(iter);
    // Boxes on a coarse integer grid, so touching and equal faces are
    // frequent.
    auto box = [&] {
      Vec3 lo(grid(rng), grid(rng), grid(rng));
      Vec3 hi = lo + Vec3(1 + grid(rng) % 2, 1 + grid(rng) % 2,
                          1 + grid(rng) % 2);
      TriangleMesh m = Tessellate(BoxShape(hi - lo));
      return SetOf(std::make_shared<const TriangleMesh>(m),
                   At(0.5 * (lo + hi).x(), 0.5 * (lo + hi).y(),
                      0.5 * (lo + hi).z()));
    };
    const GeometrySet a = box(), b = box();
    const Aabb3& A = a.aabb3;
    const Aabb3& B = b.aabb3;
    // Reference on the half-integer lattice: interiors meet iff some
    // lattice point strictly inside both (grid boxes have integer faces).
    bool interiors = false, covered = true, any = false;
    for (double x = -0.5; x <= 7; x += 0.5) {
      for (double y = -0.5; y <= 7; y += 0.5) {
        for (double z = -0.5; z <= 7; z += 0.5) {
          const Vec3 p(x, y, z);
          const bool in_a = (p.array() >= A.min.array()).all() &&
                            (p.array() <= A.max.array()).all();
          const bool in_b = (p.array() >= B.min.array()).all() &&
                            (p.array() <= B.max.array()).all();
          const bool int_a = (p.array() > A.min.array()).all() &&
                             (p.array() < A.max.array()).all();
          const bool int_b = (p.array() > B.min.array()).all() &&
                             (p.array() < B.max.array()).all();
          any |= in_a && in_b;
          interiors |= int_a && int_b;
          if (in_a && !in_b) covered = false;
        }
      }
    }
    const Operand oa = Op(a, K::kAabb3d), ob = Op(b, K::kAabb3d);
    EXPECT_EQ(Intersects(oa, ob), any);
    EXPECT_EQ(Touches(oa, ob), any && !interiors);
    EXPECT_EQ(Inside(oa, ob, Mode::kStrict), covered && interiors);
    // The other kinds of the same boxes agree (obb: SAT; hull: GJK/MPR and
    // half-spaces; body: FCL and CGAL).
    for (K k : {K::kObb3d, K::kHull3d, K::kBody}) {
      SCOPED_TRACE(ToString(k));
      const Operand ka = Op(a, k), kb = Op(b, k);
      EXPECT_EQ(Intersects(ka, kb), any);
      EXPECT_EQ(Touches(ka, kb), any && !interiors);
      EXPECT_EQ(Inside(ka, kb, Mode::kStrict), covered && interiors);
      EXPECT_NEAR(MinDistance(ka, kb), MinDistance(oa, ob), 1e-9);
    }
  }
}

TEST(SolidRandomized, ObbSatMatchesHullReference) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> size(0.2, 1.5);
  for (int iter = 0; iter < testing::Scaled(150); ++iter) {
    SCOPED_TRACE(iter);
    const GeometrySet a = SetOf(MeshOf(BoxShape(Vec3(size(rng), size(rng),
                                                     size(rng)))),
                                RandomPose(rng, 1.0));
    const GeometrySet b = SetOf(MeshOf(BoxShape(Vec3(size(rng), size(rng),
                                                     size(rng)))),
                                RandomPose(rng, 1.0));
    // Reference: the box meshes' corners and brute-force distance between
    // their triangles; overlapping when any corner of one is inside the
    // other's hull or the brute distance is 0.
    const auto ta = WorldTriangles(*a.body, a.X_body);
    const auto tb = WorldTriangles(*b.body, b.X_body);
    const double brute = BruteSurfaceDistance(ta, tb);
    bool contained = false;
    for (const Vec3& v : a.hull3.get().mesh.vertices) {
      contained |= InHullRef(b.hull3.get().mesh, v, 0);
    }
    for (const Vec3& v : b.hull3.get().mesh.vertices) {
      contained |= InHullRef(a.hull3.get().mesh, v, 0);
    }
    const double ref = contained ? 0.0 : brute;
    const Operand oa = Op(a, K::kObb3d), ob = Op(b, K::kObb3d);
    if (ref > 1e-6 || ref == 0.0) {
      EXPECT_EQ(Intersects(oa, ob), ref == 0.0 || brute < 1e-12);
    }
    // Oriented boxes of box meshes are the boxes (up to the fit rounding).
    EXPECT_NEAR(MinDistance(oa, ob), ref, 1e-7);
    EXPECT_NEAR(MinDistance(Op(a, K::kHull3d), Op(b, K::kHull3d)), ref, 1e-9);
    EXPECT_NEAR(MinDistance(Op(a, K::kBody), Op(b, K::kBody)), ref, 1e-9);
    const ShortestLine l =
        ComputeShortestLine(Op(a, K::kHull3d), Op(b, K::kHull3d));
    EXPECT_NEAR(l.length(), ref, 1e-9);
    EXPECT_TRUE(InHullRef(a.hull3.get().mesh, l.from, 1e-9));
    EXPECT_TRUE(InHullRef(b.hull3.get().mesh, l.to, 1e-9));
  }
}

TEST(SolidRandomized, GjkDistanceMatchesBruteForceOnSmallHulls) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int iter = 0; iter < 150; ++iter) {
    SCOPED_TRACE(iter);
    auto cloud = [&] {
      auto m = std::make_shared<TriangleMesh>();
      for (int i = 0; i < 12; ++i) m->vertices.emplace_back(u(rng), u(rng),
                                                            u(rng));
      return std::shared_ptr<const TriangleMesh>(m);
    };
    const GeometrySet a = SetOf(cloud(), RandomPose(rng, 0.8));
    const GeometrySet b = SetOf(cloud(), RandomPose(rng, 0.8));
    const auto ta = WorldTriangles(a.hull3.get().mesh, Transform::Identity());
    const auto tb = WorldTriangles(b.hull3.get().mesh, Transform::Identity());
    bool contained = false;
    for (const Vec3& v : a.hull3.get().mesh.vertices) {
      contained |= InHullRef(b.hull3.get().mesh, v, 0);
    }
    for (const Vec3& v : b.hull3.get().mesh.vertices) {
      contained |= InHullRef(a.hull3.get().mesh, v, 0);
    }
    const double ref = contained ? 0.0 : BruteSurfaceDistance(ta, tb);
    const Operand ha = Op(a, K::kHull3d), hb = Op(b, K::kHull3d);
    EXPECT_NEAR(MinDistance(ha, hb), ref, 1e-9);
    EXPECT_EQ(Intersects(ha, hb), ref == 0.0);
    // Point-vs-hull half-spaces against the plain reference.
    for (int k = 0; k < 5; ++k) {
      GeometrySet p = a;
      p.position = Vec3(u(rng), u(rng), u(rng)) * 2.0 + a.hull3.get().mesh.vertices[0];
      const bool in = InHullRef(b.hull3.get().mesh, p.position, 0);
      EXPECT_EQ(Intersects(Op(p, K::kPosition3d), hb), in);
      EXPECT_EQ(Inside(Op(p, K::kPosition3d), hb, Mode::kStrict), in);
    }
    // Hull-in-hull containment against vertices in the reference hull.
    bool all_in = true;
    for (const Vec3& v : a.hull3.get().mesh.vertices) {
      all_in &= InHullRef(b.hull3.get().mesh, v, 0);
    }
    EXPECT_EQ(Inside(ha, hb, Mode::kStrict), all_in);
    // Max distance over vertex pairs.
    double maxd = 0;
    for (const Vec3& v : a.hull3.get().mesh.vertices) {
      for (const Vec3& w : b.hull3.get().mesh.vertices) {
        maxd = std::max(maxd, (v - w).norm());
      }
    }
    EXPECT_NEAR(MaxDistance(ha, hb), maxd, 1e-12);
    EXPECT_NEAR(MaxDistance(Op(a, K::kBody), hb), maxd, 1e-12);
  }
}

TEST(SolidRandomized, MeshDistanceMatchesBruteForceTriangles) {
  std::mt19937 rng(5);
  const GeometrySet base_a = ComputeGeometrySet(MeshOf(SphereShape(0.3)));
  TriangleMesh l = Tessellate(BoxShape(Vec3(0.6, 0.2, 0.2)));
  l.Append(Tessellate(BoxShape(Vec3(0.2, 0.6, 0.2))), At(0.2, 0.45, 0));
  const GeometrySet base_b =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(l));
  for (int iter = 0; iter < 40; ++iter) {
    SCOPED_TRACE(iter);
    const GeometrySet a = TransformGeometrySet(base_a, RandomPose(rng, 1.0));
    const GeometrySet b = TransformGeometrySet(base_b, RandomPose(rng, 1.0));
    const double brute = BruteSurfaceDistance(
        WorldTriangles(*a.body, a.X_body), WorldTriangles(*b.body, b.X_body));
    const Operand oa = Op(a, K::kBody), ob = Op(b, K::kBody);
    const double d = MinDistance(oa, ob);
    if (brute > 1e-9) {
      // Disjoint surfaces: no containment is possible at these sizes unless
      // one is inside the other; the sphere (r 0.3) cannot hold the L.
      const bool sphere_in_l = Inside(oa, ob, Mode::kStrict);
      EXPECT_NEAR(d, sphere_in_l ? 0.0 : brute, 1e-9);
      const ShortestLine line = ComputeShortestLine(oa, ob);
      EXPECT_NEAR(line.length(), d, 1e-9);
    } else {
      EXPECT_DOUBLE_EQ(d, 0.0);
      EXPECT_TRUE(Intersects(oa, ob));
    }
    // Convex shapes against a closed body: FCL shape-mesh distance.
    const double brute_hull = BruteSurfaceDistance(
        WorldTriangles(a.hull3.get().mesh, Transform::Identity()),
        WorldTriangles(*b.body, b.X_body));
    if (brute_hull > 1e-9) {
      EXPECT_NEAR(MinDistance(Op(a, K::kHull3d), ob), brute_hull, 1e-7);
    }
    // The oriented box as its own twelve triangles (neither the 0.6 m box
    // nor the L can hold the other).
    const double brute_obb = BruteSurfaceDistance(
        WorldTriangles(ObbMesh(a.obb3.get()), Transform::Identity()),
        WorldTriangles(*b.body, b.X_body));
    if (brute_obb > 1e-9) {
      EXPECT_NEAR(MinDistance(Op(a, K::kObb3d), ob), brute_obb, 1e-7);
    } else {
      EXPECT_DOUBLE_EQ(MinDistance(Op(a, K::kObb3d), ob), 0.0);
    }
  }
}

TEST(SolidRandomized, RealMeshesKukaLinks) {
  const std::string dir =
      std::string(SEMAP_TEST_DATA) + "/urdf/bullet3/kuka_iiwa/meshes/";
  TriangleMesh m0, m1;
  try {
    m0 = ReadMeshFile(dir + "link_1.stl");
    m1 = ReadMeshFile(dir + "link_2.stl");
  } catch (const Error& e) {
    GTEST_SKIP() << e.what();
  }
  const GeometrySet a0 = ComputeGeometrySet(
      std::make_shared<const TriangleMesh>(std::move(m0)));
  const GeometrySet b0 = ComputeGeometrySet(
      std::make_shared<const TriangleMesh>(std::move(m1)));
  std::mt19937 rng(9);
  for (int iter = 0; iter < 3; ++iter) {
    const GeometrySet a = TransformGeometrySet(a0, At(0, 0, 0));
    const GeometrySet b =
        TransformGeometrySet(b0, At(0.35 + 0.1 * iter, 0.05, 0.1, iter));
    const double d = MinDistance(Op(a, K::kBody), Op(b, K::kBody));
    const double brute = BruteSurfaceDistance(
        WorldTriangles(*a.body, a.X_body), WorldTriangles(*b.body, b.X_body));
    const double hull_d = MinDistance(Op(a, K::kHull3d), Op(b, K::kHull3d));
    // Closed or open, the distance is the surfaces' (the links are apart,
    // neither holds the other).
    SCOPED_TRACE(IsClosedRef(*a.body) && IsClosedRef(*b.body) ? "closed"
                                                              : "open");
    ASSERT_GT(brute, 1e-3);
    EXPECT_NEAR(d, brute, 1e-9);
    EXPECT_LE(hull_d, brute + 1e-9);
  }
}

}  // namespace
}  // namespace semap

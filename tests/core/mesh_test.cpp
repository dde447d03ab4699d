// SPDX-License-Identifier: Apache-2.0
// Tests of TriangleMesh helpers and of the tessellation of boxes, cylinders,
// spheres, meshes and extruded (also concave) polygons: extents, closedness,
// outward orientation (through the signed volume) and input validation.
#include "core/geometry/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "core/common/error.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

using test::ExpectError;

constexpr double kTol = 1e-12;

// Signed volume by the divergence theorem: positive for a closed mesh whose
// triangles face outward.
double SignedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  }
  return v / 6.0;
}

// Every directed edge appears once and its reverse once.
bool IsClosedAndConsistent(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    for (int i = 0; i < 3; ++i) ++edges[{t[i], t[(i + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    auto it = edges.find({e.second, e.first});
    if (it == edges.end() || it->second != 1) return false;
  }
  return true;
}

void ExpectVecNear(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

TEST(Tessellate, BoxHasKnownExtentsAndVolume) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(1.0, 2.0, 3.0);
  const TriangleMesh m = Tessellate(s);
  EXPECT_EQ(m.num_vertices(), 8u);
  EXPECT_EQ(m.num_triangles(), 12u);
  const Aabb3 box = ComputeAabb(m.vertices);
  ExpectVecNear(box.min, Vec3(-0.5, -1.0, -1.5), kTol);
  ExpectVecNear(box.max, Vec3(0.5, 1.0, 1.5), kTol);
  EXPECT_NEAR(SignedVolume(m), 6.0, kTol);
  EXPECT_TRUE(IsClosedAndConsistent(m));
}

TEST(Tessellate, BoxOriginIsApplied) {
  Shape s;
  s.size = Vec3(2.0, 2.0, 2.0);
  s.origin = MakeTransformRpy(Vec3(1.0, 2.0, 3.0), {0.0, 0.0, 0.0});
  const Aabb3 box = ComputeAabb(Tessellate(s).vertices);
  ExpectVecNear(box.min, Vec3(0.0, 1.0, 2.0), kTol);
  ExpectVecNear(box.max, Vec3(2.0, 3.0, 4.0), kTol);
}

TEST(Tessellate, CylinderAlongZCentred) {
  Shape s;
  s.kind = ShapeKind::kCylinder;
  s.radius = 0.5;
  s.length = 2.0;
  const TriangleMesh m = Tessellate(s);
  EXPECT_EQ(m.num_triangles(), 4u * kRoundSegments);
  const Aabb3 box = ComputeAabb(m.vertices);
  ExpectVecNear(box.min, Vec3(-0.5, -0.5, -1.0), kTol);
  ExpectVecNear(box.max, Vec3(0.5, 0.5, 1.0), kTol);
  const double polygon_area = 0.5 * kRoundSegments * 0.25 *
                              std::sin(2.0 * std::numbers::pi / kRoundSegments);
  EXPECT_NEAR(SignedVolume(m), polygon_area * 2.0, 1e-12);
  EXPECT_TRUE(IsClosedAndConsistent(m));
}

TEST(Tessellate, SphereHasKnownExtentsAndIsClosed) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = 2.0;
  const TriangleMesh m = Tessellate(s);
  const Aabb3 box = ComputeAabb(m.vertices);
  ExpectVecNear(box.min, Vec3(-2.0, -2.0, -2.0), 1e-12);
  ExpectVecNear(box.max, Vec3(2.0, 2.0, 2.0), 1e-12);
  for (const Vec3& v : m.vertices) EXPECT_NEAR(v.norm(), 2.0, 1e-12);
  EXPECT_TRUE(IsClosedAndConsistent(m));
  const double ball = 4.0 / 3.0 * std::numbers::pi * 8.0;
  EXPECT_GT(SignedVolume(m), 0.95 * ball);
  EXPECT_LT(SignedVolume(m), ball);
}

TEST(Tessellate, ConcaveLShapedRoomBothOrientations) {
  // L-shaped room: area 3 (2x2 square minus a 1x1 corner).
  std::vector<Vec2> ccw = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (bool reverse : {false, true}) {
    SCOPED_TRACE(reverse ? "clockwise" : "counter-clockwise");
    Shape s;
    s.kind = ShapeKind::kPolygon;
    s.polygon = ccw;
    if (reverse) std::reverse(s.polygon.begin(), s.polygon.end());
    s.height = 2.5;
    const TriangleMesh m = Tessellate(s);
    EXPECT_NEAR(SignedVolume(m), 3.0 * 2.5, 1e-12);
    EXPECT_TRUE(IsClosedAndConsistent(m));
    const Aabb3 box = ComputeAabb(m.vertices);
    ExpectVecNear(box.min, Vec3(0, 0, 0), kTol);
    ExpectVecNear(box.max, Vec3(2, 2, 2.5), kTol);
  }
}

TEST(Tessellate, PolygonWithCollinearAndClosingPoints) {
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.polygon = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {2, 2}, {0, 2}, {0, 0}};
  s.height = 1.0;
  const TriangleMesh m = Tessellate(s);
  EXPECT_NEAR(SignedVolume(m), 4.0, 1e-12);
}

TEST(Tessellate, ComplexConcavePolygonAreaIsExact) {
  // A comb: 5 teeth; area = base 10x1 + 5 teeth of 1x3.
  std::vector<Vec2> p = {{0, 0}, {10, 0}};
  for (int i = 4; i >= 0; --i) {
    p.push_back({2.0 * i + 2.0, 1});
    p.push_back({2.0 * i + 2.0, 4});
    p.push_back({2.0 * i + 1.0, 4});
    p.push_back({2.0 * i + 1.0, 1});
  }
  p.push_back({0, 1});
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.polygon = p;
  s.height = 1.0;
  const TriangleMesh m = Tessellate(s);
  // Geometrically closed; the caps may have T-junctions where clipping made
  // corners collinear (such corners are dropped, not kept as zero-area
  // triangles).
  EXPECT_NEAR(SignedVolume(m), 10.0 + 5 * 3.0, 1e-9);
}

TEST(Tessellate, MeshAppliesScaleThenOrigin) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  s.scale = Vec3(2.0, 3.0, 4.0);
  s.origin = MakeTransformRpy(Vec3(10, 0, 0), {0.0, 0.0, 0.0});
  const TriangleMesh m = Tessellate(s);
  ExpectVecNear(m.vertices[1], Vec3(12, 0, 0), kTol);
  ExpectVecNear(m.vertices[2], Vec3(10, 3, 0), kTol);
  ExpectVecNear(m.vertices[3], Vec3(10, 0, 4), kTol);
  EXPECT_NEAR(SignedVolume(m), 24.0 / 6.0, 1e-12);
  // A mirroring scale keeps the triangles facing outward.
  s.scale = Vec3(-1.0, 1.0, 1.0);
  s.origin = Transform::Identity();
  EXPECT_NEAR(SignedVolume(Tessellate(s)), 1.0 / 6.0, 1e-12);
}

TEST(Tessellate, RejectsBadSizes) {
  Shape box;
  box.size = Vec3(1.0, 0.0, 1.0);
  ExpectError([&] { Tessellate(box); }, ErrorCode::kBadValue, "", R"(size\.y)");
  box.size = Vec3(1.0, 1.0, std::nan(""));
  ExpectError([&] { Tessellate(box); }, ErrorCode::kBadValue, "", R"(size\.z)");
  Shape cyl;
  cyl.kind = ShapeKind::kCylinder;
  cyl.radius = -1.0;
  cyl.length = 1.0;
  ExpectError([&] { Tessellate(cyl); }, ErrorCode::kBadValue, "", "-1");
  Shape sphere;
  sphere.kind = ShapeKind::kSphere;
  sphere.radius = std::numeric_limits<double>::infinity();
  ExpectError([&] { Tessellate(sphere); }, ErrorCode::kBadValue, "", "radius");
  Shape poly;
  poly.kind = ShapeKind::kPolygon;
  poly.polygon = {{0, 0}, {1, 1}, {0, 0}};
  poly.height = 1.0;
  ExpectError([&] { Tessellate(poly); }, ErrorCode::kBadMesh, "", "3 distinct");
  poly.polygon = {{0, 0}, {1, 1}, {2, 2}};
  ExpectError([&] { Tessellate(poly); }, ErrorCode::kBadMesh, "", "area");
  poly.polygon = {{0, 0}, {1, 0}, {1, 1}};
  poly.height = 0.0;
  ExpectError([&] { Tessellate(poly); }, ErrorCode::kBadValue, "", "height");
  Shape mesh;
  mesh.kind = ShapeKind::kMesh;
  ExpectError([&] { Tessellate(mesh); }, ErrorCode::kBadMesh, "", "mesh");
  mesh.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.mesh.triangles = {{0, 1, 3}};
  ExpectError([&] { Tessellate(mesh); }, ErrorCode::kBadMesh, "", "vertex 3");
  mesh.mesh.triangles = {{0, 1, 2}};
  mesh.scale = Vec3(1.0, 0.0, 1.0);
  ExpectError([&] { Tessellate(mesh); }, ErrorCode::kBadValue, "", "scale");
}

TEST(TriangleMesh, AppendOffsetsIndicesAndMapsVertices) {
  TriangleMesh a;
  a.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.triangles = {{0, 1, 2}};
  TriangleMesh b = a;
  const Transform X = MakeTransformRpy(Vec3(0, 0, 5), {0.0, 0.0, 0.0});
  b.Append(a, X);
  ASSERT_EQ(b.num_vertices(), 6u);
  ASSERT_EQ(b.num_triangles(), 2u);
  EXPECT_EQ(b.triangles[1], (std::array<uint32_t, 3>{3, 4, 5}));
  ExpectVecNear(b.vertices[4], Vec3(1, 0, 5), kTol);
  const TriangleMesh c = a.Transformed(X);
  ExpectVecNear(c.vertices[2], Vec3(0, 1, 5), kTol);
  EXPECT_EQ(c.triangles, a.triangles);
}

TEST(ComputeAabb, EmptyIsEmpty) {
  EXPECT_TRUE(ComputeAabb({}).is_empty());
  const Aabb3 box = ComputeAabb({Vec3(1, 2, 3)});
  EXPECT_FALSE(box.is_empty());
  ExpectVecNear(box.size(), Vec3::Zero(), 0.0);
}

}  // namespace
}  // namespace semap

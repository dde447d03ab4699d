// SPDX-License-Identifier: Apache-2.0
// Tests of the geometry kinds: names, box corners, projection and half-space
// boxes at known positions, and randomized containment of every vertex in
// hull3d, obb3d, hull2d and obb2d (random meshes, random transforms), tight
// transformed AABBs, oriented boxes no larger than axis-aligned ones, and
// degenerate inputs (flat, linear, single point).
#include "core/geometry/geometry_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <numbers>
#include <random>

#include "core/common/error.h"
#include "core/geometry/mesh_io.h"

namespace semap {
namespace {

using ::testing::HasSubstr;

double Tolerance(const std::vector<Vec3>& pts) {
  const Aabb3 box = ComputeAabb(pts);
  const double s =
      std::max({box.size().maxCoeff(), box.min.cwiseAbs().maxCoeff(),
                box.max.cwiseAbs().maxCoeff()});
  return kContainmentTolerance * (1.0 + s);
}

// Distance by which p is outside the hull's face planes (<= 0 inside).
double OutsideHull3(const ConvexHull3& hull, const Vec3& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& t : hull.mesh.triangles) {
    const Vec3& a = hull.mesh.vertices[t[0]];
    const Vec3 n =
        (hull.mesh.vertices[t[1]] - a).cross(hull.mesh.vertices[t[2]] - a);
    if (n.norm() == 0.0) continue;
    worst = std::max(worst, n.normalized().dot(p - a));
  }
  return worst;
}

double OutsideObb3(const Obb3& box, const Vec3& p) {
  const Vec3 q = box.axes.transpose() * (p - box.center);
  return (q.cwiseAbs() - box.half_extents).maxCoeff();
}

double OutsideObb2(const Obb2& box, const Vec2& p) {
  const Vec2 q = box.axes.transpose() * (p - box.center);
  return (q.cwiseAbs() - box.half_extents).maxCoeff();
}

double OutsideHull2(const ConvexHull2& hull, const Vec2& p) {
  const size_t n = hull.points.size();
  if (n < 3) return 0.0;
  double worst = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e = (hull.points[(i + 1) % n] - hull.points[i]).normalized();
    const Vec2 inward(-e.y(), e.x());
    worst = std::max(worst, -inward.dot(p - hull.points[i]));
  }
  return worst;
}

double SignedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  }
  return v / 6.0;
}

double PolygonArea(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

// Checks every kind of `set` against the points it was made from.
void ExpectContains(const GeometrySet& set, const std::vector<Vec3>& pts) {
  const double tol = Tolerance(pts);
  double hull3 = -1, obb3 = -1, hull2 = -1, obb2 = -1;
  for (const Vec3& p : pts) {
    hull3 = std::max(hull3, OutsideHull3(set.hull3.get(), p));
    obb3 = std::max(obb3, OutsideObb3(set.obb3.get(), p));
    hull2 = std::max(hull2, OutsideHull2(set.hull2, p.head<2>()));
    obb2 = std::max(obb2, OutsideObb2(set.obb2, p.head<2>()));
    EXPECT_TRUE((p.array() >= set.aabb3.min.array()).all());
    EXPECT_TRUE((p.array() <= set.aabb3.max.array()).all());
  }
  EXPECT_LE(hull3, tol);
  EXPECT_LE(obb3, tol);
  EXPECT_LE(hull2, tol);
  EXPECT_LE(obb2, tol);
  // Axes are orthonormal and right-handed.
  EXPECT_TRUE((set.obb3.get().axes.transpose() * set.obb3.get().axes)
                  .isApprox(Mat3::Identity(), 1e-9));
  EXPECT_NEAR(set.obb3.get().axes.determinant(), 1.0, 1e-9);
  EXPECT_TRUE((set.obb2.axes.transpose() * set.obb2.axes)
                  .isApprox(Eigen::Matrix2d::Identity(), 1e-9));
  EXPECT_GE(PolygonArea(set.hull2.points), 0.0);
}

Transform RandomTransform(std::mt19937* rng) {
  std::uniform_real_distribution<double> pos(-100.0, 100.0);
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(*rng), g(*rng), g(*rng), g(*rng));
  q.normalize();
  return MakeTransform(Vec3(pos(*rng), pos(*rng), pos(*rng)),
                       q.toRotationMatrix());
}

TriangleMesh RandomMesh(std::mt19937* rng) {
  std::uniform_int_distribution<int> kind(0, 5);
  std::uniform_real_distribution<double> size(0.01, 10.0);
  Shape s;
  switch (kind(*rng)) {
    case 0:
      s.kind = ShapeKind::kBox;
      s.size = Vec3(size(*rng), size(*rng), size(*rng));
      break;
    case 1:
      s.kind = ShapeKind::kCylinder;
      s.radius = size(*rng);
      s.length = size(*rng);
      break;
    case 2:
      s.kind = ShapeKind::kSphere;
      s.radius = size(*rng);
      break;
    case 3: {
      s.kind = ShapeKind::kPolygon;
      s.height = size(*rng);
      const int n = std::uniform_int_distribution<int>(3, 12)(*rng);
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        const double r = size(*rng);
        s.polygon.push_back(Vec2(r * std::cos(a), r * std::sin(a)));
      }
      break;
    }
    default: {  // a random point soup (mesh triangles are irrelevant here)
      s.kind = ShapeKind::kMesh;
      const int n = std::uniform_int_distribution<int>(4, 400)(*rng);
      std::normal_distribution<double> g(0.0, size(*rng));
      for (int i = 0; i < n; ++i) {
        s.mesh.vertices.push_back(Vec3(g(*rng), g(*rng), 0.2 * g(*rng)));
      }
      for (int i = 0; i + 2 < n; i += 3) {
        s.mesh.triangles.push_back(
            {uint32_t(i), uint32_t(i + 1), uint32_t(i + 2)});
      }
    }
  }
  s.origin = RandomTransform(rng);
  return Tessellate(s);
}

TEST(GeometryKind, NamesRoundTrip) {
  for (GeometryKind k :
       {GeometryKind::kPosition2d, GeometryKind::kPosition3d,
        GeometryKind::kAabb2d, GeometryKind::kAabb3d, GeometryKind::kObb2d,
        GeometryKind::kObb3d, GeometryKind::kHull2d, GeometryKind::kHull3d,
        GeometryKind::kBody, GeometryKind::kFootprint2d}) {
    EXPECT_EQ(ParseGeometryKind(ToString(k)), k);
  }
  EXPECT_EQ(std::string(ToString(GeometryKind::kAabb3d)), "aabb3d");
  EXPECT_FALSE(ParseGeometryKind("aabb").has_value());
  EXPECT_TRUE(Is2d(GeometryKind::kHull2d));
  EXPECT_TRUE(Is2d(GeometryKind::kPosition2d));
  EXPECT_TRUE(Is2d(GeometryKind::kFootprint2d));
  EXPECT_FALSE(Is2d(GeometryKind::kObb3d));
  EXPECT_FALSE(Is2d(GeometryKind::kBody));
  EXPECT_EQ(std::string(ToString(Direction::kLeft)), "left");
}

TEST(Obb3, CornersAndTransformed) {
  Obb3 b;
  b.center = Vec3(1, 2, 3);
  b.half_extents = Vec3(1, 2, 3);
  const auto c = b.Corners();
  EXPECT_EQ(c[0], Vec3(0, 0, 0));
  EXPECT_EQ(c[7], Vec3(2, 4, 6));
  EXPECT_EQ(c[1], Vec3(2, 0, 0));
  EXPECT_EQ(c[2], Vec3(0, 4, 0));
  EXPECT_EQ(c[4], Vec3(0, 0, 6));
  const Transform X =
      MakeTransformRpy(Vec3(10, 0, 0), {0.0, 0.0, std::numbers::pi / 2});
  const Obb3 t = b.Transformed(X);
  EXPECT_TRUE(t.center.isApprox(Vec3(8, 1, 3)));
  const auto tc = t.Corners();
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(tc[i].isApprox(X * c[i], 1e-12));
}

TEST(Obb2, CornersAreCounterClockwise) {
  Obb2 b;
  b.center = Vec2(1, 1);
  b.half_extents = Vec2(2, 1);
  auto c = b.Corners();
  EXPECT_NEAR(PolygonArea({c.begin(), c.end()}), 8.0, 1e-12);
  b.axes << 0, 1, 1, 0;  // a reflection: still counter-clockwise corners
  c = b.Corners();
  EXPECT_NEAR(PolygonArea({c.begin(), c.end()}), 8.0, 1e-12);
}

TEST(ProjectionBox, UnitBoxAtKnownPositions) {
  Obb3 box;
  box.center = Vec3(2, 0, 0);
  box.half_extents = Vec3(0.5, 0.5, 0.5);
  const std::map<Direction, Vec3> centers = {
      {Direction::kFront, Vec3(3, 0, 0)}, {Direction::kBehind, Vec3(1, 0, 0)},
      {Direction::kLeft, Vec3(2, 1, 0)},  {Direction::kRight, Vec3(2, -1, 0)},
      {Direction::kAbove, Vec3(2, 0, 1)}, {Direction::kBelow, Vec3(2, 0, -1)}};
  for (const auto& [d, c] : centers) {
    SCOPED_TRACE(ToString(d));
    const Obb3 p = ProjectionBox(box, d, 1.0);
    EXPECT_TRUE(p.center.isApprox(c, 1e-12)) << p.center.transpose();
    EXPECT_TRUE(p.half_extents.isApprox(Vec3(0.5, 0.5, 0.5)));
  }
  const Obb3 far = ProjectionBox(box, Direction::kFront, 2.0);
  EXPECT_TRUE(far.center.isApprox(Vec3(3.5, 0, 0)));
  EXPECT_TRUE(far.half_extents.isApprox(Vec3(1.0, 0.5, 0.5)));
  // Yawed by 90 degrees, the box's front faces world +y (REP-103).
  const Obb3 yawed = box.Transformed(
      MakeTransformRpy(Vec3::Zero(), {0.0, 0.0, std::numbers::pi / 2}));
  const Obb3 front = ProjectionBox(yawed, Direction::kFront, 1.0);
  EXPECT_TRUE(front.center.isApprox(Vec3(0, 3, 0), 1e-12))
      << front.center.transpose();
  const Obb3 left = ProjectionBox(yawed, Direction::kLeft, 1.0);
  EXPECT_TRUE(left.center.isApprox(Vec3(-1, 2, 0), 1e-12));
  EXPECT_THROW(ProjectionBox(box, Direction::kFront, -1.0), Error);
}

TEST(HalfSpaceBox, UnitBoxAtKnownPositions) {
  Obb3 box;
  box.half_extents = Vec3(0.5, 0.5, 0.5);
  const Obb3 front = HalfSpaceBox(box, Direction::kFront, 1.0);
  EXPECT_TRUE(front.center.isApprox(Vec3(1.0, 0, 0)));
  EXPECT_TRUE(front.half_extents.isApprox(Vec3(0.5, 1.5, 1.5)));
  const Obb3 below = HalfSpaceBox(box, Direction::kBelow, 2.0);
  EXPECT_TRUE(below.center.isApprox(Vec3(0, 0, -1.5)));
  EXPECT_TRUE(below.half_extents.isApprox(Vec3(2.5, 2.5, 1.0)));
  // Uses the largest extent: a flat 4 x 1 x 0.2 slab.
  box.half_extents = Vec3(2.0, 0.5, 0.1);
  const Obb3 above = HalfSpaceBox(box, Direction::kAbove, 0.5);
  EXPECT_TRUE(above.center.isApprox(Vec3(0, 0, 0.1 + 1.0)));
  EXPECT_TRUE(above.half_extents.isApprox(Vec3(4.0, 2.5, 1.0)));
  EXPECT_THROW(HalfSpaceBox(box, Direction::kFront, std::nan("")), Error);
}

TEST(MakeObb3, FromAabb) {
  Aabb3 a;
  a.Extend(Vec3(0, 0, 0));
  a.Extend(Vec3(2, 4, 6));
  const Obb3 b = MakeObb3(a);
  EXPECT_EQ(b.center, Vec3(1, 2, 3));
  EXPECT_EQ(b.half_extents, Vec3(1, 2, 3));
  EXPECT_EQ(b.axes, Mat3::Identity());
}

TEST(ComputeGeometrySet, UnitBoxKinds) {
  Shape s;
  s.size = Vec3(1, 2, 3);
  auto body = std::make_shared<const TriangleMesh>(Tessellate(s));
  const GeometrySet set = ComputeGeometrySet(body);
  EXPECT_EQ(set.position, Vec3::Zero());
  EXPECT_TRUE(set.aabb3.min.isApprox(Vec3(-0.5, -1, -1.5)));
  EXPECT_TRUE(set.aabb2.max.isApprox(Vec2(0.5, 1)));
  EXPECT_NEAR(SignedVolume(set.hull3.get().mesh), 6.0, 1e-12);
  EXPECT_EQ(set.hull3.get().mesh.num_vertices(), 8u);
  EXPECT_NEAR(PolygonArea(set.hull2.points), 2.0, 1e-12);
  EXPECT_EQ(set.hull2.points.size(), 4u);
  EXPECT_NEAR(8.0 * set.obb3.get().half_extents.prod(), 6.0, 1e-9);
  EXPECT_NEAR(4.0 * set.obb2.half_extents.prod(), 2.0, 1e-9);
  EXPECT_EQ(set.body, body);
  ExpectContains(set, body->vertices);
}

TEST(ComputeGeometrySet, HullIsClosedAndOutward) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  TriangleMesh m;
  for (int i = 0; i < 500; ++i) m.vertices.emplace_back(g(rng), g(rng), g(rng));
  const GeometrySet set =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(m));
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : set.hull3.get().mesh.triangles) {
    for (int i = 0; i < 3; ++i) ++edges[{t[i], t[(i + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  EXPECT_GT(SignedVolume(set.hull3.get().mesh), 0.0);
  ExpectContains(set, m.vertices);
}

TEST(ComputeGeometrySet, RandomMeshesAndTransformsContainEveryVertex) {
  // SEMAP_GEOMETRY_SEEDS=n runs n seeds instead of CI's 60 (the long run).
  const char* env = std::getenv("SEMAP_GEOMETRY_SEEDS");
  const unsigned seeds = env != nullptr ? std::stoul(env) : 60;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    auto body = std::make_shared<const TriangleMesh>(RandomMesh(&rng));
    const GeometrySet set = ComputeGeometrySet(body);
    ExpectContains(set, body->vertices);
    EXPECT_LE(8.0 * set.obb3.get().half_extents.prod(),
              set.aabb3.size().prod() * (1.0 + 1e-12));
    for (int k = 0; k < 3; ++k) {
      const Transform X = RandomTransform(&rng);
      const GeometrySet w = TransformGeometrySet(set, X);
      std::vector<Vec3> mapped;
      for (const Vec3& v : body->vertices) mapped.push_back(X * v);
      ExpectContains(w, mapped);
      // The world AABB is the tight box of the mapped body vertices.
      const Aabb3 tight = ComputeAabb(mapped);
      const double tol = 1e-12 * (1.0 + tight.max.cwiseAbs().maxCoeff());
      EXPECT_LE((w.aabb3.min - tight.min).cwiseAbs().maxCoeff(), tol);
      EXPECT_LE((w.aabb3.max - tight.max).cwiseAbs().maxCoeff(), tol);
      EXPECT_TRUE(w.aabb2.min.isApprox(tight.min.head<2>()));
      EXPECT_TRUE(w.position.isApprox(X.translation()));
      EXPECT_TRUE(w.X_body.isApprox(X));
      EXPECT_EQ(w.body, body);
      // Mapping twice composes.
      const GeometrySet w2 = TransformGeometrySet(w, X);
      EXPECT_TRUE(w2.X_body.isApprox(X * X));
    }
  }
}

TEST(ComputeGeometrySet, ObbIsSmallerThanAabbForRotatedBoxes) {
  std::mt19937 rng(42);
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE(i);
    Shape s;
    std::uniform_real_distribution<double> size(0.1, 3.0);
    s.size = Vec3(size(rng), size(rng), size(rng));
    s.origin = RandomTransform(&rng);
    const GeometrySet set =
        ComputeGeometrySet(std::make_shared<const TriangleMesh>(Tessellate(s)));
    const double obb = 8.0 * set.obb3.get().half_extents.prod();
    EXPECT_LE(obb, set.aabb3.size().prod());
    // CGAL's search finds the box itself (up to its optimiser's accuracy).
    EXPECT_LT(obb, 1.05 * s.size.prod());
    EXPECT_LT(4.0 * set.obb2.half_extents.prod(),
              set.aabb3.size().head<2>().prod() * (1.0 + 1e-12));
  }
}

TEST(ComputeGeometrySet, Obb2IsTheMinimumAreaRectangle) {
  // Brute force over many directions never beats the calipers.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 10; ++trial) {
    TriangleMesh m;
    for (int i = 0; i < 60; ++i) {
      m.vertices.emplace_back(3 * g(rng), g(rng), g(rng));
    }
    const GeometrySet set =
        ComputeGeometrySet(std::make_shared<const TriangleMesh>(m));
    const double area = 4.0 * set.obb2.half_extents.prod();
    for (int k = 0; k < 720; ++k) {
      const double a = std::numbers::pi * k / 720;
      const Vec2 u(std::cos(a), std::sin(a)), v(-u.y(), u.x());
      double lu = 1e300, hu = -1e300, lv = 1e300, hv = -1e300;
      for (const Vec3& p : m.vertices) {
        lu = std::min(lu, p.head<2>().dot(u));
        hu = std::max(hu, p.head<2>().dot(u));
        lv = std::min(lv, p.head<2>().dot(v));
        hv = std::max(hv, p.head<2>().dot(v));
      }
      EXPECT_LE(area, (hu - lu) * (hv - lv) * (1.0 + 1e-9));
    }
  }
}

TEST(ComputeGeometrySet, DegenerateInputsDoNotCrash) {
  std::vector<std::vector<Vec3>> cases = {
      {{1, 2, 3}},                                       // one point
      {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}},                 // repeated point
      {{0, 0, 0}, {1, 1, 1}},                            // segment
      {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {0.5, .5, .5}},  // collinear
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},                 // single triangle
      {{0, 0, 5}, {0, 0, 6}, {0, 1, 5}, {0, 1, 6}, {0, .5, 5.5}},  // flat, x=0
      {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {.5, .5, 1}},   // flat floor
  };
  for (size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE("case " + std::to_string(c));
    TriangleMesh m;
    m.vertices = cases[c];
    if (m.num_vertices() >= 3) m.triangles = {{0, 1, 2}};
    const GeometrySet set =
        ComputeGeometrySet(std::make_shared<const TriangleMesh>(m));
    ExpectContains(set, m.vertices);
    EXPECT_NEAR(set.obb3.get().half_extents.minCoeff(), 0.0, 1e-12);
    const GeometrySet w = TransformGeometrySet(
        set, MakeTransformRpy(Vec3(1, 2, 3), {0.3, 0.2, 0.1}));
    std::vector<Vec3> mapped;
    for (const Vec3& v : m.vertices) {
      mapped.push_back(MakeTransformRpy(Vec3(1, 2, 3), {0.3, 0.2, 0.1}) * v);
    }
    ExpectContains(w, mapped);
  }
  // The flat floor is a closed two-sided square.
  TriangleMesh floor;
  floor.vertices = cases.back();
  const GeometrySet f =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(floor));
  EXPECT_EQ(f.hull3.get().mesh.num_vertices(), 4u);
  EXPECT_EQ(f.hull3.get().mesh.num_triangles(), 4u);
  EXPECT_NEAR(f.obb3.get().half_extents.prod(), 0.0, 1e-15);
  EXPECT_NEAR(4.0 * f.obb2.half_extents.prod(), 1.0, 1e-12);
  // The segment has its two end points and no triangles.
  TriangleMesh seg;
  seg.vertices = cases[3];
  const GeometrySet s =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(seg));
  EXPECT_EQ(s.hull3.get().mesh.num_vertices(), 2u);
  EXPECT_EQ(s.hull3.get().mesh.num_triangles(), 0u);
  EXPECT_NEAR(s.obb3.get().half_extents.maxCoeff(), std::sqrt(3.0), 1e-12);
  // The plane.obj of bullet3 (2 triangles, zero thickness).
  auto plane = std::make_shared<const TriangleMesh>(
      ReadMeshFile(std::string(SEMAP_TEST_DATA) + "/urdf/bullet3/plane.obj"));
  const GeometrySet p = ComputeGeometrySet(plane);
  EXPECT_NEAR(4.0 * p.obb2.half_extents.prod(), 900.0, 1e-9);
}

TEST(ComputeGeometrySet, RejectsBadBodies) {
  EXPECT_THROW(ComputeGeometrySet(nullptr), Error);
  try {
    ComputeGeometrySet(std::make_shared<const TriangleMesh>());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
  }
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, std::nan(""), 0}};
  try {
    ComputeGeometrySet(std::make_shared<const TriangleMesh>(m));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
    EXPECT_THAT(e.what(), HasSubstr("vertex 1"));
  }
}

TEST(MergeGeometrySets, UnionOfTwoBoxes) {
  Shape s;
  s.size = Vec3(1, 1, 1);
  auto body = std::make_shared<const TriangleMesh>(Tessellate(s));
  const GeometrySet local = ComputeGeometrySet(body);
  const Transform Xa = MakeTransformRpy(Vec3(0, 0, 0), {0.0, 0.0, 0.5});
  const Transform Xb = MakeTransformRpy(Vec3(3, 0, 0), {0.0, 0.3, 0.0});
  const GeometrySet a = TransformGeometrySet(local, Xa);
  const GeometrySet b = TransformGeometrySet(local, Xb);
  const GeometrySet m = MergeGeometrySets({&a, &b}, Vec3(1, 1, 1));
  EXPECT_EQ(m.position, Vec3(1, 1, 1));
  ASSERT_NE(m.body, nullptr);
  EXPECT_EQ(m.body->num_vertices(), 16u);
  EXPECT_EQ(m.body->num_triangles(), 24u);
  EXPECT_TRUE(m.X_body.isApprox(Transform::Identity()));
  Aabb3 both = a.aabb3;
  both.Extend(b.aabb3);
  EXPECT_TRUE(m.aabb3.min.isApprox(both.min));
  EXPECT_TRUE(m.aabb3.max.isApprox(both.max));
  ExpectContains(m, m.body->vertices);
  EXPECT_THROW(MergeGeometrySets({}, Vec3::Zero()), Error);
}

TEST(MergeGeometrySets, BoxFollowsItsTurnedParts) {
  // One 1 x 2 x 3 box turned about z, merged with a small box beside it:
  // the merged box lies along the turned part, not along the frame axes.
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(1, 2, 3);
  const GeometrySet part =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(Tessellate(s)));
  const GeometrySet turned = TransformGeometrySet(
      part, MakeTransformRpy(Vec3(0, 0, 0), {0.0, 0.0, 0.6}));
  const GeometrySet m = MergeGeometrySets({&turned}, Vec3::Zero());
  // Fitted on first read (along the parts' boxes: no search per
  // configuration), not when merged: loading a model reads no box.
  EXPECT_FALSE(m.obb3.known());
  EXPECT_NEAR(8.0 * m.obb3.get().half_extents.prod(), 6.0, 1e-9);
  const Vec3 size = m.aabb3.max - m.aabb3.min;
  EXPECT_GT(size.prod(), 7.0);  // the frame-aligned box is larger
  ExpectContains(m, turned.hull3.get().mesh.vertices);
}

TEST(ComputeGeometrySet, IsRepeatable) {
  // CGAL's hull order depends on allocation; the set must not.
  auto body = std::make_shared<const TriangleMesh>(ReadMeshFile(
      std::string(SEMAP_TEST_DATA) + "/urdf/bullet3/husky/meshes/wheel.stl"));
  const GeometrySet a = ComputeGeometrySet(body);
  const GeometrySet b = ComputeGeometrySet(body);
  EXPECT_EQ(a.hull3.get().mesh.vertices, b.hull3.get().mesh.vertices);
  EXPECT_EQ(a.hull3.get().mesh.triangles, b.hull3.get().mesh.triangles);
  EXPECT_EQ(a.obb3.get().axes, b.obb3.get().axes);
  EXPECT_EQ(a.obb3.get().half_extents, b.obb3.get().half_extents);
  EXPECT_EQ(a.hull2.points, b.hull2.points);
}

TEST(ComputeGeometrySet, ObbSearchIsDeferredAndSharedByMappings) {
  auto body = std::make_shared<const TriangleMesh>(ReadMeshFile(
      std::string(SEMAP_TEST_DATA) + "/urdf/bullet3/husky/meshes/wheel.stl"));
  const GeometrySet set = ComputeGeometrySet(body);
  EXPECT_FALSE(set.obb3.known());  // nothing read it yet
  const Transform X = MakeTransformRpy(Vec3(1, -2, 0.5), {0.3, -0.2, 0.7});
  const GeometrySet mapped = TransformGeometrySet(set, X);
  const GeometrySet twice = TransformGeometrySet(mapped, X.inverse());
  EXPECT_FALSE(mapped.obb3.known());
  // Read through the mappings first: the search runs in the body frame.
  const Obb3 m = mapped.obb3.get();
  const Obb3 eager = set.obb3.get().Transformed(X);
  EXPECT_LT((m.center - eager.center).norm(), 1e-12);
  EXPECT_LT((m.axes - eager.axes).norm(), 1e-12);
  EXPECT_EQ(m.half_extents, eager.half_extents);
  EXPECT_LT((twice.obb3.get().center - set.obb3.get().center).norm(), 1e-12);
  // Every hull vertex lies in the mapped box.
  const Mat3 R = m.axes.transpose();
  for (const Vec3& v : mapped.hull3.get().mesh.vertices) {
    const Vec3 q = R * (v - m.center);
    EXPECT_TRUE((q.cwiseAbs().array() <= m.half_extents.array() + 1e-9).all());
  }
  // A mesh of few vertices defers its hull too, and its box with it (a flat
  // one's box is its rectangle, found with the hull); its boxes and
  // footprint come from its vertices at once.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  flat.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  const GeometrySet small =
      ComputeGeometrySet(std::make_shared<const TriangleMesh>(flat));
  EXPECT_FALSE(small.hull3.known());
  EXPECT_FALSE(small.obb3.known());
  EXPECT_EQ(small.hull2.points.size(), 4u);
  EXPECT_EQ(small.aabb3.max, Vec3(1, 1, 0));
  Vec3 half = small.obb3.get().half_extents;
  std::sort(half.data(), half.data() + 3);
  EXPECT_LT((half - Vec3(0, 0.5, 0.5)).norm(), 1e-12);
  EXPECT_EQ(small.hull3.get().mesh.vertices.size(), 4u);  // not the center
}

TEST(ComputeGeometrySet, LargeMeshFromData) {
  // franka visual link6: 21,620 triangles. Timing is printed, not asserted.
  auto body = std::make_shared<const TriangleMesh>(
      ReadMeshFile(std::string(SEMAP_TEST_DATA) +
                   "/urdf/bullet3/franka_panda/meshes/visual/link6.obj"));
  const auto t0 = std::chrono::steady_clock::now();
  const GeometrySet set = ComputeGeometrySet(body);
  const auto t1 = std::chrono::steady_clock::now();
  std::cout << "[ info ] ComputeGeometrySet on " << body->num_triangles()
            << " triangles (" << body->num_vertices() << " vertices, "
            << set.hull3.get().mesh.num_vertices() << " hull vertices): "
            << std::chrono::duration<double, std::milli>(t1 - t0).count()
            << " ms\n";
  ExpectContains(set, body->vertices);
}

}  // namespace
}  // namespace semap

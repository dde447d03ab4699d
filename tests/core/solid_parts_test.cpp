// SPDX-License-Identifier: Apache-2.0
// Tests of `body` on meshes that are not one closed surface (docs/tests.md,
// "## 3D"): unions of overlapping, touching, disjoint and nested closed
// boxes (as CAD exports and URDF links with several collision shapes are),
// and open meshes (a box missing a face, a single triangle sheet). The
// references are written here without the library: for unions of
// axis-aligned boxes the distance is the smallest box-box distance, a point
// is in the union's interior when boxes cover all eight octants around it,
// and a box is covered when every cell of it cut by the boxes' planes is;
// open meshes are measured against brute-force triangle distances.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh.h"
#include "core/spatial/metric.h"
#include "core/spatial/topology.h"
#include "tests/common/mesh_reference.h"
#include "tests/common/test_scale.h"

namespace semap {
namespace {

using K = GeometryKind;
using test::BruteSurfaceDistance;
using test::WorldTriangles;

// ---------------------------------------------------------------------------
// Unions of axis-aligned boxes and their plain references.

using Boxes = std::vector<Aabb3>;

Aabb3 MakeBox(const Vec3& min, const Vec3& max) {
  Aabb3 b;
  b.min = min;
  b.max = max;
  return b;
}

// The boxes' closed meshes concatenated (identical corners of two boxes
// become one vertex when the library welds them).
std::shared_ptr<const TriangleMesh> UnionMesh(const Boxes& boxes) {
  TriangleMesh m;
  for (const Aabb3& b : boxes) {
    Shape s;
    s.kind = ShapeKind::kBox;
    s.size = b.size();
    m.Append(Tessellate(s), MakeTransform(b.center(), Mat3::Identity()));
  }
  return std::make_shared<const TriangleMesh>(std::move(m));
}

GeometrySet SetOf(std::shared_ptr<const TriangleMesh> mesh) {
  return ComputeGeometrySet(std::move(mesh));
}

Operand Op(const GeometrySet& s, K kind) {
  return Operand{&s, kind, "x"};
}

double BoxBoxDistance(const Aabb3& a, const Aabb3& b) {
  const Vec3 gap = (b.min - a.max).cwiseMax(a.min - b.max).cwiseMax(0.0);
  return gap.norm();
}

double UnionDistance(const Boxes& a, const Boxes& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Aabb3& x : a) {
    for (const Aabb3& y : b) best = std::min(best, BoxBoxDistance(x, y));
  }
  return best;
}

bool InClosedBox(const Aabb3& b, const Vec3& p) {
  return (p.array() >= b.min.array()).all() &&
         (p.array() <= b.max.array()).all();
}

bool InUnion(const Boxes& boxes, const Vec3& p) {
  return std::any_of(boxes.begin(), boxes.end(),
                     [&](const Aabb3& b) { return InClosedBox(b, p); });
}

// p is in the interior of the union when each of the eight open octants
// around it is covered by one box that contains p and reaches beyond it in
// that octant's directions.
bool InUnionInterior(const Boxes& boxes, const Vec3& p) {
  for (int octant = 0; octant < 8; ++octant) {
    bool covered = false;
    for (const Aabb3& b : boxes) {
      if (!InClosedBox(b, p)) continue;
      bool reaches = true;
      for (int i = 0; i < 3; ++i) {
        reaches &= (octant >> i & 1) ? b.max[i] > p[i] : b.min[i] < p[i];
      }
      covered |= reaches;
    }
    if (!covered) return false;
  }
  return true;
}

// x is covered by the union: every cell of x cut by the boxes' planes has
// its centre in some box.
bool UnionCovers(const Boxes& boxes, const Aabb3& x) {
  std::array<std::vector<double>, 3> cuts;
  for (int i = 0; i < 3; ++i) {
    cuts[i] = {x.min[i], x.max[i]};
    for (const Aabb3& b : boxes) {
      for (double c : {b.min[i], b.max[i]}) {
        if (c > x.min[i] && c < x.max[i]) cuts[i].push_back(c);
      }
    }
    std::sort(cuts[i].begin(), cuts[i].end());
  }
  for (size_t i = 0; i + 1 < cuts[0].size(); ++i) {
    for (size_t j = 0; j + 1 < cuts[1].size(); ++j) {
      for (size_t k = 0; k + 1 < cuts[2].size(); ++k) {
        const Vec3 c(0.5 * (cuts[0][i] + cuts[0][i + 1]),
                     0.5 * (cuts[1][j] + cuts[1][j + 1]),
                     0.5 * (cuts[2][k] + cuts[2][k + 1]));
        if (!InUnion(boxes, c)) return false;
      }
    }
  }
  return true;
}

// Boxes on a quarter-metre grid in [0, 2]^3: overlaps, shared faces, shared
// corners (welded into non-manifold vertices) and nesting are frequent.
Aabb3 RandomGridBox(std::mt19937& rng) {
  std::uniform_int_distribution<int> corner(0, 6);
  std::uniform_int_distribution<int> size(1, 4);
  Vec3 lo, hi;
  for (int i = 0; i < 3; ++i) {
    lo[i] = 0.25 * corner(rng);
    hi[i] = lo[i] + 0.25 * size(rng);
  }
  return MakeBox(lo, hi);
}

Boxes RandomUnion(std::mt19937& rng, int max_boxes) {
  std::uniform_int_distribution<int> count(1, max_boxes);
  Boxes out(count(rng));
  for (Aabb3& b : out) b = RandomGridBox(rng);
  return out;
}

// A point on the eighth-metre grid (on faces, edges and corners often).
Vec3 RandomGridPoint(std::mt19937& rng) {
  std::uniform_int_distribution<int> g(-1, 18);
  return Vec3(0.125 * g(rng), 0.125 * g(rng), 0.125 * g(rng));
}

std::string Describe(const Boxes& boxes) {
  std::string s;
  for (const Aabb3& b : boxes) {
    s += "[" + std::to_string(b.min.x()) + "," + std::to_string(b.min.y()) +
         "," + std::to_string(b.min.z()) + " .. " + std::to_string(b.max.x()) +
         "," + std::to_string(b.max.y()) + "," + std::to_string(b.max.z()) +
         "] ";
  }
  return s;
}

// One of the boxes, shrunk by an eighth on some sides and grown by up to
// three quarters along one axis: it often spans several boxes, inside the
// union or not.
Aabb3 GrownPart(std::mt19937& rng, const Boxes& boxes) {
  std::uniform_int_distribution<size_t> pick(0, boxes.size() - 1);
  std::uniform_int_distribution<int> coin(0, 1), axis(0, 2), grow(0, 3);
  Aabb3 x = boxes[pick(rng)];
  for (int i = 0; i < 3; ++i) {
    if (x.max[i] - x.min[i] > 0.25) {
      x.min[i] += 0.125 * coin(rng);
      x.max[i] -= 0.125 * coin(rng);
    }
  }
  const int i = axis(rng);
  (coin(rng) ? x.max[i] : x.min[i]) += (coin(rng) ? 0.25 : -0.25) * grow(rng);
  if (x.min[i] >= x.max[i]) std::swap(x.min[i], x.max[i]);
  if (x.min[i] == x.max[i]) x.max[i] += 0.25;
  return x;
}

TEST(SolidParts, BoxUnionDistanceIsSmallestBoxPairDistance) {
  std::mt19937 rng(11);
  for (int iter = 0; iter < testing::Scaled(150); ++iter) {
    const Boxes a = RandomUnion(rng, 4);
    const Boxes b = RandomUnion(rng, 3);
    SCOPED_TRACE(Describe(a) + " vs " + Describe(b));
    const GeometrySet sa = SetOf(UnionMesh(a));
    const GeometrySet sb = SetOf(UnionMesh(b));
    const double expected = UnionDistance(a, b);
    EXPECT_NEAR(MinDistance(Op(sa, K::kBody), Op(sb, K::kBody)), expected,
                1e-9);
    EXPECT_EQ(Intersects(Op(sa, K::kBody), Op(sb, K::kBody)), expected == 0);
    // A single box as every convex kind.
    for (K k : {K::kAabb3d, K::kObb3d, K::kHull3d}) {
      SCOPED_TRACE(ToString(k));
      const Boxes one = {b.front()};
      const GeometrySet s1 = SetOf(UnionMesh(one));
      EXPECT_NEAR(MinDistance(Op(sa, K::kBody), Op(s1, k)),
                  UnionDistance(a, one), 1e-9);
    }
  }
}

TEST(SolidParts, PointInBoxUnionIsInsideWhenBoxesCoverItsNeighbourhood) {
  std::mt19937 rng(12);
  for (int iter = 0; iter < 40; ++iter) {
    const Boxes a = RandomUnion(rng, 4);
    SCOPED_TRACE(Describe(a));
    GeometrySet s = SetOf(UnionMesh(a));
    for (int k = 0; k < 25; ++k) {
      const Vec3 p = RandomGridPoint(rng);
      SCOPED_TRACE(std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
                   std::to_string(p.z()));
      GeometrySet pt = s;
      pt.position = p;
      const bool in = InUnion(a, p);
      const bool interior = InUnionInterior(a, p);
      EXPECT_EQ(Inside(Op(pt, K::kPosition3d), Op(s, K::kBody), Mode::kStrict),
                interior);
      EXPECT_EQ(Intersects(Op(pt, K::kPosition3d), Op(s, K::kBody)), in);
      EXPECT_EQ(Touches(Op(pt, K::kPosition3d), Op(s, K::kBody)),
                in && !interior);
    }
  }
}

TEST(SolidParts, BoxInBoxUnionIsInsideWhenEveryCellIsCovered) {
  std::mt19937 rng(13);
  int covered = 0;
  for (int iter = 0; iter < 200; ++iter) {
    const Boxes a = RandomUnion(rng, 4);
    const Aabb3 x = GrownPart(rng, a);
    SCOPED_TRACE(Describe(a) + " holds? " + Describe({x}));
    const GeometrySet s = SetOf(UnionMesh(a));
    const GeometrySet sx = SetOf(UnionMesh({x}));
    const bool expected = UnionCovers(a, x);
    covered += expected;
    for (K k : {K::kAabb3d, K::kBody}) {
      SCOPED_TRACE(ToString(k));
      EXPECT_EQ(Inside(Op(sx, k), Op(s, K::kBody), Mode::kStrict), expected);
    }
  }
  // The draw reaches both answers often.
  EXPECT_GT(covered, 40);
  EXPECT_LT(covered, 160);
}

TEST(SolidParts, PartInsideAnotherPartAndStackedBoxes) {
  // A small cube inside the overlap of two boxes of one body, a box whose
  // corners coincide with the other's (welded, non-manifold), and a mug-
  // sized box 5 cm beside the stack.
  const Boxes body = {MakeBox(Vec3(0, 0, 0), Vec3(1, 1, 1)),
                      MakeBox(Vec3(0.5, 0, 0), Vec3(1.5, 1, 1)),
                      MakeBox(Vec3(0, 0, 1), Vec3(1, 1, 1.5)),
                      MakeBox(Vec3(0.6, 0.4, 0.4), Vec3(0.9, 0.6, 0.6))};
  const GeometrySet s = SetOf(UnionMesh(body));
  const Boxes inner = {MakeBox(Vec3(0.7, 0.45, 0.45), Vec3(0.8, 0.55, 0.55))};
  const GeometrySet si = SetOf(UnionMesh(inner));
  EXPECT_TRUE(Inside(Op(si, K::kBody), Op(s, K::kBody), Mode::kStrict));
  EXPECT_DOUBLE_EQ(MinDistance(Op(si, K::kBody), Op(s, K::kBody)), 0.0);
  EXPECT_FALSE(Touches(Op(si, K::kBody), Op(s, K::kBody)));
  // Crossing the shared face of the two stacked boxes stays inside.
  const Boxes across = {MakeBox(Vec3(0.2, 0.2, 0.8), Vec3(0.4, 0.4, 1.2))};
  const GeometrySet sa = SetOf(UnionMesh(across));
  EXPECT_TRUE(Inside(Op(sa, K::kBody), Op(s, K::kBody), Mode::kStrict));
  const Boxes mug = {MakeBox(Vec3(1.55, 0.2, 0.2), Vec3(1.65, 0.3, 0.3))};
  const GeometrySet sm = SetOf(UnionMesh(mug));
  EXPECT_NEAR(MinDistance(Op(sm, K::kBody), Op(s, K::kBody)), 0.05, 1e-12);
  EXPECT_NEAR(MinDistance(Op(sm, K::kAabb3d), Op(s, K::kBody)), 0.05, 1e-12);
  // Above the lower-right box, under the overhang's level: 0.25 from both.
  GeometrySet p = s;
  p.position = Vec3(1.25, 0.5, 1.25);
  EXPECT_NEAR(MinDistance(Op(p, K::kPosition3d), Op(s, K::kBody)), 0.25, 1e-12);
  EXPECT_FALSE(Intersects(Op(p, K::kPosition3d), Op(s, K::kBody)));
}

// ---------------------------------------------------------------------------
// Open meshes.

// The unit box centred at the origin without its top face (z = 0.5).
std::shared_ptr<const TriangleMesh> OpenTopBox() {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(1, 1, 1);
  TriangleMesh m = Tessellate(s);
  std::vector<std::array<uint32_t, 3>> kept;
  for (const auto& t : m.triangles) {
    const bool top = m.vertices[t[0]].z() > 0.49 &&
                     m.vertices[t[1]].z() > 0.49 && m.vertices[t[2]].z() > 0.49;
    if (!top) kept.push_back(t);
  }
  m.triangles = kept;
  return std::make_shared<const TriangleMesh>(std::move(m));
}

TEST(SolidParts, OpenBoxDistanceIsToItsWalls) {
  const auto mesh = OpenTopBox();
  ASSERT_EQ(mesh->triangles.size(), 10u);
  const GeometrySet cup = SetOf(mesh);
  const auto walls = WorldTriangles(*mesh, Transform::Identity());
  // Above the open top: the nearest points are on the rim, not on the
  // missing face the hull would close it with.
  for (double h : {0.1, 0.3, 1.0}) {
    GeometrySet p = cup;
    p.position = Vec3(0, 0, 0.5 + h);
    const auto point = WorldTriangles(TriangleMesh{{p.position}, {{0, 0, 0}}},
                                      Transform::Identity());
    const double expected = BruteSurfaceDistance(point, walls);
    EXPECT_NEAR(expected, std::sqrt(h * h + 0.25), 1e-12);
    EXPECT_NEAR(MinDistance(Op(p, K::kPosition3d), Op(cup, K::kBody)), expected,
                1e-9);
    EXPECT_LT(MinDistance(Op(p, K::kPosition3d), Op(cup, K::kHull3d)),
              expected - 0.01);
  }
  // A ball in the cup is inside it (most of the sphere around it sees
  // walls); a ball above it is not, and is as far as the rim.
  Shape ball;
  ball.kind = ShapeKind::kSphere;
  ball.radius = 0.1;
  const auto ball_mesh = std::make_shared<const TriangleMesh>(Tessellate(ball));
  const GeometrySet in = TransformGeometrySet(
      SetOf(ball_mesh), MakeTransform(Vec3(0, 0, -0.1), Mat3::Identity()));
  EXPECT_TRUE(Inside(Op(in, K::kBody), Op(cup, K::kBody), Mode::kStrict));
  EXPECT_DOUBLE_EQ(MinDistance(Op(in, K::kBody), Op(cup, K::kBody)), 0.0);
  const GeometrySet above = TransformGeometrySet(
      SetOf(ball_mesh), MakeTransform(Vec3(0, 0, 1.0), Mat3::Identity()));
  EXPECT_FALSE(Inside(Op(above, K::kBody), Op(cup, K::kBody), Mode::kStrict));
  EXPECT_NEAR(
      MinDistance(Op(above, K::kBody), Op(cup, K::kBody)),
      BruteSurfaceDistance(WorldTriangles(*above.body, above.X_body), walls),
      1e-9);
}

TEST(SolidParts, TriangleSheetIsItsSurface) {
  const auto sheet = std::make_shared<const TriangleMesh>(
      TriangleMesh{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {{0, 1, 2}}});
  const GeometrySet s = SetOf(sheet);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1, 2);
  for (int k = 0; k < 50; ++k) {
    GeometrySet p = s;
    p.position = Vec3(u(rng), u(rng), u(rng));
    const Vec3 q = test::ClosestOnTriangle(p.position, Vec3(0, 0, 0),
                                           Vec3(1, 0, 0), Vec3(0, 1, 0));
    EXPECT_NEAR(MinDistance(Op(p, K::kPosition3d), Op(s, K::kBody)),
                (q - p.position).norm(), 1e-12);
  }
  // A point on the sheet meets it; nothing is strictly inside a surface.
  GeometrySet on = s;
  on.position = Vec3(0.25, 0.25, 0);
  EXPECT_TRUE(Intersects(Op(on, K::kPosition3d), Op(s, K::kBody)));
  EXPECT_DOUBLE_EQ(MinDistance(Op(on, K::kPosition3d), Op(s, K::kBody)), 0.0);
  EXPECT_FALSE(Inside(Op(on, K::kPosition3d), Op(s, K::kBody), Mode::kStrict));
}

}  // namespace
}  // namespace semap

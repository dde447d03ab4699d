// SPDX-License-Identifier: Apache-2.0
// Tests of the union of projected triangles that footprints are made of
// (UnionOfTriangles in core/spatial/planar_internal.h): on inputs where
// Boost.Geometry 1.74's own union throws or silently returns nothing
// (triangles a few hundred ulp wide), the result is a valid set of
// polygons with disjoint interiors covering exactly the triangles, or a
// kBadMesh error that gives the triangles, never a wrong answer. The
// reference is written here: lattice triangles, sample points classified
// by exact integer orientation, and point-in-polygon by crossing number.
// Boost.Geometry's overlay code gives false -Wmaybe-uninitialized positives
// (its rescale factor) at -O2; it is not our code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/spatial/planar_internal.h"

namespace semap {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint, false, true>;
using BgMulti = bg::model::multi_polygon<BgPolygon>;
using Triangle = std::array<Vec2, 3>;
using internal::PlanePolygon;
using internal::UnionOfTriangles;

// Lattice point (i, j) with spacing `step` ulp of 1.0, at (1, 1).
Vec2 Lattice(double i, double j, int step) {
  const double u = std::ldexp(1.0, -52) * step;
  return Vec2(1.0 + i * u, 1.0 + j * u);
}

// Back to lattice coordinates (exact: 1 <= x < 2 and step a power of two).
Vec2 ToLattice(const Vec2& p, int step) {
  const double u = std::ldexp(1.0, -52) * step;
  return Vec2((p.x() - 1.0) / u, (p.y() - 1.0) / u);
}

BgMulti ToBg(const Triangle& t) {
  BgPolygon p;
  for (const Vec2& v : t) p.outer().push_back(BgPoint(v.x(), v.y()));
  p.outer().push_back(p.outer().front());
  bg::correct(p);
  return BgMulti{p};
}

// Does Boost's own union of the two triangles throw?
bool BoostThrows(const Triangle& a, const Triangle& b) {
  BgMulti out;
  try {
    bg::union_(ToBg(a), ToBg(b), out);
  } catch (const std::exception&) {
    return true;
  }
  return false;
}

double Cross(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
}

// Signed distance-like test against integer lattice triangles: exact for
// the sample points used (multiples of 1/256).
bool InTriangle(const Triangle& t, const Vec2& p) {
  const double s = Cross(t[0], t[1], t[2]) > 0 ? 1.0 : -1.0;
  for (int i = 0; i < 3; ++i) {
    if (s * Cross(t[i], t[(i + 1) % 3], p) < 0) return false;
  }
  return true;
}

// Distance from p to the nearest edge line segment of the triangles.
double EdgeClearance(const std::vector<Triangle>& ts, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : ts) {
    for (int i = 0; i < 3; ++i) {
      const Vec2 a = t[i], b = t[(i + 1) % 3];
      const double len2 = (b - a).squaredNorm();
      const double s = std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0);
      best = std::min(best, (a + s * (b - a) - p).norm());
    }
  }
  return best;
}

bool InRing(const std::vector<Vec2>& ring, const Vec2& p) {
  bool in = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

// How many result polygons hold p (outer ring minus holes), in lattice
// coordinates.
int Holders(const std::vector<PlanePolygon>& polygons, const Vec2& p,
            int step) {
  int n = 0;
  for (const PlanePolygon& poly : polygons) {
    std::vector<std::vector<Vec2>> rings;
    for (const auto& ring : poly) {
      std::vector<Vec2> r;
      for (const Vec2& v : ring) r.push_back(ToLattice(v, step));
      rings.push_back(std::move(r));
    }
    bool in = InRing(rings[0], p);
    for (size_t h = 1; h < rings.size() && in; ++h) in = !InRing(rings[h], p);
    n += in;
  }
  return n;
}

TEST(PlanarUnion, TrianglesBoostThrowsOnGiveTheirExactUnion) {
  // Two triangles 4 x 8 ulp wide overlapping in a third triangle; their
  // union is the pentagon (0,0) (4,0) (4,4) (2,2) (0,4), all lattice points.
  const int step = 8;
  const Triangle a = {Lattice(0, 0, step), Lattice(4, 0, step),
                      Lattice(0, 4, step)};
  const Triangle b = {Lattice(0, 0, step), Lattice(4, 0, step),
                      Lattice(4, 4, step)};
  ASSERT_TRUE(BoostThrows(a, b));
  const std::vector<PlanePolygon> u = UnionOfTriangles({a, b});
  ASSERT_EQ(u.size(), 1u);
  ASSERT_EQ(u[0].size(), 1u);  // no holes
  std::vector<Vec2> got;
  for (const Vec2& v : u[0][0]) got.push_back(ToLattice(v, step));
  const std::vector<Vec2> expected = {Vec2(0, 0), Vec2(4, 0), Vec2(4, 4),
                                      Vec2(2, 2), Vec2(0, 4)};
  EXPECT_EQ(got.size(), expected.size());
  for (const Vec2& e : expected) {
    EXPECT_NE(std::find(got.begin(), got.end(), e), got.end())
        << e.transpose();
  }
}

TEST(PlanarUnion, TrianglesBoostLosesGiveTheirUnion) {
  // 2^20 ulp wide: Boost's union returns an empty set without an error.
  const int step = 1 << 20;
  const Triangle a = {Lattice(0, 0, step), Lattice(4, 0, step),
                      Lattice(0, 4, step)};
  const Triangle b = {Lattice(0, 0, step), Lattice(4, 0, step),
                      Lattice(4, 4, step)};
  BgMulti boost_out;
  bg::union_(ToBg(a), ToBg(b), boost_out);
  ASSERT_TRUE(boost_out.empty());
  const std::vector<PlanePolygon> u = UnionOfTriangles({a, b});
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(Holders(u, Vec2(2.0, 1.0), step), 1);  // in both
  EXPECT_EQ(Holders(u, Vec2(3.5, 3.0), step), 1);  // in b only
  EXPECT_EQ(Holders(u, Vec2(2.0, 3.0), step), 0);  // the notch
}

TEST(PlanarUnion, RandomTinyTrianglesGiveDisjointPolygonsCoveringThem) {
  // Lattice triangles 1024 ulp apart (rounding the exact union's crossing
  // points moves them by 1/2048 of the spacing at most).
  const int step = 1024;
  std::mt19937 rng(21);
  std::uniform_int_distribution<int> coord(0, 4), count(2, 4);
  int boost_throws = 0, refused = 0;
  for (int iter = 0; iter < 60; ++iter) {
    SCOPED_TRACE(iter);
    std::vector<Triangle> lattice, input;
    const int n = count(rng);
    while (static_cast<int>(lattice.size()) < n) {
      Triangle t;
      for (Vec2& v : t) v = Vec2(coord(rng), coord(rng));
      if (Cross(t[0], t[1], t[2]) == 0) continue;
      lattice.push_back(t);
      input.push_back({Lattice(t[0].x(), t[0].y(), step),
                       Lattice(t[1].x(), t[1].y(), step),
                       Lattice(t[2].x(), t[2].y(), step)});
    }
    boost_throws += BoostThrows(input[0], input[1]);
    std::vector<PlanePolygon> u;
    try {
      u = UnionOfTriangles(input);
    } catch (const Error& e) {
      // The other allowed outcome: a clear error that gives the input.
      EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
      EXPECT_NE(std::string(e.what()).find("triangles (("), std::string::npos);
      ++refused;
      continue;
    }
    for (int i = 0; i < 64; ++i) {
      for (int j = 0; j < 64; ++j) {
        const Vec2 p((i + 0.3125) / 16.0, (j + 0.3125) / 16.0);
        if (EdgeClearance(lattice, p) < 0.01) continue;
        const bool in = std::any_of(
            lattice.begin(), lattice.end(),
            [&](const Triangle& t) { return InTriangle(t, p); });
        ASSERT_EQ(Holders(u, p, step), in ? 1 : 0) << p.transpose();
      }
    }
  }
  EXPECT_GT(boost_throws, 20);  // the draw exercises the failure
  // Some unions are answered (verified above); the others are refused,
  // never wrong. Boost's is_valid rejects many rounded exact unions whose
  // polygons touch at a point, so refusals are common at this scale.
  EXPECT_LT(refused, 55) << refused << " refused";
  RecordProperty("refused", refused);
  RecordProperty("boost_throws", boost_throws);
}

}  // namespace
}  // namespace semap

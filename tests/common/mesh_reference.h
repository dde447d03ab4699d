// SPDX-License-Identifier: Apache-2.0
// Plain brute-force references for the 3D tests on meshes: closest point on
// a triangle, segment-segment and triangle-triangle distances (Ericson,
// Real-Time Collision Detection), a mesh's triangles in world coordinates
// and the surface-to-surface distance over every triangle pair. Written
// independently of core/spatial, which uses FCL and CGAL instead.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/pose.h"
#include "core/geometry/mesh.h"

namespace semap::test {

inline Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                              const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double den = 1.0 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

inline double SegmentSegmentDistance(const Vec3& p1, const Vec3& q1,
                                     const Vec3& p2, const Vec3& q2) {
  // Ericson, Real-Time Collision Detection 5.1.9.
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) return r.norm();
  if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

// Segment pq meets triangle abc (Moller-Trumbore, closed).
inline bool SegmentHitsTriangle(const Vec3& p, const Vec3& q, const Vec3& a,
                                const Vec3& b, const Vec3& c) {
  const Vec3 d = q - p, e1 = b - a, e2 = c - a;
  const Vec3 h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return false;
  const Vec3 s = p - a;
  const double u = s.dot(h) / det;
  const Vec3 qv = s.cross(e1);
  const double v = d.dot(qv) / det;
  const double t = e2.dot(qv) / det;
  return u >= 0 && v >= 0 && u + v <= 1 && t >= 0 && t <= 1;
}

// Distance between two triangles (0 when they meet).
inline double TriangleTriangleDistance(const std::array<Vec3, 3>& t,
                                       const std::array<Vec3, 3>& u) {
  for (int i = 0; i < 3; ++i) {
    if (SegmentHitsTriangle(t[i], t[(i + 1) % 3], u[0], u[1], u[2]) ||
        SegmentHitsTriangle(u[i], u[(i + 1) % 3], t[0], t[1], t[2])) {
      return 0.0;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    best = std::min(best,
                    (t[i] - ClosestOnTriangle(t[i], u[0], u[1], u[2])).norm());
    best = std::min(best,
                    (u[i] - ClosestOnTriangle(u[i], t[0], t[1], t[2])).norm());
    for (int j = 0; j < 3; ++j) {
      best = std::min(best, SegmentSegmentDistance(t[i], t[(i + 1) % 3], u[j],
                                                   u[(j + 1) % 3]));
    }
  }
  return best;
}

inline std::vector<std::array<Vec3, 3>> WorldTriangles(const TriangleMesh& m,
                                                       const Transform& X) {
  std::vector<std::array<Vec3, 3>> out;
  for (const auto& t : m.triangles) {
    out.push_back(
        {X * m.vertices[t[0]], X * m.vertices[t[1]], X * m.vertices[t[2]]});
  }
  return out;
}

// Surface-to-surface distance by brute force over triangle pairs.
inline double BruteSurfaceDistance(const std::vector<std::array<Vec3, 3>>& a,
                                   const std::vector<std::array<Vec3, 3>>& b) {
  // Skips pairs whose boxes are already farther apart than the best pair.
  auto box = [](const std::array<Vec3, 3>& t) {
    Aabb3 bb;
    for (const Vec3& v : t) bb.Extend(v);
    return bb;
  };
  std::vector<Aabb3> bb;
  for (const auto& u : b) bb.push_back(box(u));
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : a) {
    const Aabb3 ta = box(t);
    for (size_t j = 0; j < b.size(); ++j) {
      const Vec3 gap =
          (bb[j].min - ta.max).cwiseMax(ta.min - bb[j].max).cwiseMax(0.0);
      if (gap.norm() >= best) continue;
      best = std::min(best, TriangleTriangleDistance(t, b[j]));
    }
  }
  return best;
}

}  // namespace semap::test

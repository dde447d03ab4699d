// SPDX-License-Identifier: Apache-2.0
// TriangleMesh helpers and the tessellation of the primitive shapes (box,
// cylinder, UV sphere, mesh with scale, extruded polygon) into meshes in the
// link frame. Polygon caps are triangulated by ear clipping, so concave
// footprints (L-shaped rooms) work; no CGAL here.
#include "core/geometry/mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "core/common/error.h"
#include "core/geometry/mesh_io.h"

namespace semap {
namespace {

std::string FormatDouble(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string FormatVec(const Vec3& v) {
  return "[" + FormatDouble(v.x()) + ", " + FormatDouble(v.y()) + ", " +
         FormatDouble(v.z()) + "]";
}

void RequirePositive(double v, const char* shape, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw Error(ErrorCode::kBadValue, "",
                std::string(shape) + " " + field +
                    " must be positive and finite, got " + FormatDouble(v));
  }
}

// Applies the shape origin to every vertex in place.
void ApplyOrigin(const Transform& X, TriangleMesh* mesh) {
  for (Vec3& v : mesh->vertices) v = X * v;
}

TriangleMesh TessellateBox(const Vec3& size) {
  RequirePositive(size.x(), "box", "size.x");
  RequirePositive(size.y(), "box", "size.y");
  RequirePositive(size.z(), "box", "size.z");
  const Vec3 h = 0.5 * size;
  TriangleMesh m;
  m.vertices.reserve(8);
  // Vertex index bit i set = +h along axis i.
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  }
  // Two counter-clockwise (seen from outside) triangles per face.
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                 {4, 5, 7}, {4, 7, 6},   // +z
                 {0, 1, 5}, {0, 5, 4},   // -y
                 {2, 6, 7}, {2, 7, 3},   // +y
                 {0, 4, 6}, {0, 6, 2},   // -x
                 {1, 3, 7}, {1, 7, 5}};  // +x
  return m;
}

TriangleMesh TessellateCylinder(double radius, double length) {
  RequirePositive(radius, "cylinder", "radius");
  RequirePositive(length, "cylinder", "length");
  constexpr int n = kRoundSegments;
  const double hz = 0.5 * length;
  TriangleMesh m;
  m.vertices.reserve(2 * n + 2);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -hz);
  }
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), hz);
  }
  const uint32_t bottom = 2 * n;
  const uint32_t top = 2 * n + 1;
  m.vertices.emplace_back(0.0, 0.0, -hz);
  m.vertices.emplace_back(0.0, 0.0, hz);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
    m.triangles.push_back({bottom, j, i});
    m.triangles.push_back({top, n + i, n + j});
  }
  return m;
}

TriangleMesh TessellateSphere(double radius) {
  RequirePositive(radius, "sphere", "radius");
  constexpr int n = kRoundSegments;      // longitude segments
  constexpr int s = kRoundSegments / 2;  // latitude stacks
  TriangleMesh m;
  m.vertices.reserve(2 + n * (s - 1));
  m.vertices.emplace_back(0.0, 0.0, radius);   // north pole
  m.vertices.emplace_back(0.0, 0.0, -radius);  // south pole
  for (int k = 1; k < s; ++k) {
    const double polar = std::numbers::pi * k / s;
    const double z = radius * std::cos(polar);
    const double r = radius * std::sin(polar);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  auto ring = [](int k, int i) -> uint32_t {
    return static_cast<uint32_t>(2 + (k - 1) * n + (i % n));
  };
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
    m.triangles.push_back({1, ring(s - 1, i + 1), ring(s - 1, i)});
  }
  for (int k = 1; k < s - 1; ++k) {
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({ring(k, i), ring(k + 1, i), ring(k + 1, i + 1)});
      m.triangles.push_back({ring(k, i), ring(k + 1, i + 1), ring(k, i + 1)});
    }
  }
  return m;
}

// Checks the mesh itself: vertices finite, indices in range, not empty.
void ValidateMesh(const TriangleMesh& m, const std::string& what) {
  if (m.vertices.empty()) {
    throw Error(ErrorCode::kBadMesh, what, "mesh has no vertices");
  }
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    if (!m.vertices[i].allFinite()) {
      throw Error(ErrorCode::kBadMesh, what,
                  "vertex " + std::to_string(i) +
                      " is not finite: " + FormatVec(m.vertices[i]));
    }
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    for (uint32_t idx : m.triangles[t]) {
      if (idx >= m.vertices.size()) {
        throw Error(ErrorCode::kBadMesh, what,
                    "triangle " + std::to_string(t) + " uses vertex " +
                        std::to_string(idx) + " but the mesh has only " +
                        std::to_string(m.vertices.size()) + " vertices");
      }
    }
  }
}

TriangleMesh TessellateMesh(const Shape& shape) {
  const std::string where =
      shape.resolved_file.empty() ? shape.file : shape.resolved_file;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(shape.scale[i]) || shape.scale[i] == 0.0) {
      throw Error(ErrorCode::kBadValue, where,
                  "mesh scale must be finite and non-zero, got " +
                      FormatVec(shape.scale));
    }
  }
  TriangleMesh m;
  if (!shape.mesh.empty()) {
    m = shape.mesh;
  } else if (!where.empty()) {
    m = ReadMeshFile(where);
  } else {
    throw Error(ErrorCode::kBadMesh, "",
                "mesh shape has neither an inline mesh nor a file");
  }
  ValidateMesh(m, where.empty() ? std::string("inline mesh") : where);
  for (Vec3& v : m.vertices) v = v.cwiseProduct(shape.scale);
  // A mirroring scale turns triangles inside out; flip them back.
  if (shape.scale.prod() < 0.0) {
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  }
  return m;
}

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// True when p is inside or on the triangle abc (counter-clockwise).
bool InTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return Cross(a, b, p) >= 0.0 && Cross(b, c, p) >= 0.0 &&
         Cross(c, a, p) >= 0.0;
}

// Ear clipping of a simple polygon given counter-clockwise; returns index
// triples into `pts`, counter-clockwise. Collinear corners are dropped without
// a triangle. If the polygon is not simple, a corner is clipped anyway so
// that the loop always ends (the caps are then approximate).
std::vector<std::array<uint32_t, 3>> TriangulatePolygon(
    const std::vector<Vec2>& pts) {
  std::vector<std::array<uint32_t, 3>> out;
  std::vector<uint32_t> ring(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) ring[i] = static_cast<uint32_t>(i);
  size_t guard = 0;
  size_t i = 0;
  while (ring.size() >= 3) {
    const size_t n = ring.size();
    const uint32_t a = ring[(i + n - 1) % n];
    const uint32_t b = ring[i % n];
    const uint32_t c = ring[(i + 1) % n];
    const double turn = Cross(pts[a], pts[b], pts[c]);
    bool ear = false;
    if (turn == 0.0) {
      ring.erase(ring.begin() + static_cast<long>(i % n));
      guard = 0;
      continue;
    }
    if (turn > 0.0) {
      ear = true;
      for (uint32_t k : ring) {
        if (k == a || k == b || k == c) continue;
        if (pts[k] == pts[a] || pts[k] == pts[b] || pts[k] == pts[c]) continue;
        if (InTriangle(pts[k], pts[a], pts[b], pts[c])) {
          ear = false;
          break;
        }
      }
    }
    // After a whole round without an ear the polygon is not simple: clip
    // convex corners anyway, and drop corners once none is convex.
    if (ear || (guard > n && turn > 0.0)) {
      out.push_back({a, b, c});
      ring.erase(ring.begin() + static_cast<long>(i % n));
      guard = 0;
      continue;
    }
    if (guard > 2 * n) {
      ring.erase(ring.begin() + static_cast<long>(i % n));
      guard = 0;
      continue;
    }
    ++guard;
    i = (i + 1) % n;
  }
  return out;
}

TriangleMesh TessellatePolygon(const Shape& shape) {
  RequirePositive(shape.height, "polygon", "height");
  std::vector<Vec2> pts;
  for (size_t i = 0; i < shape.polygon.size(); ++i) {
    const Vec2& p = shape.polygon[i];
    if (!p.allFinite()) {
      throw Error(ErrorCode::kBadValue, "",
                  "polygon point " + std::to_string(i) + " is not finite: [" +
                      FormatDouble(p.x()) + ", " + FormatDouble(p.y()) + "]");
    }
    if (pts.empty() || pts.back() != p) pts.push_back(p);
  }
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  double area2 = 0.0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[(i + 1) % pts.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  if (pts.size() < 3 || area2 == 0.0) {
    throw Error(ErrorCode::kBadMesh, "",
                "polygon needs at least 3 distinct points enclosing an area, "
                "got " +
                    std::to_string(pts.size()) + " distinct points");
  }
  if (area2 < 0.0) std::reverse(pts.begin(), pts.end());
  // Collinear corners add nothing; dropping them here keeps caps and walls
  // consistent (no T-junctions), so the mesh stays closed.
  for (bool changed = true; changed && pts.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < pts.size() && pts.size() > 3; ++i) {
      const size_t n = pts.size();
      if (Cross(pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]) == 0.0) {
        pts.erase(pts.begin() + static_cast<long>(i));
        changed = true;
        --i;
      }
    }
  }
  const uint32_t n = static_cast<uint32_t>(pts.size());
  TriangleMesh m;
  m.vertices.reserve(2 * n);
  for (const Vec2& p : pts) m.vertices.emplace_back(p.x(), p.y(), 0.0);
  for (const Vec2& p : pts) m.vertices.emplace_back(p.x(), p.y(), shape.height);
  for (const auto& t : TriangulatePolygon(pts)) {
    m.triangles.push_back({t[0], t[2], t[1]});              // floor faces -z
    m.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // top faces +z
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

}  // namespace

void TriangleMesh::Append(const TriangleMesh& other,
                          const Transform& X_this_other) {
  const size_t offset = vertices.size();
  if (offset + other.vertices.size() > std::numeric_limits<uint32_t>::max()) {
    throw Error(ErrorCode::kTooLarge, "",
                "appending " + std::to_string(other.vertices.size()) +
                    " vertices to " + std::to_string(offset) +
                    " exceeds 2^32 - 1 vertices");
  }
  vertices.reserve(offset + other.vertices.size());
  for (const Vec3& v : other.vertices) vertices.push_back(X_this_other * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  const auto o = static_cast<uint32_t>(offset);
  for (const auto& t : other.triangles) {
    triangles.push_back({t[0] + o, t[1] + o, t[2] + o});
  }
}

TriangleMesh TriangleMesh::Transformed(const Transform& X) const {
  TriangleMesh out;
  out.vertices.reserve(vertices.size());
  for (const Vec3& v : vertices) out.vertices.push_back(X * v);
  out.triangles = triangles;
  return out;
}

Aabb3 ComputeAabb(const std::vector<Vec3>& points) {
  Aabb3 box;
  for (const Vec3& p : points) box.Extend(p);
  return box;
}

TriangleMesh Tessellate(const Shape& shape) {
  if (!shape.origin.matrix().allFinite()) {
    throw Error(ErrorCode::kNotANumber, "", "shape origin is not finite");
  }
  if (!IsValidTransform(shape.origin)) {
    throw Error(ErrorCode::kBadValue, "",
                "shape origin is not a rigid transform");
  }
  TriangleMesh m;
  switch (shape.kind) {
    case ShapeKind::kBox:
      m = TessellateBox(shape.size);
      break;
    case ShapeKind::kCylinder:
      m = TessellateCylinder(shape.radius, shape.length);
      break;
    case ShapeKind::kSphere:
      m = TessellateSphere(shape.radius);
      break;
    case ShapeKind::kMesh:
      m = TessellateMesh(shape);
      break;
    case ShapeKind::kPolygon:
      m = TessellatePolygon(shape);
      break;
  }
  ApplyOrigin(shape.origin, &m);
  for (const Vec3& v : m.vertices) {
    if (!WithinCoordinateLimit(v)) {
      throw Error(ErrorCode::kTooLarge, "",
                  "the shape reaches " + FormatVec(v) +
                      ", beyond the coordinate limit of +-1e9 m");
    }
  }
  return m;
}

}  // namespace semap

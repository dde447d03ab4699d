// SPDX-License-Identifier: Apache-2.0
// TriangleMesh, the body geometry every shape becomes: vertices plus index
// triangles, in the frame of whoever owns it. Also the primitive shapes of
// URDF and the scene file (box, cylinder, sphere, extruded polygon) and their
// tessellation into meshes.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/common/pose.h"

namespace semap {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;

  size_t num_vertices() const { return vertices.size(); }
  size_t num_triangles() const { return triangles.size(); }
  bool empty() const { return vertices.empty(); }

  /** Appends `other` with every vertex mapped through X_this_other. */
  void Append(const TriangleMesh& other, const Transform& X_this_other);
  /** A copy with every vertex mapped through X. */
  TriangleMesh Transformed(const Transform& X) const;
};

/** Axis-aligned box in 3D; empty when min > max. */
struct Aabb3 {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  bool is_empty() const { return (min.array() > max.array()).any(); }
  void Extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb3& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  Vec3 center() const { return 0.5 * (min + max); }
  Vec3 size() const { return max - min; }
};

/** Tight box of the vertices. */
Aabb3 ComputeAabb(const std::vector<Vec3>& points);

/** Primitive kinds that the scene file and URDF name. */
enum class ShapeKind { kBox, kCylinder, kSphere, kMesh, kPolygon };

/**
 * A shape as written in a scene file or URDF, in the frame of its link:
 * `origin` places it; box `size` (x,y,z); cylinder `radius`,`length` (along
 * z, centred); sphere `radius`; mesh `file` with `scale` or inline `mesh`;
 * polygon `polygon` (xy points, counter-clockwise or not) extruded from z=0
 * to z=`height`.
 */
struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Transform origin = Transform::Identity();
  Vec3 size = Vec3::Zero();
  double radius = 0.0;
  double length = 0.0;
  std::string file;  // as written (resolved path kept in `resolved_file`)
  std::string resolved_file;
  Vec3 scale = Vec3::Ones();
  TriangleMesh mesh;  // inline mesh, or the file's contents once loaded
  std::vector<Vec2> polygon;
  double height = 0.0;
};

/** Segments used to tessellate cylinders and spheres (per full turn). */
inline constexpr int kRoundSegments = 32;

/**
 * The shape as a mesh in its link's frame (origin applied).
 * @throws Error kBadValue for non-positive or non-finite sizes, kBadMesh for
 * an empty mesh or a polygon with fewer than 3 distinct points.
 */
TriangleMesh Tessellate(const Shape& shape);

}  // namespace semap

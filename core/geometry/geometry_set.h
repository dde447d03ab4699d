// SPDX-License-Identifier: Apache-2.0
// The geometry kinds of one body (a link or a whole object): the abstraction
// levels of DESIGN section 2. A GeometrySet is computed once from a mesh in
// the body's own frame (shared by every instance of a model) and mapped into
// world coordinates for each pose; the world AABBs are recomputed from the
// mapped hull vertices, so they stay tight.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/pose.h"
#include "core/geometry/mesh.h"

namespace semap {

enum class GeometryKind {
  kPosition2d,
  kPosition3d,
  kAabb2d,
  kAabb3d,
  kObb2d,
  kObb3d,
  kHull2d,
  kHull3d,
  kBody,
};

/** `position2d`, `aabb3d`, ... as the scene file and CLI write them. */
const char* ToString(GeometryKind kind);
std::optional<GeometryKind> ParseGeometryKind(const std::string& name);
bool Is2d(GeometryKind kind);

/** Axis-aligned rectangle on the xy plane. */
struct Aabb2 {
  Vec2 min = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 max = Vec2::Constant(-std::numeric_limits<double>::infinity());
  bool is_empty() const { return (min.array() > max.array()).any(); }
};

/**
 * Oriented box: centre, rotation (columns are the box axes in the parent
 * frame) and half extents along those axes.
 */
struct Obb3 {
  Vec3 center = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 half_extents = Vec3::Zero();

  /** The 8 corners, index bit i set = +half along axis i. */
  std::array<Vec3, 8> Corners() const;
  Obb3 Transformed(const Transform& X) const;
};

/** Oriented rectangle on the xy plane (axes columns are unit and orthogonal). */
struct Obb2 {
  Vec2 center = Vec2::Zero();
  Eigen::Matrix2d axes = Eigen::Matrix2d::Identity();
  Vec2 half_extents = Vec2::Zero();

  /** Counter-clockwise corners. */
  std::array<Vec2, 4> Corners() const;
};

/** Convex polyhedron as a closed triangle mesh with outward-facing triangles. */
struct ConvexHull3 {
  TriangleMesh mesh;
};

/** Convex polygon, counter-clockwise, no repeated closing point. */
struct ConvexHull2 {
  std::vector<Vec2> points;
};

/** Which side of an oriented box a directional box extends from. */
enum class Direction { kFront, kBehind, kLeft, kRight, kAbove, kBelow };
const char* ToString(Direction d);

/**
 * Projection box (paper 3.5, Fig. 8): the oriented box's face swept outward
 * along the direction by `scale` times the box's extent on that axis. Half-
 * space box: the whole half-space beyond that face, truncated to `scale` times
 * the box's largest extent in every direction it is unbounded in.
 */
Obb3 ProjectionBox(const Obb3& box, Direction d, double scale);
Obb3 HalfSpaceBox(const Obb3& box, Direction d, double scale);

/**
 * All kinds of one body in one frame. `position` is the frame origin; the
 * others follow from `body`.
 */
struct GeometrySet {
  Vec3 position = Vec3::Zero();
  Aabb3 aabb3;
  Aabb2 aabb2;
  Obb3 obb3;
  Obb2 obb2;
  ConvexHull3 hull3;
  ConvexHull2 hull2;
  /** Shared: a body is immutable and used by every instance of its model. */
  std::shared_ptr<const TriangleMesh> body;
  /** Body vertices are mapped through this to get the body in this frame. */
  Transform X_body = Transform::Identity();
};

/**
 * Computes every kind from a body mesh given in the body frame.
 * hull3d: CGAL's quickhull (convex_hull_3). hull2d: Andrew's monotone chain on
 * the xy projection of the hull vertices. obb3d: CGAL's optimal oriented
 * bounding box. obb2d: the minimum-area rectangle of hull2d (rotating
 * calipers). Degenerate (flat or linear) meshes give flat hulls and boxes
 * with zero extent on the missing axes.
 * @throws Error kBadMesh when the mesh has no vertices or a non-finite one.
 */
GeometrySet ComputeGeometrySet(std::shared_ptr<const TriangleMesh> body);

/**
 * The same set seen from another frame: X_WB maps body-frame points to world.
 * Hulls and oriented boxes are mapped; the AABBs are recomputed from the
 * mapped hull vertices (tight, never the box of a rotated box); hull2d and
 * obb2d are recomputed from the mapped hull3d.
 */
GeometrySet TransformGeometrySet(const GeometrySet& set, const Transform& X_WB);

/** Union of several sets already in one frame (e.g. the links of an object). */
GeometrySet MergeGeometrySets(const std::vector<const GeometrySet*>& sets,
                              const Vec3& position);

}  // namespace semap

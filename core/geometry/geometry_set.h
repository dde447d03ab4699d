// SPDX-License-Identifier: Apache-2.0
// The geometry kinds of one body (a link or a whole object): the abstraction
// levels of DESIGN section 2. A GeometrySet is computed once from a mesh in
// the body's own frame (shared by every instance of a model) and mapped into
// world coordinates for each pose; the world AABBs are recomputed from the
// mapped hull vertices, so they stay tight.
#pragma once

#include <array>
#include <functional>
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
  /** Exact xy footprint of the body (union of its projected triangles). */
  kFootprint2d,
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

/**
 * obb3d, searched on first use. CGAL's optimal box search costs about a
 * millisecond per hull and most specs never read obb3d, so a set computed
 * here keeps the hull vertices to search, and every mapping of it
 * (TransformGeometrySet) and every copy shares that one search and maps its
 * result: the box is the one an eager search would have given, mapped.
 * Safe to read from several threads (the search runs once).
 */
class LazyObb3 {
 public:
  /** The zero box at the origin. */
  LazyObb3() = default;
  /** A known box. */
  LazyObb3(const Obb3& box) : box_(box) {}  // NOLINT: a box is its value
  /** A box to search (ComputeGeometrySet's search) on these hull vertices. */
  static LazyObb3 Search(std::vector<Vec3> hull_vertices);
  /** A box that `compute` gives on the first read (called once, then
   * released); it must not throw. */
  static LazyObb3 Deferred(std::function<Obb3()> compute);

  /** The box (searched now when it is the first read). */
  Obb3 get() const;
  /** The same box seen through X: known boxes are mapped now, a pending
   * search stays pending (its result is mapped when read). */
  LazyObb3 Transformed(const Transform& X) const;
  /** Whether the box is known without a search. */
  bool known() const;

 private:
  struct Pending;
  std::shared_ptr<Pending> pending_;
  // The box; while a search is pending, its axes and center hold the map
  // (rotation, translation) applied to the search's result.
  Obb3 box_;
};

/**
 * Oriented rectangle on the xy plane: axes columns are unit and orthogonal
 * (right-handed when computed here), half extents along them.
 */
struct Obb2 {
  Vec2 center = Vec2::Zero();
  Eigen::Matrix2d axes = Eigen::Matrix2d::Identity();
  Vec2 half_extents = Vec2::Zero();

  /** Counter-clockwise corners. */
  std::array<Vec2, 4> Corners() const;
};

/**
 * Convex polyhedron as a closed triangle mesh with outward-facing triangles;
 * its vertices are the extreme points of the input (a subset of it). For
 * degenerate input: a flat set gives the planar hull polygon fanned twice,
 * once per side (still closed); a collinear set gives its two end points and
 * a single point itself, both without triangles.
 */
struct ConvexHull3 {
  TriangleMesh mesh;
};

/**
 * hull3d, computed on first read for a union of parts (MergeGeometrySets)
 * and for a mesh of few vertices (ComputeGeometrySet): quickhull over an
 * articulated object's links costs about half a millisecond per
 * configuration, and most of a small model's load, while its boxes and
 * footprint hull follow from a superset of the hull's vertices (`support`).
 * The mappings of a set share its one computation and map the result once
 * per copy, on first read. Safe to read from several threads.
 */
class LazyHull3 {
 public:
  LazyHull3();
  /** A known hull. */
  LazyHull3(ConvexHull3 hull);  // NOLINT: a hull is its value
  /** The hull of these points, computed on first read (a copy is pending
   * again and maps the shared result when read). */
  static LazyHull3 Of(std::vector<Vec3> points);
  static LazyHull3 Of(std::shared_ptr<const std::vector<Vec3>> points);
  LazyHull3(const LazyHull3& other);
  LazyHull3& operator=(const LazyHull3& other);
  LazyHull3(LazyHull3&& other) noexcept;
  LazyHull3& operator=(LazyHull3&& other) noexcept;
  ~LazyHull3();

  /** The hull (computed now when it is the first read). */
  const ConvexHull3& get() const;
  /** Points whose convex hull this is: the hull's vertices when known, else
   * a superset of them (the parts' hull vertices), in this frame. A mapped
   * pending hull maps them on first read (once, shared by nothing else). */
  const std::vector<Vec3>& support() const;
  /** How many support() has, without mapping them. */
  size_t support_size() const;
  /** The same hull seen through X. */
  LazyHull3 Transformed(const Transform& X) const;
  /** Whether the hull is known without a computation. */
  bool known() const { return source_ == nullptr; }
  /** For a pending hull: the oriented box that ComputeGeometrySet gives
   * these points (found with the hull, searched when read), seen as this
   * hull is. A known hull has none (the zero box). */
  LazyObb3 SourceBox() const;

 private:
  struct Source;
  struct Materialized;
  // Known: hull_ holds the hull. Pending: source_ computes it in its frame
  // and holds its points, map_ takes both here (mapped_: map_ is not the
  // identity), and materialized_ holds the mapped hull and points once read.
  ConvexHull3 hull_;
  std::shared_ptr<Source> source_;
  Transform map_ = Transform::Identity();
  bool mapped_ = false;
  std::unique_ptr<Materialized> materialized_;
};

/** Convex polygon, counter-clockwise, no repeated closing point. */
struct ConvexHull2 {
  std::vector<Vec2> points;
};

/**
 * Relative tolerance of containment: every body vertex p lies inside the
 * hulls and boxes computed here up to kContainmentTolerance * (1 + s), where
 * s is the larger of the body AABB's largest extent and its largest absolute
 * coordinate (the face planes of sliver hull triangles far from the origin
 * carry rounding of that order). Characterized by the randomized tests in
 * tests/core/geometry_set_test.cpp (SEMAP_GEOMETRY_SEEDS for the long run).
 */
inline constexpr double kContainmentTolerance = 1e-9;

/**
 * Which side of an oriented box a directional box extends from, in the box's
 * own axes read as an object frame after ROS REP-103 (axes column 0 = x =
 * front, column 1 = y = left, column 2 = z = up): kFront = +x, kBehind = -x,
 * kLeft = +y, kRight = -y, kAbove = +z, kBelow = -z. Written `front`,
 * `behind`, `left`, `right`, `above`, `below`.
 */
enum class Direction { kFront, kBehind, kLeft, kRight, kAbove, kBelow };
const char* ToString(Direction d);

/**
 * The axis-aligned box as an oriented one (identity axes): the box to pass to
 * ProjectionBox/HalfSpaceBox for the extrinsic (world-axes) directions, or
 * with a body-frame AABB mapped by the pose for the intrinsic ones. An empty
 * box gives a zero box at the origin.
 */
Obb3 MakeObb3(const Aabb3& box);

/**
 * Projection box (paper 3.5, Fig. 8). With a = the direction's axis of `box`,
 * s = its sign and h = box.half_extents[a]: the box's face at s*h swept
 * outward by `scale` * 2h (scale times the box's extent on that axis). The
 * result has the same axes, the same half extents on the other two axes,
 * half extent scale*h on a, and centre box.center + s*(h + scale*h)*axis_a;
 * it touches the box along that face. Scale 0 gives the face itself.
 * @throws Error kBadValue when scale is negative or not finite.
 */
Obb3 ProjectionBox(const Obb3& box, Direction d, double scale);

/**
 * Half-space box (paper 3.5): the half-space beyond the same face, truncated
 * at distance L = `scale` * (largest full extent of the box, 2 * max half
 * extent) in every direction it is unbounded in. With a, s, h as above: depth
 * L along s*axis_a from the face (half extent L/2, centre
 * box.center + s*(h + L/2)*axis_a), and on each other axis i the box's
 * own width plus L on both sides (half extent half_extents[i] + L).
 * @throws Error kBadValue when scale is negative or not finite.
 */
Obb3 HalfSpaceBox(const Obb3& box, Direction d, double scale);

/**
 * All kinds of one body in one frame. `position` is the frame origin; the
 * others follow from `body`.
 */
struct GeometrySet {
  Vec3 position = Vec3::Zero();
  Aabb3 aabb3;
  Aabb2 aabb2;
  LazyObb3 obb3;
  Obb2 obb2;
  LazyHull3 hull3;
  ConvexHull2 hull2;
  /** Shared: a body is immutable and used by every instance of its model. */
  std::shared_ptr<const TriangleMesh> body;
  /**
   * The body-frame AABB, mapped with the body: the box whose axes are the
   * object's own (REP-103) axes. Directional tests grow their projection and
   * half-space boxes from it (the intrinsic frame).
   */
  Obb3 frame_box;
  /** Body vertices are mapped through this to get the body in this frame. */
  Transform X_body = Transform::Identity();
};

/** Convex hull of points in the plane, counter-clockwise (monotone chain). */
ConvexHull2 ComputeConvexHull2(const std::vector<Vec2>& points);

/**
 * Computes every kind from a body mesh given in the body frame.
 * hull3d: CGAL's quickhull (convex_hull_3), on first read for a mesh of at
 * most 1024 vertices (LazyHull3, whose support is then the mesh's vertices).
 * hull2d: Andrew's monotone chain on the xy projection of the hull's support.
 * obb3d: CGAL's optimal oriented bounding box, searched on first read
 * (LazyObb3; its search runs on at most 256 evenly picked hull vertices
 * with a fixed seed; the box is then fitted to all of them, and the AABB is
 * taken instead when it is not larger, so volume(obb3) <= volume(aabb3)).
 * obb2d: the minimum-area rectangle of hull2d (rotating calipers). Degenerate
 * (flat or linear) meshes give flat hulls and boxes with zero extent on the
 * missing axes. The result is repeatable: hull vertices are sorted
 * lexicographically and triangles sorted.
 * @throws Error kBadMesh when the mesh has no vertices, a non-finite one or a
 * triangle index out of range.
 */
GeometrySet ComputeGeometrySet(std::shared_ptr<const TriangleMesh> body);

/**
 * The same set seen from another frame: X_WB maps body-frame points to world.
 * Hulls and oriented boxes are mapped; the AABBs are recomputed from the
 * mapped hull vertices (tight, never the box of a rotated box); hull2d and
 * obb2d are recomputed from the mapped hull3d.
 */
GeometrySet TransformGeometrySet(const GeometrySet& set, const Transform& X_WB);

/**
 * Union of several sets already in one frame (e.g. the links of an object):
 * hull3d of the union of their hull3d vertices and every other kind from
 * that, except obb3d: the smallest of the boxes around that hull along each
 * set's obb3d axes and along the frame's axes (no search per configuration,
 * so an articulated object's box follows its links); body = the bodies concatenated, each mapped through its X_body (so
 * X_body is the identity; null when no set has a body); `position` as given.
 * Null entries are skipped.
 * @throws Error kBadMesh when no set has any hull vertex.
 */
GeometrySet MergeGeometrySets(const std::vector<const GeometrySet*>& sets,
                              const Vec3& position);

}  // namespace semap

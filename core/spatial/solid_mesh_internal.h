// SPDX-License-Identifier: Apache-2.0
// What solid.cpp (convex kinds, dispatch of the 3D tests) and solid_mesh.cpp
// (body meshes through FCL and CGAL, exact orientation) share: the convex
// view of a 3D operand, the three-valued side of a point, and the queries on
// a body mesh (the union of its connected components, closed or open). Private to core/spatial; no FCL or CGAL
// types appear here, so only solid_mesh.cpp pays for those includes.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "core/geometry/geometry_set.h"

namespace semap::internal {

/** Where a point lies relative to a closed set. */
enum class Side { kInside, kBoundary, kOutside };

/**
 * A convex 3D operand in world coordinates: a point, an axis-aligned box, an
 * oriented box or a convex hull (also the hull a body without a usable
 * triangle falls back to).
 * `dim` is the affine dimension (0 point, 1 segment, 2 flat, 3 solid).
 * Not copyable: `vertices()` may point into `corners_`.
 */
class ConvexView {
 public:
  enum class Type { kPoint, kAabb, kObb, kHull };

  static ConvexView Point(const Vec3& p);
  static ConvexView Box(const Aabb3& box);
  static ConvexView Box(const Obb3& box);
  /**
   * @pre hull has at least one vertex. `owner`, when given, is the set whose
   * hull3 this is; queries against closed bodies then reuse a BVH of the
   * hull cached per body mesh (in the body frame, mapped by X_body).
   */
  static ConvexView Hull(const TriangleMesh& hull,
                         const GeometrySet* owner = nullptr);
  /**
   * The hull of these points, read through its support function only (no
   * faces): for GJK, which needs no more. `dim()` is 3 and `hull()` may not
   * be called. @pre points is not empty and outlives the view.
   */
  static ConvexView Points(std::span<const Vec3> points);

  ConvexView(const ConvexView&) = delete;
  ConvexView& operator=(const ConvexView&) = delete;
  ConvexView(ConvexView&& other) noexcept { *this = std::move(other); }
  ConvexView& operator=(ConvexView&& other) noexcept;

  Type type() const { return type_; }
  int dim() const { return dim_; }
  const Vec3& point() const { return point_; }
  const Aabb3& aabb() const { return aabb_; }
  const Obb3& obb() const { return obb_; }
  /** @pre type() == kHull */
  const TriangleMesh& hull() const { return *hull_; }
  const GeometrySet* owner() const { return owner_; }
  /** Points whose convex hull is the set (box corners may repeat). */
  std::span<const Vec3> vertices() const;
  /** Boundary triangles in world coordinates (degenerate for dim < 2). */
  std::vector<std::array<Vec3, 3>> Triangles() const;

 private:
  ConvexView() = default;

  Type type_ = Type::kPoint;
  int dim_ = 0;
  Vec3 point_ = Vec3::Zero();
  Aabb3 aabb_;
  Obb3 obb_;
  const TriangleMesh* hull_ = nullptr;
  std::span<const Vec3> points_;  // Points(): no hull_
  const GeometrySet* owner_ = nullptr;
  std::array<Vec3, 8> corners_{};
};

/** Side of p with respect to the convex set (solid.cpp). */
Side SideOfConvex(const ConvexView& c, const Vec3& p);

/**
 * Sign of det[b - a, c - a, d - a], exact on doubles (CGAL's filtered
 * orientation predicate): +1 when d is on the side (b - a) x (c - a) points
 * to.
 */
int ExactOrientation(const Vec3& a, const Vec3& b, const Vec3& c,
                     const Vec3& d);

/** Closest points of two sets and their distance. */
struct Proximity {
  double distance = 0.0;
  Vec3 on_a = Vec3::Zero();
  Vec3 on_b = Vec3::Zero();
};

/**
 * Per-mesh data (welded vertices, connected components with CGAL's
 * side-of-mesh oracle for the closed ones, a CGAL AABB tree and an FCL BVH
 * over all triangles), built once per shared body mesh and kept in a
 * thread-safe cache in solid_mesh.cpp.
 */
struct MeshData;

/** A body in world coordinates: its cached mesh data and pose. */
struct BodyView {
  const GeometrySet* set = nullptr;
  std::shared_ptr<const MeshData> mesh;  // never null in a BodyView
  const Transform& X() const { return set->X_body; }
};

/**
 * The cached data of set.body; nullptr when no triangle keeps three distinct
 * vertices after welding identical ones (the body is then its hull).
 * Thread-safe; builds on first use.
 */
std::shared_ptr<const MeshData> FindBodyMesh(const GeometrySet& set);

/**
 * Side of p_W with respect to the solid the body bounds: the union of its
 * components, each the solid its closed surface bounds (ray parity) or, for
 * a component that is not a closed 2-manifold, the points around which it
 * winds more than half a turn (generalised winding number). A point on the
 * surface is inside when the components' winding numbers there add up to
 * more than 1/2 (the shared face of two stacked boxes), else on the
 * boundary.
 */
Side SideOfBody(const BodyView& b, const Vec3& p_W);

/** What InBodyBox knows of a convex set's place in a body. */
enum class InBody {
  kUnknown,   // nothing
  kClosed,    // inside the closed solid (it may touch the surface)
  kInterior,  // inside the solid and off its surface
};

/**
 * Whether the points (world coordinates), and so their convex hull, lie in
 * a box known to be inside the body's closed solid: kInterior when none of
 * them lies on the plane of a face of the mesh's bounding box either (then
 * the hull is in the open interior), kClosed when some does (a box resting
 * on a room's floor), kUnknown when no such box holds them all. The boxes
 * are built once per mesh on first use, only for meshes whose components
 * are all closed surfaces. Thread-safe.
 */
InBody InBodyBox(const BodyView& b, std::span<const Vec3> points_W);

/**
 * One vertex (world coordinates) per connected component of the body: a
 * body whose surface does not meet a set X is inside X exactly when these
 * are.
 */
std::vector<Vec3> ComponentSeeds(const BodyView& b);

/** Surface meets surface (FCL collide); *common gets a shared point. */
bool SurfacesIntersect(const BodyView& b, const ConvexView& c, Vec3* common);
bool SurfacesIntersect(const BodyView& a, const BodyView& b, Vec3* common);

/** Distance between the surfaces (FCL distance), world closest points. */
Proximity SurfaceDistance(const BodyView& b, const Vec3& p);
Proximity SurfaceDistance(const BodyView& b, const ConvexView& c);
Proximity SurfaceDistance(const BodyView& a, const BodyView& b);

/**
 * True when an edge of one surface passes strictly through the inside of a
 * triangle of the other (a transversal crossing; touching, sharing a face
 * or an edge lying on a triangle is not a crossing). Exact predicates. With
 * `exits`, a crossing of the body b's surface counts only where it leaves
 * the union of b's components: not where b's triangle lies strictly inside
 * another component of b.
 */
bool SurfacesCross(const BodyView& b, const ConvexView& c, bool exits);
bool SurfacesCross(const BodyView& a, const BodyView& b, bool exits);

}  // namespace semap::internal

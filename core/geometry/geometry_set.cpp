// SPDX-License-Identifier: Apache-2.0
// The geometry kinds of a body: CGAL's quickhull (convex_hull_3) for hull3d
// and CGAL's optimal oriented bounding box (box_search.cpp) for obb3d, with
// flat, linear and single-point inputs handled here before CGAL sees them;
// monotone chain and rotating calipers for the footprint kinds; projection
// and half-space boxes of an oriented box. With mesh_io.cpp (CGAL's
// readers) and box_search.cpp the only files of core/geometry that include
// CGAL.
#include "core/geometry/geometry_set.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <utility>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include "core/common/error.h"
#include "core/geometry/box_search.h"

namespace semap {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;

// Seed of CGAL's evolutionary OBB search, fixed so results are repeatable.
constexpr unsigned int kObbRandomSeed = 0x5e3a9;
// Most hull vertices CGAL's OBB search looks at (an even subsample).
constexpr size_t kObbSearchPoints = 256;
// Meshes of at most this many vertices keep them as hull3d's support and
// compute the hull on first read: mapping them per move costs less than a
// microsecond, the hull at load up to a millisecond (exact predicates on
// coplanar faces).
constexpr size_t kLazyHullMaxPoints = 1024;

Point3 ToCgal(const Vec3& v) {
  return Point3(v.x(), v.y(), v.z());
}

double Cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

Vec2 Perp(const Vec2& v) {
  return Vec2(-v.y(), v.x());
}

// Andrew's monotone chain; returns indices into `pts`, counter-clockwise,
// without collinear points. One index for coincident points, two for
// collinear ones.
std::vector<size_t> MonotoneChain(const std::vector<Vec2>& pts) {
  std::vector<size_t> order(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return pts[a].x() < pts[b].x() ||
           (pts[a].x() == pts[b].x() && pts[a].y() < pts[b].y());
  });
  order.erase(std::unique(order.begin(), order.end(),
                          [&](size_t a, size_t b) { return pts[a] == pts[b]; }),
              order.end());
  if (order.size() <= 2) return order;
  std::vector<size_t> hull(2 * order.size());
  size_t k = 0;
  for (size_t i : order) {  // lower chain
    while (k >= 2 && Cross2(pts[hull[k - 2]], pts[hull[k - 1]], pts[i]) <= 0) {
      --k;
    }
    hull[k++] = i;
  }
  const size_t lower = k + 1;
  for (size_t j = order.size() - 1; j-- > 0;) {  // upper chain
    const size_t i = order[j];
    while (k >= lower &&
           Cross2(pts[hull[k - 2]], pts[hull[k - 1]], pts[i]) <= 0) {
      --k;
    }
    hull[k++] = i;
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

std::vector<Vec2> ComputeHull2Points(const std::vector<Vec2>& pts) {
  std::vector<Vec2> out;
  for (size_t i : MonotoneChain(pts)) out.push_back(pts[i]);
  return out;
}

// Minimum-area enclosing rectangle of a convex polygon (counter-clockwise,
// as MonotoneChain gives it) by rotating calipers: one rectangle side lies
// on a hull edge.
Obb2 MinAreaRectangle(const std::vector<Vec2>& hull) {
  Obb2 box;
  const size_t n = hull.size();
  if (n == 0) return box;
  if (n == 1) {
    box.center = hull[0];
    return box;
  }
  if (n == 2) {
    const Vec2 d = hull[1] - hull[0];
    const Vec2 u = d.normalized();
    box.center = 0.5 * (hull[0] + hull[1]);
    box.axes.col(0) = u;
    box.axes.col(1) = Perp(u);
    box.half_extents = Vec2(0.5 * d.norm(), 0.0);
    return box;
  }
  auto next = [n](size_t i) { return (i + 1) % n; };
  double best_area = std::numeric_limits<double>::infinity();
  size_t j = 0, k = 0, l = 0;  // max along u, max along v, min along u
  for (size_t i = 0; i < n; ++i) {
    const Vec2 u = (hull[next(i)] - hull[i]).normalized();
    const Vec2 v = Perp(u);  // points into the polygon
    if (i == 0) {
      for (size_t m = 0; m < n; ++m) {
        if (hull[m].dot(u) > hull[j].dot(u)) j = m;
        if (hull[m].dot(v) > hull[k].dot(v)) k = m;
        if (hull[m].dot(u) < hull[l].dot(u)) l = m;
      }
    } else {
      for (size_t s = 0; s < n && hull[next(j)].dot(u) > hull[j].dot(u); ++s) {
        j = next(j);
      }
      for (size_t s = 0; s < n && hull[next(k)].dot(v) > hull[k].dot(v); ++s) {
        k = next(k);
      }
      for (size_t s = 0; s < n && hull[next(l)].dot(u) < hull[l].dot(u); ++s) {
        l = next(l);
      }
    }
    const double u_min = hull[l].dot(u);
    const double u_max = hull[j].dot(u);
    const double v_min = hull[i].dot(v);
    const double v_max = hull[k].dot(v);
    const double area = (u_max - u_min) * (v_max - v_min);
    if (area < best_area) {
      best_area = area;
      box.axes.col(0) = u;
      box.axes.col(1) = v;
      box.half_extents = 0.5 * Vec2(u_max - u_min, v_max - v_min);
      box.center = 0.5 * (u_min + u_max) * u + 0.5 * (v_min + v_max) * v;
    }
  }
  // Every hull point inside, whatever the rounding of the calipers did.
  for (const Vec2& p : hull) {
    const Vec2 q = box.axes.transpose() * (p - box.center);
    box.half_extents = box.half_extents.cwiseMax(q.cwiseAbs());
  }
  return box;
}

// Completes a unit vector to a right-handed orthonormal basis (columns).
Mat3 BasisFromAxis(const Vec3& a) {
  const Vec3 helper = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 b = a.cross(helper).normalized();
  Mat3 R;
  R.col(0) = a;
  R.col(1) = b;
  R.col(2) = a.cross(b);
  return R;
}

// Box with the given axes (columns, right-handed) that encloses the points.
Obb3 FitBox(const std::vector<Vec3>& pts, const Mat3& axes) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (const Vec3& p : pts) {
    const Vec3 q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  Obb3 box;
  box.axes = axes;
  box.center = axes * (0.5 * (lo + hi));
  box.half_extents = 0.5 * (hi - lo);
  // Re-centre in the world frame and absorb rounding of the round trip.
  for (const Vec3& p : pts) {
    const Vec3 q = axes.transpose() * (p - box.center);
    box.half_extents = box.half_extents.cwiseMax(q.cwiseAbs());
  }
  return box;
}

double Volume(const Obb3& b) {
  return 8.0 * b.half_extents.prod();
}

// Optimal box of the vertices of a full-dimensional hull; the axis-aligned
// box when it is not larger (CGAL's search is heuristic).
Obb3 SearchObb3(const std::vector<Vec3>& vertices) {
  const Obb3 aabb_box = FitBox(vertices, Mat3::Identity());
  if (vertices.size() < 4) return aabb_box;
  // The search costs time linear in its points; it only picks the axes,
  // and FitBox below encloses every hull vertex.
  std::vector<Vec3> search;
  const size_t n = std::min(vertices.size(), kObbSearchPoints);
  search.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    search.push_back(vertices[i * vertices.size() / n]);
  }
  Mat3 axes = internal::SearchBoxAxes(search, kObbRandomSeed);
  if (!axes.allFinite()) return aabb_box;
  // Re-orthonormalise and make right-handed.
  Eigen::JacobiSVD<Mat3> svd(axes, Eigen::ComputeFullU | Eigen::ComputeFullV);
  axes = svd.matrixU() * svd.matrixV().transpose();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  const Obb3 candidate = FitBox(vertices, axes);
  return Volume(candidate) < Volume(aabb_box) ? candidate : aabb_box;
}

// Hull and oriented box of a point set, with the affine dimension of the set
// decided by CGAL's exact predicates.
struct Hull3Result {
  ConvexHull3 hull;
  LazyObb3 obb;
};

Hull3Result ComputeHull3AndObb3(const std::vector<Vec3>& pts) {
  Hull3Result r;
  std::vector<Point3> cp;
  cp.reserve(pts.size());
  for (const Vec3& v : pts) cp.push_back(ToCgal(v));
  const size_t n = cp.size();
  size_t i1 = 0, i2 = 0, i3 = 0;
  for (i1 = 1; i1 < n && cp[i1] == cp[0]; ++i1) {
  }
  if (i1 == n) {  // a single point
    r.hull.mesh.vertices = {pts[0]};
    Obb3 point;
    point.center = pts[0];
    r.obb = point;
    return r;
  }
  for (i2 = i1 + 1; i2 < n && CGAL::collinear(cp[0], cp[i1], cp[i2]); ++i2) {
  }
  if (i2 == n) {  // a segment: its two extreme points
    const Vec3 d = (pts[i1] - pts[0]).normalized();
    size_t lo = 0, hi = 0;
    for (size_t i = 0; i < n; ++i) {
      if (pts[i].dot(d) < pts[lo].dot(d)) lo = i;
      if (pts[i].dot(d) > pts[hi].dot(d)) hi = i;
    }
    r.hull.mesh.vertices = {pts[lo], pts[hi]};
    const Vec3 axis = (pts[hi] - pts[lo]).normalized();
    r.obb = FitBox(r.hull.mesh.vertices, BasisFromAxis(axis));
    return r;
  }
  for (i3 = i2 + 1; i3 < n && CGAL::coplanar(cp[0], cp[i1], cp[i2], cp[i3]);
       ++i3) {
  }
  if (i3 == n) {
    // Flat: the polygon hull in its plane, as a two-sided closed mesh.
    const Vec3 u = (pts[i1] - pts[0]).normalized();
    const Vec3 normal = u.cross(pts[i2] - pts[0]).normalized();
    const Vec3 v = normal.cross(u);
    std::vector<Vec2> flat(n);
    for (size_t i = 0; i < n; ++i) {
      const Vec3 d = pts[i] - pts[0];
      flat[i] = Vec2(d.dot(u), d.dot(v));
    }
    const std::vector<size_t> ring = MonotoneChain(flat);
    TriangleMesh& m = r.hull.mesh;
    std::vector<Vec2> ring2;
    for (size_t i : ring) {
      m.vertices.push_back(pts[i]);
      ring2.push_back(flat[i]);
    }
    const auto h = static_cast<uint32_t>(ring.size());
    for (uint32_t k = 1; k + 1 < h; ++k) {
      m.triangles.push_back({0, k, k + 1});  // faces +normal
      m.triangles.push_back({0, k + 1, k});  // faces -normal
    }
    const Obb2 rect = MinAreaRectangle(ring2);
    Mat3 axes;
    axes.col(0) = rect.axes(0, 0) * u + rect.axes(1, 0) * v;
    axes.col(1) = rect.axes(0, 1) * u + rect.axes(1, 1) * v;
    axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
    r.obb = FitBox(m.vertices, axes);
    return r;
  }
  // Full-dimensional: quickhull into a Surface_mesh. (CGAL 5.5's overload
  // that writes an indexed triangle set loses vertices now and then: 480 of
  // 482 on a rotated UV sphere.)
  CGAL::Surface_mesh<Point3> sm;
  CGAL::convex_hull_3(cp.begin(), cp.end(), sm);
  // CGAL's output order depends on memory addresses; sort vertices and
  // triangles so that the hull (and the OBB search on it) is repeatable.
  std::vector<Point3> hv;
  std::vector<decltype(sm.vertices().begin())::value_type> order;
  for (auto v : sm.vertices()) order.push_back(v);
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return sm.point(a) < sm.point(b); });
  std::vector<uint32_t> index(sm.num_vertices(), 0);
  TriangleMesh& m = r.hull.mesh;
  hv.reserve(order.size());
  for (auto v : order) {
    index[v.idx()] = static_cast<uint32_t>(hv.size());
    hv.push_back(sm.point(v));
    m.vertices.emplace_back(hv.back().x(), hv.back().y(), hv.back().z());
  }
  m.triangles.reserve(sm.number_of_faces());
  for (auto f : sm.faces()) {
    std::vector<uint32_t> corners;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      corners.push_back(index[v.idx()]);
    }
    for (size_t k = 2; k < corners.size(); ++k) {
      std::array<uint32_t, 3> t = {corners[0], corners[k - 1], corners[k]};
      // Same cyclic order, smallest index first.
      std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
      m.triangles.push_back(t);
    }
  }
  std::sort(m.triangles.begin(), m.triangles.end());
  r.obb = LazyObb3::Search(m.vertices);
  return r;
}

// obb3d of a union of parts (the links of an articulated object in one
// configuration): of the boxes around the parts' points along each part's
// own axes (its frame_box: the link frame) and along the frame's axes, the
// smallest. A few microseconds per configuration and no search: an optimal
// box search costs milliseconds per part.
Obb3 BestPartAlignedBox(const std::vector<Mat3>& part_axes,
                        const std::vector<Vec3>& points) {
  Obb3 best = FitBox(points, Mat3::Identity());
  for (const Mat3& axes : part_axes) {
    const Obb3 box = FitBox(points, axes);
    if (Volume(box) < Volume(best)) best = box;
  }
  return best;
}

// aabb3d and aabb2d of the points.
void FillAabbs(const std::vector<Vec3>& pts, GeometrySet* set) {
  set->aabb3 = ComputeAabb(pts);
  set->aabb2.min = set->aabb3.min.head<2>();
  set->aabb2.max = set->aabb3.max.head<2>();
}

// aabb3d, aabb2d, hull2d and obb2d of the points (hull vertices, or a
// superset of them: the same kinds).
void FillBoxes(const std::vector<Vec3>& pts, GeometrySet* set) {
  FillAabbs(pts, set);
  std::vector<Vec2> xy;
  xy.reserve(pts.size());
  for (const Vec3& v : pts) xy.push_back(v.head<2>());
  set->hull2.points = ComputeHull2Points(xy);
  set->obb2 = MinAreaRectangle(set->hull2.points);
}

// Every kind that follows from a point set (not position, body, X_body).
void FillFromPoints(const std::vector<Vec3>& pts, GeometrySet* set) {
  if (pts.size() <= kLazyHullMaxPoints) {
    set->hull3 = LazyHull3::Of(pts);
    set->obb3 = set->hull3.SourceBox();
  } else {
    Hull3Result r = ComputeHull3AndObb3(pts);
    set->hull3 = std::move(r.hull);
    set->obb3 = r.obb;
  }
  FillBoxes(set->hull3.support(), set);
}

void CheckScale(double scale, const char* what) {
  if (!std::isfinite(scale) || scale < 0.0) {
    std::ostringstream os;
    os << what << " scale must be finite and non-negative, got " << scale;
    throw Error(ErrorCode::kBadValue, "", os.str());
  }
}

// Axis index and sign of a direction in the box frame (REP-103).
std::pair<int, double> AxisOf(Direction d) {
  switch (d) {
    case Direction::kFront:
      return {0, 1.0};
    case Direction::kBehind:
      return {0, -1.0};
    case Direction::kLeft:
      return {1, 1.0};
    case Direction::kRight:
      return {1, -1.0};
    case Direction::kAbove:
      return {2, 1.0};
    case Direction::kBelow:
      return {2, -1.0};
  }
  return {0, 1.0};
}

}  // namespace

const char* ToString(GeometryKind kind) {
  switch (kind) {
    case GeometryKind::kPosition2d:
      return "position2d";
    case GeometryKind::kPosition3d:
      return "position3d";
    case GeometryKind::kAabb2d:
      return "aabb2d";
    case GeometryKind::kAabb3d:
      return "aabb3d";
    case GeometryKind::kObb2d:
      return "obb2d";
    case GeometryKind::kObb3d:
      return "obb3d";
    case GeometryKind::kHull2d:
      return "hull2d";
    case GeometryKind::kHull3d:
      return "hull3d";
    case GeometryKind::kBody:
      return "body";
    case GeometryKind::kFootprint2d:
      return "footprint2d";
  }
  return "unknown";
}

std::optional<GeometryKind> ParseGeometryKind(const std::string& name) {
  for (GeometryKind k :
       {GeometryKind::kPosition2d, GeometryKind::kPosition3d,
        GeometryKind::kAabb2d, GeometryKind::kAabb3d, GeometryKind::kObb2d,
        GeometryKind::kObb3d, GeometryKind::kHull2d, GeometryKind::kHull3d,
        GeometryKind::kBody, GeometryKind::kFootprint2d}) {
    if (name == ToString(k)) return k;
  }
  return std::nullopt;
}

bool Is2d(GeometryKind kind) {
  return kind == GeometryKind::kPosition2d || kind == GeometryKind::kAabb2d ||
         kind == GeometryKind::kObb2d || kind == GeometryKind::kHull2d ||
         kind == GeometryKind::kFootprint2d;
}

const char* ToString(Direction d) {
  switch (d) {
    case Direction::kFront:
      return "front";
    case Direction::kBehind:
      return "behind";
    case Direction::kLeft:
      return "left";
    case Direction::kRight:
      return "right";
    case Direction::kAbove:
      return "above";
    case Direction::kBelow:
      return "below";
  }
  return "unknown";
}

std::array<Vec3, 8> Obb3::Corners() const {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    Vec3 local((i & 1) ? half_extents.x() : -half_extents.x(),
               (i & 2) ? half_extents.y() : -half_extents.y(),
               (i & 4) ? half_extents.z() : -half_extents.z());
    c[i] = center + axes * local;
  }
  return c;
}

Obb3 Obb3::Transformed(const Transform& X) const {
  Obb3 out;
  out.center = X * center;
  out.axes = X.linear() * axes;
  out.half_extents = half_extents;
  return out;
}

struct LazyObb3::Pending {
  std::once_flag once;
  std::function<Obb3()> compute;  // released once called
  Obb3 found;
};

LazyObb3 LazyObb3::Search(std::vector<Vec3> hull_vertices) {
  return Deferred([v = std::move(hull_vertices)] { return SearchObb3(v); });
}

LazyObb3 LazyObb3::Deferred(std::function<Obb3()> compute) {
  LazyObb3 out;
  out.pending_ = std::make_shared<Pending>();
  out.pending_->compute = std::move(compute);
  return out;
}

Obb3 LazyObb3::get() const {
  if (pending_ == nullptr) return box_;
  Pending& p = *pending_;
  std::call_once(p.once, [&p] {
    p.found = p.compute();
    p.compute = nullptr;
  });
  Obb3 out;
  out.center = box_.axes * p.found.center + box_.center;
  out.axes = box_.axes * p.found.axes;
  out.half_extents = p.found.half_extents;
  return out;
}

LazyObb3 LazyObb3::Transformed(const Transform& X) const {
  LazyObb3 out = *this;
  out.box_ = box_.Transformed(X);  // the box, or the map composed with X
  return out;
}

bool LazyObb3::known() const { return pending_ == nullptr; }

struct LazyHull3::Source {
  std::once_flag once;
  std::shared_ptr<const std::vector<Vec3>> points;
  ConvexHull3 hull;
  LazyObb3 box;  // ComputeHull3AndObb3's box of the points

  // Computes the hull (and the box's search) on the first call.
  const Source& Ready() {
    std::call_once(once, [this] {
      Hull3Result r = ComputeHull3AndObb3(*points);
      hull = std::move(r.hull);
      box = r.obb;
    });
    return *this;
  }
};

struct LazyHull3::Materialized {
  std::once_flag once;
  ConvexHull3 hull;
  std::once_flag support_once;
  std::vector<Vec3> support;
};

LazyHull3::LazyHull3() = default;
LazyHull3::LazyHull3(ConvexHull3 hull) : hull_(std::move(hull)) {}

LazyHull3 LazyHull3::Of(std::vector<Vec3> points) {
  return Of(std::make_shared<const std::vector<Vec3>>(std::move(points)));
}

LazyHull3 LazyHull3::Of(std::shared_ptr<const std::vector<Vec3>> points) {
  LazyHull3 out;
  out.source_ = std::make_shared<Source>();
  out.source_->points = std::move(points);
  out.materialized_ = std::make_unique<Materialized>();
  return out;
}

LazyHull3::LazyHull3(const LazyHull3& other)
    : hull_(other.hull_),
      source_(other.source_),
      map_(other.map_),
      mapped_(other.mapped_),
      materialized_(other.source_ ? std::make_unique<Materialized>()
                                  : nullptr) {}

LazyHull3& LazyHull3::operator=(const LazyHull3& other) {
  if (this != &other) *this = LazyHull3(other);
  return *this;
}

LazyHull3::LazyHull3(LazyHull3&& other) noexcept = default;
LazyHull3& LazyHull3::operator=(LazyHull3&& other) noexcept = default;
LazyHull3::~LazyHull3() = default;

const ConvexHull3& LazyHull3::get() const {
  if (source_ == nullptr) return hull_;
  const Source& src = source_->Ready();
  Materialized& m = *materialized_;
  std::call_once(m.once, [&] { m.hull.mesh = src.hull.mesh.Transformed(map_); });
  return m.hull;
}

const std::vector<Vec3>& LazyHull3::support() const {
  if (source_ == nullptr) return hull_.mesh.vertices;
  if (!mapped_) return *source_->points;
  Materialized& m = *materialized_;
  std::call_once(m.support_once, [&] {
    m.support.reserve(source_->points->size());
    for (const Vec3& p : *source_->points) m.support.push_back(map_ * p);
  });
  return m.support;
}

size_t LazyHull3::support_size() const {
  return source_ == nullptr ? hull_.mesh.vertices.size()
                            : source_->points->size();
}

LazyObb3 LazyHull3::SourceBox() const {
  if (source_ == nullptr) return LazyObb3();
  return LazyObb3::Deferred([src = source_] { return src->Ready().box.get(); })
      .Transformed(map_);
}

LazyHull3 LazyHull3::Transformed(const Transform& X) const {
  if (source_ == nullptr) return LazyHull3(ConvexHull3{hull_.mesh.Transformed(X)});
  LazyHull3 out;
  out.source_ = source_;
  out.map_ = X * map_;
  out.mapped_ = true;
  out.materialized_ = std::make_unique<Materialized>();
  return out;
}

std::array<Vec2, 4> Obb2::Corners() const {
  const Vec2 a = axes.col(0) * half_extents.x();
  const Vec2 b = axes.col(1) * half_extents.y();
  std::array<Vec2, 4> c = {center - a - b, center + a - b, center + a + b,
                           center - a + b};
  if (axes.determinant() < 0) std::swap(c[1], c[3]);
  return c;
}

Obb3 MakeObb3(const Aabb3& box) {
  Obb3 out;
  if (box.is_empty()) return out;
  out.center = box.center();
  out.half_extents = 0.5 * box.size();
  return out;
}

Obb3 ProjectionBox(const Obb3& box, Direction d, double scale) {
  CheckScale(scale, "projection box");
  const auto [axis, sign] = AxisOf(d);
  const double h = box.half_extents[axis];
  Obb3 out = box;
  out.half_extents[axis] = scale * h;
  out.center = box.center + sign * (h + scale * h) * box.axes.col(axis);
  return out;
}

Obb3 HalfSpaceBox(const Obb3& box, Direction d, double scale) {
  CheckScale(scale, "half-space box");
  const auto [axis, sign] = AxisOf(d);
  const double reach = scale * 2.0 * box.half_extents.maxCoeff();
  const double h = box.half_extents[axis];
  Obb3 out = box;
  for (int i = 0; i < 3; ++i) {
    out.half_extents[i] = i == axis ? 0.5 * reach : box.half_extents[i] + reach;
  }
  out.center = box.center + sign * (h + 0.5 * reach) * box.axes.col(axis);
  return out;
}

ConvexHull2 ComputeConvexHull2(const std::vector<Vec2>& points) {
  return ConvexHull2{ComputeHull2Points(points)};
}

GeometrySet ComputeGeometrySet(std::shared_ptr<const TriangleMesh> body) {
  if (body == nullptr || body->empty()) {
    throw Error(ErrorCode::kBadMesh, "", "body mesh has no vertices");
  }
  for (size_t i = 0; i < body->vertices.size(); ++i) {
    if (!body->vertices[i].allFinite()) {
      std::ostringstream os;
      os << "body vertex " << i << " is not finite: ["
         << body->vertices[i].transpose() << "]";
      throw Error(ErrorCode::kBadMesh, "", os.str());
    }
  }
  for (size_t t = 0; t < body->triangles.size(); ++t) {
    for (uint32_t idx : body->triangles[t]) {
      if (idx >= body->vertices.size()) {
        throw Error(ErrorCode::kBadMesh, "",
                    "body triangle " + std::to_string(t) + " uses vertex " +
                        std::to_string(idx) + " of " +
                        std::to_string(body->vertices.size()));
      }
    }
  }
  GeometrySet set;
  FillFromPoints(body->vertices, &set);
  set.frame_box = MakeObb3(set.aabb3);
  set.body = std::move(body);
  return set;
}

// Whether X turns about the z axis only (or not at all): the footprint then
// turns with it.
bool IsYawOnly(const Transform& X) {
  const auto R = X.linear();
  return R(0, 2) == 0.0 && R(1, 2) == 0.0 && R(2, 0) == 0.0 &&
         R(2, 1) == 0.0 && R(2, 2) == 1.0;
}

// hull2d and obb2d of a set turned about z by X (IsYawOnly): the mapped
// polygon and rectangle, where re-deriving them (monotone chain and
// rotating calipers) gives the same up to rounding at several times the
// cost per move.
void MapFootprint(const GeometrySet& set, const Transform& X,
                  GeometrySet* out) {
  const Eigen::Matrix2d R = X.linear().topLeftCorner<2, 2>();
  const Vec2 t = X.translation().head<2>();
  out->hull2.points.reserve(set.hull2.points.size());
  for (const Vec2& p : set.hull2.points) out->hull2.points.push_back(R * p + t);
  out->obb2.center = R * set.obb2.center + t;
  out->obb2.axes = R * set.obb2.axes;
  out->obb2.half_extents = set.obb2.half_extents;
}

// aabb3d and aabb2d of a set turned about z by X (IsYawOnly), from its
// mapped footprint (out->hull2: the hull of the support's xy) and its z
// range, which X only shifts: the same boxes as from the mapped support.
void FillAabbsUnderYaw(const GeometrySet& set, const Transform& X,
                       GeometrySet* out) {
  Aabb2 b;
  for (const Vec2& p : out->hull2.points) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  out->aabb2 = b;
  const double tz = X.translation().z();
  out->aabb3.min = Vec3(b.min.x(), b.min.y(), set.aabb3.min.z() + tz);
  out->aabb3.max = Vec3(b.max.x(), b.max.y(), set.aabb3.max.z() + tz);
}

GeometrySet TransformGeometrySet(const GeometrySet& set,
                                 const Transform& X_WB) {
  GeometrySet out;
  out.position = X_WB * set.position;
  out.hull3 = set.hull3.Transformed(X_WB);
  out.obb3 = set.obb3.Transformed(X_WB);
  out.frame_box = set.frame_box.Transformed(X_WB);
  if (IsYawOnly(X_WB) && !set.hull2.points.empty()) {
    MapFootprint(set, X_WB, &out);
    FillAabbsUnderYaw(set, X_WB, &out);
  } else {
    FillBoxes(out.hull3.support(), &out);
  }
  out.body = set.body;
  out.X_body = X_WB * set.X_body;
  return out;
}

GeometrySet MergeGeometrySets(const std::vector<const GeometrySet*>& sets,
                              const Vec3& position) {
  auto pts = std::make_shared<std::vector<Vec3>>();
  std::vector<Mat3> part_axes;
  auto body = std::make_shared<TriangleMesh>();
  for (const GeometrySet* s : sets) {
    if (s == nullptr) continue;
    const std::vector<Vec3>& support = s->hull3.support();
    pts->insert(pts->end(), support.begin(), support.end());
    if (!support.empty()) part_axes.push_back(s->frame_box.axes);
    if (s->body != nullptr) body->Append(*s->body, s->X_body);
  }
  GeometrySet out;
  out.position = position;
  if (pts->empty()) {
    throw Error(ErrorCode::kBadMesh, "",
                "cannot merge " + std::to_string(sets.size()) +
                    " geometry sets: none has any vertex");
  }
  // Every kind but hull3d and obb3d from the parts' points (the same boxes
  // and footprint hull as from the union's hull vertices); those two on
  // first read.
  FillBoxes(*pts, &out);
  std::shared_ptr<const std::vector<Vec3>> points = std::move(pts);
  out.obb3 = LazyObb3::Deferred(
      [points, axes = std::move(part_axes)] {
        return BestPartAlignedBox(axes, *points);
      });
  out.hull3 = LazyHull3::Of(std::move(points));
  out.frame_box = MakeObb3(out.aabb3);
  if (!body->empty()) out.body = std::move(body);
  return out;
}

}  // namespace semap

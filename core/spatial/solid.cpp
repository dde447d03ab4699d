// SPDX-License-Identifier: Apache-2.0
// The 3D metric and topological tests on solids: closed forms for points and
// axis-aligned boxes (exact), the separating-axis test for oriented boxes,
// half-space classification for hulls (exact orientation with a filtered
// fast path), GJK for the distance between convex kinds, libccd's MPR for
// "do the interiors overlap", and the combination rules for body meshes
// (the union of their components, closed or open; docs/tests.md), whose
// heavy queries live in solid_mesh.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <ccd/ccd.h>

#include "core/common/error.h"
#include "core/spatial/solid_internal.h"
#include "core/spatial/solid_mesh_internal.h"

namespace semap::internal {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Shewchuk's error bound of orient3d, (7 + 56 eps) eps times the permanent,
// rounded up: beyond it the sign of the filtered determinant is certain.
constexpr double kOrientErrorBound = 8.0 * kEps;
// Rounding slack of plane tests whose planes are themselves rounded
// (oriented boxes, flat and linear hulls), relative to the magnitudes
// involved: only absorbs the rounding of computing the planes and corners.
constexpr double kRoundingSlack = 64.0 * kEps;
// GJK and MPR (hull kinds): two convex sets closer than this, relative to
// their size (1 + largest coordinate magnitude), meet; a penetration depth
// below it counts as touching.
constexpr double kConvexTolerance = 1e-10;
constexpr int kGjkMaxIterations = 128;
constexpr unsigned long kMprMaxIterations = 500;

}  // namespace

// ---------------------------------------------------------------------------
// ConvexView

ConvexView& ConvexView::operator=(ConvexView&& o) noexcept {
  type_ = o.type_;
  dim_ = o.dim_;
  point_ = o.point_;
  aabb_ = o.aabb_;
  obb_ = o.obb_;
  hull_ = o.hull_;
  points_ = o.points_;
  owner_ = o.owner_;
  corners_ = o.corners_;
  return *this;
}

ConvexView ConvexView::Point(const Vec3& p) {
  ConvexView v;
  v.type_ = Type::kPoint;
  v.point_ = p;
  v.dim_ = 0;
  return v;
}

ConvexView ConvexView::Box(const Aabb3& box) {
  ConvexView v;
  v.type_ = Type::kAabb;
  v.aabb_ = box;
  for (int i = 0; i < 8; ++i) {
    v.corners_[i] = Vec3((i & 1) ? box.max.x() : box.min.x(),
                         (i & 2) ? box.max.y() : box.min.y(),
                         (i & 4) ? box.max.z() : box.min.z());
  }
  v.dim_ = static_cast<int>((box.max.array() > box.min.array()).count());
  return v;
}

ConvexView ConvexView::Box(const Obb3& box) {
  ConvexView v;
  v.type_ = Type::kObb;
  v.obb_ = box;
  v.corners_ = box.Corners();
  v.dim_ = static_cast<int>((box.half_extents.array() > 0.0).count());
  return v;
}

ConvexView ConvexView::Hull(const TriangleMesh& hull,
                            const GeometrySet* owner) {
  SEMAP_DEMAND(!hull.vertices.empty());
  ConvexView v;
  v.type_ = Type::kHull;
  v.hull_ = &hull;
  v.owner_ = owner;
  const auto& t = hull.triangles;
  if (hull.vertices.size() == 1) {
    v.dim_ = 0;
  } else if (hull.vertices.size() == 2 || t.empty()) {
    v.dim_ = 1;
  } else if (t.size() >= 2 && t[1][0] == t[0][0] && t[1][1] == t[0][2] &&
             t[1][2] == t[0][1]) {
    v.dim_ = 2;  // the two-sided fan of a flat hull (geometry_set.h)
  } else {
    v.dim_ = 3;
  }
  return v;
}

ConvexView ConvexView::Points(std::span<const Vec3> points) {
  SEMAP_DEMAND(!points.empty());
  ConvexView v;
  v.type_ = Type::kHull;
  v.points_ = points;
  v.dim_ = 3;
  return v;
}

std::span<const Vec3> ConvexView::vertices() const {
  switch (type_) {
    case Type::kPoint:
      return {&point_, 1};
    case Type::kAabb:
    case Type::kObb:
      return {corners_.data(), corners_.size()};
    case Type::kHull:
      break;
  }
  if (hull_ == nullptr) return points_;
  if (dim_ == 1) return {hull_->vertices.data(), 2};
  return {hull_->vertices.data(), hull_->vertices.size()};
}

std::vector<std::array<Vec3, 3>> ConvexView::Triangles() const {
  std::vector<std::array<Vec3, 3>> out;
  const auto v = vertices();
  if (type_ == Type::kAabb || type_ == Type::kObb) {
    for (int axis = 0; axis < 3; ++axis) {
      const int b1 = 1 << ((axis + 1) % 3);
      const int b2 = 1 << ((axis + 2) % 3);
      for (int side = 0; side < 2; ++side) {
        const int c0 = side ? (1 << axis) : 0;
        out.push_back({v[c0], v[c0 | b1], v[c0 | b1 | b2]});
        out.push_back({v[c0], v[c0 | b1 | b2], v[c0 | b2]});
      }
    }
    return out;
  }
  if (type_ == Type::kPoint || dim_ == 0) {
    out.push_back({v[0], v[0], v[0]});
  } else if (dim_ == 1) {
    out.push_back({v[0], v[1], v[1]});
  } else {
    for (const auto& t : hull_->triangles) {
      out.push_back({v[t[0]], v[t[1]], v[t[2]]});
    }
  }
  return out;
}

namespace {

// ---------------------------------------------------------------------------
// Planes: a convex set is {x : n.x <= d for every plane}; `eq` planes come
// in opposite pairs and pin the affine hull of a degenerate set, so they do
// not bound its relative interior.

struct Plane {
  enum class Kind { kExact, kRounded, kTriangle };
  Kind kind = Kind::kExact;
  bool eq = false;
  Vec3 n = Vec3::Zero();
  double d = 0.0;
  // kTriangle: the triangle (a, b, c), n = (b - a) x (c - a), and the
  // per-axis permanent of that cross product for the error bound.
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  Vec3 c = Vec3::Zero();
  Vec3 perm = Vec3::Zero();
};

// +1 outside, 0 on, -1 inside.
int Classify(const Plane& pl, const Vec3& p) {
  switch (pl.kind) {
    case Plane::Kind::kExact: {
      // n is a signed unit axis, so n.p and the difference are exact in
      // sign.
      const double v = pl.n.dot(p) - pl.d;
      return (v > 0) - (v < 0);
    }
    case Plane::Kind::kRounded: {
      const double v = pl.n.dot(p) - pl.d;
      const double bound =
          kRoundingSlack * (pl.n.cwiseAbs().dot(p.cwiseAbs()) + std::abs(pl.d));
      return v > bound ? 1 : (v < -bound ? -1 : 0);
    }
    case Plane::Kind::kTriangle: {
      const Vec3 q = p - pl.a;
      const double v = pl.n.dot(q);
      const double bound = kOrientErrorBound * pl.perm.dot(q.cwiseAbs());
      if (v > bound) return 1;
      if (v < -bound) return -1;
      return ExactOrientation(pl.a, pl.b, pl.c, p);
    }
  }
  return 1;
}

Plane ExactPlane(int axis, double sign, double d, bool eq) {
  Plane pl;
  pl.kind = Plane::Kind::kExact;
  pl.eq = eq;
  pl.n = Vec3::Zero();
  pl.n[axis] = sign;
  pl.d = d;
  return pl;
}

Plane RoundedPlane(const Vec3& n, double d, bool eq) {
  Plane pl;
  pl.kind = Plane::Kind::kRounded;
  pl.eq = eq;
  pl.n = n;
  pl.d = d;
  return pl;
}

Plane TrianglePlane(const Vec3& a, const Vec3& b, const Vec3& c) {
  Plane pl;
  pl.kind = Plane::Kind::kTriangle;
  pl.a = a;
  pl.b = b;
  pl.c = c;
  const Vec3 u = b - a;
  const Vec3 w = c - a;
  pl.n = u.cross(w);
  pl.perm = Vec3(std::abs(u.y() * w.z()) + std::abs(u.z() * w.y()),
                 std::abs(u.z() * w.x()) + std::abs(u.x() * w.z()),
                 std::abs(u.x() * w.y()) + std::abs(u.y() * w.x()));
  return pl;
}

// Unit vectors completing t (unit) to an orthonormal basis.
std::pair<Vec3, Vec3> Perpendiculars(const Vec3& t) {
  const Vec3 helper = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = t.cross(helper).normalized();
  return {e1, t.cross(e1)};
}

void AddSlab(const Vec3& n, std::span<const Vec3> verts, bool eq,
             std::vector<Plane>* out) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Vec3& v : verts) {
    lo = std::min(lo, n.dot(v));
    hi = std::max(hi, n.dot(v));
  }
  out->push_back(RoundedPlane(n, hi, eq));
  out->push_back(RoundedPlane(-n, -lo, eq));
}

std::vector<Plane> Planes(const ConvexView& c) {
  std::vector<Plane> out;
  switch (c.type()) {
    case ConvexView::Type::kPoint:
      for (int i = 0; i < 3; ++i) {
        out.push_back(ExactPlane(i, 1.0, c.point()[i], true));
        out.push_back(ExactPlane(i, -1.0, -c.point()[i], true));
      }
      return out;
    case ConvexView::Type::kAabb:
      for (int i = 0; i < 3; ++i) {
        const bool eq = c.aabb().min[i] == c.aabb().max[i];
        out.push_back(ExactPlane(i, 1.0, c.aabb().max[i], eq));
        out.push_back(ExactPlane(i, -1.0, -c.aabb().min[i], eq));
      }
      return out;
    case ConvexView::Type::kObb:
      for (int i = 0; i < 3; ++i) {
        const Vec3 u = c.obb().axes.col(i);
        const double h = c.obb().half_extents[i];
        const double m = u.dot(c.obb().center);
        out.push_back(RoundedPlane(u, m + h, h == 0.0));
        out.push_back(RoundedPlane(-u, -m + h, h == 0.0));
      }
      return out;
    case ConvexView::Type::kHull:
      break;
  }
  const auto v = c.vertices();
  switch (c.dim()) {
    case 0:
      for (int i = 0; i < 3; ++i) {
        out.push_back(ExactPlane(i, 1.0, v[0][i], true));
        out.push_back(ExactPlane(i, -1.0, -v[0][i], true));
      }
      return out;
    case 1: {
      const Vec3 t = v[1] - v[0];
      out.push_back(RoundedPlane(t, t.dot(v[1]), false));
      out.push_back(RoundedPlane(-t, -t.dot(v[0]), false));
      const auto [e1, e2] = Perpendiculars(t.normalized());
      AddSlab(e1, v, true, &out);
      AddSlab(e2, v, true, &out);
      return out;
    }
    case 2: {
      // The ring is the vertex order, counter-clockwise about the normal of
      // triangle 0 (geometry_set.cpp).
      const Vec3 n = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
      AddSlab(n, v, true, &out);
      const size_t k = v.size();
      for (size_t i = 0; i < k; ++i) {
        const Vec3& p = v[i];
        const Vec3& q = v[(i + 1) % k];
        const Vec3 m = (q - p).cross(n);
        out.push_back(RoundedPlane(m, m.dot(p), false));
      }
      return out;
    }
    default:
      for (const auto& t : c.hull().triangles) {
        out.push_back(TrianglePlane(v[t[0]], v[t[1]], v[t[2]]));
      }
      return out;
  }
}

Side SideOfPlanes(const std::vector<Plane>& planes, const Vec3& p) {
  bool interior = true;
  for (const Plane& pl : planes) {
    const int s = Classify(pl, p);
    if (s > 0) return Side::kOutside;
    if (s == 0 && !pl.eq) interior = false;
  }
  return interior ? Side::kInside : Side::kBoundary;
}

// ---------------------------------------------------------------------------
// Closed forms for points and axis-aligned boxes.

bool IsAabb(const ConvexView& c) { return c.type() == ConvexView::Type::kAabb; }
bool IsPoint(const ConvexView& c) {
  return c.type() == ConvexView::Type::kPoint ||
         (c.type() == ConvexView::Type::kHull && c.dim() == 0);
}
bool IsBox(const ConvexView& c) {
  return c.type() == ConvexView::Type::kAabb ||
         c.type() == ConvexView::Type::kObb;
}

Side SideOfAabb(const Aabb3& b, const Vec3& p) {
  bool interior = true;
  for (int i = 0; i < 3; ++i) {
    if (p[i] < b.min[i] || p[i] > b.max[i]) return Side::kOutside;
    if (b.min[i] < b.max[i] && (p[i] == b.min[i] || p[i] == b.max[i])) {
      interior = false;
    }
  }
  return interior ? Side::kInside : Side::kBoundary;
}

// Relative interiors of two closed intervals meet (a degenerate interval's
// relative interior is its point).
bool RelIntervalsMeet(double alo, double ahi, double blo, double bhi) {
  const bool a_pt = alo == ahi;
  const bool b_pt = blo == bhi;
  if (a_pt && b_pt) return alo == blo;
  if (a_pt) return blo < alo && alo < bhi;
  if (b_pt) return alo < blo && blo < ahi;
  return std::max(alo, blo) < std::min(ahi, bhi);
}

bool AabbsIntersect(const Aabb3& a, const Aabb3& b) {
  return (a.min.array() <= b.max.array()).all() &&
         (b.min.array() <= a.max.array()).all();
}

// a inside b (strict, DE-9IM).
bool AabbInsideAabb(const Aabb3& a, const Aabb3& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.min[i] < b.min[i] || a.max[i] > b.max[i]) return false;
    if (b.min[i] < b.max[i] && (a.min[i] == b.max[i] || a.max[i] == b.min[i])) {
      return false;
    }
  }
  return true;
}

Proximity AabbAabbProximity(const Aabb3& a, const Aabb3& b) {
  Proximity out;
  for (int i = 0; i < 3; ++i) {
    if (a.max[i] < b.min[i]) {
      out.on_a[i] = a.max[i];
      out.on_b[i] = b.min[i];
    } else if (b.max[i] < a.min[i]) {
      out.on_a[i] = a.min[i];
      out.on_b[i] = b.max[i];
    } else {
      const double m =
          0.5 * (std::max(a.min[i], b.min[i]) + std::min(a.max[i], b.max[i]));
      out.on_a[i] = out.on_b[i] = m;
    }
  }
  out.distance = (out.on_b - out.on_a).norm();
  return out;
}

Vec3 ClampToObb(const Obb3& b, const Vec3& p) {
  const Vec3 q = b.axes.transpose() * (p - b.center);
  const Vec3 c = q.cwiseMax(-b.half_extents).cwiseMin(b.half_extents);
  return b.center + b.axes * c;
}

// ---------------------------------------------------------------------------
// Separating axes of two oriented boxes (Gottschalk): 3 + 3 face axes and 9
// edge cross products, gaps compared with the rounding slack.

enum class Overlap { kSeparated, kTouching, kOverlapping };

Obb3 AsObb(const ConvexView& c) {
  return c.type() == ConvexView::Type::kObb ? c.obb() : MakeObb3(c.aabb());
}

Overlap SatBoxes(const Obb3& A, const Obb3& B) {
  const Mat3 R = A.axes.transpose() * B.axes;  // B's axes in A's frame
  const Mat3 absR = R.cwiseAbs();
  const Vec3 t = A.axes.transpose() * (B.center - A.center);
  const Vec3& ha = A.half_extents;
  const Vec3& hb = B.half_extents;
  bool touching = false;
  auto test = [&](double dist, double ra, double rb) {
    const double gap = std::abs(dist) - (ra + rb);
    const double bound = kRoundingSlack * (std::abs(dist) + ra + rb +
                                           A.center.cwiseAbs().sum() +
                                           B.center.cwiseAbs().sum());
    if (gap > bound) return false;
    if (gap >= -bound) touching = true;
    return true;
  };
  for (int i = 0; i < 3; ++i) {
    if (!test(t[i], ha[i], absR.row(i).dot(hb))) return Overlap::kSeparated;
  }
  for (int j = 0; j < 3; ++j) {
    if (!test(t.dot(R.col(j)), absR.col(j).dot(ha), hb[j])) {
      return Overlap::kSeparated;
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec3 L = Vec3::Unit(i).cross(R.col(j));
      // Nearly parallel edges: the face axes decide.
      if (L.squaredNorm() < 1e-12) continue;
      const double ra = ha.dot(L.cwiseAbs());
      const double rb = hb.dot((R.transpose() * L).cwiseAbs());
      if (!test(t.dot(L), ra, rb)) return Overlap::kSeparated;
    }
  }
  return touching ? Overlap::kTouching : Overlap::kOverlapping;
}

// ---------------------------------------------------------------------------
// GJK distance between convex views (Ericson's closest-point routines on the
// simplex of the Minkowski difference a - b).

Vec3 Support(const ConvexView& c, const Vec3& d) {
  switch (c.type()) {
    case ConvexView::Type::kPoint:
      return c.point();
    case ConvexView::Type::kAabb:
      return Vec3(d.x() >= 0 ? c.aabb().max.x() : c.aabb().min.x(),
                  d.y() >= 0 ? c.aabb().max.y() : c.aabb().min.y(),
                  d.z() >= 0 ? c.aabb().max.z() : c.aabb().min.z());
    case ConvexView::Type::kObb: {
      const Obb3& b = c.obb();
      Vec3 p = b.center;
      for (int i = 0; i < 3; ++i) {
        const Vec3 u = b.axes.col(i);
        p += (u.dot(d) >= 0 ? b.half_extents[i] : -b.half_extents[i]) * u;
      }
      return p;
    }
    case ConvexView::Type::kHull:
      break;
  }
  const auto v = c.vertices();
  size_t best = 0;
  double best_dot = v[0].dot(d);
  for (size_t i = 1; i < v.size(); ++i) {
    const double x = v[i].dot(d);
    if (x > best_dot) {
      best_dot = x;
      best = i;
    }
  }
  return v[best];
}

struct SimplexPoint {
  Vec3 w = Vec3::Zero();  // a - b
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
};

struct Simplex {
  std::array<SimplexPoint, 4> p;
  std::array<double, 4> lambda{};
  int n = 0;

  Vec3 Closest() const {
    Vec3 v = Vec3::Zero();
    for (int i = 0; i < n; ++i) v += lambda[i] * p[i].w;
    return v;
  }
  void Keep(std::initializer_list<std::pair<int, double>> kept) {
    std::array<SimplexPoint, 4> q;
    int k = 0;
    for (auto [i, l] : kept) {
      q[k] = p[i];
      lambda[k] = l;
      ++k;
    }
    p = q;
    n = k;
  }
};

void ClosestOnSegment(Simplex* s) {
  const Vec3 a = s->p[0].w;
  const Vec3 ab = s->p[1].w - a;
  const double den = ab.squaredNorm();
  const double t = den > 0 ? std::clamp(-a.dot(ab) / den, 0.0, 1.0) : 0.0;
  if (t <= 0) {
    s->Keep({{0, 1.0}});
  } else if (t >= 1) {
    s->Keep({{1, 1.0}});
  } else {
    s->Keep({{0, 1.0 - t}, {1, t}});
  }
}

// Closest point to the origin on triangle (i, j, k) of the simplex, as
// weights over those points (Ericson, Real-Time Collision Detection 5.1.5).
struct TriResult {
  std::array<int, 3> idx{};
  std::array<double, 3> l{};
  int n = 0;
  Vec3 v = Vec3::Zero();
};

TriResult ClosestOnTriangle(const Simplex& s, int i, int j, int k) {
  const Vec3 a = s.p[i].w, b = s.p[j].w, c = s.p[k].w;
  TriResult r;
  auto set1 = [&](int x, const Vec3& v) {
    r.n = 1;
    r.idx[0] = x;
    r.l[0] = 1;
    r.v = v;
  };
  auto set2 = [&](int x, int y, double t, const Vec3& v) {
    r.n = 2;
    r.idx = {x, y, 0};
    r.l = {1 - t, t, 0};
    r.v = v;
  };
  const Vec3 ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    set1(i, a);
    return r;
  }
  const Vec3 bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    set1(j, b);
    return r;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    set2(i, j, t, a + t * ab);
    return r;
  }
  const Vec3 cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    set1(k, c);
    return r;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    set2(i, k, t, a + t * ac);
    return r;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    set2(j, k, t, b + t * (c - b));
    return r;
  }
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) {  // degenerate triangle: best edge
    TriResult best;
    double best_d = std::numeric_limits<double>::infinity();
    const std::array<std::array<int, 2>, 3> edges = {{{i, j}, {i, k}, {j, k}}};
    for (const auto& e : edges) {
      const Vec3 p = s.p[e[0]].w, q = s.p[e[1]].w;
      const double len = (q - p).squaredNorm();
      const double t = len > 0 ? std::clamp(-p.dot(q - p) / len, 0.0, 1.0) : 0;
      const Vec3 v = p + t * (q - p);
      if (v.squaredNorm() < best_d) {
        best_d = v.squaredNorm();
        best.n = 2;
        best.idx = {e[0], e[1], 0};
        best.l = {1 - t, t, 0};
        best.v = v;
      }
    }
    return best;
  }
  const double v = vb / den, w = vc / den;
  r.n = 3;
  r.idx = {i, j, k};
  r.l = {1 - v - w, v, w};
  r.v = a + ab * v + ac * w;
  return r;
}

void ApplyTri(const TriResult& r, Simplex* s) {
  std::array<SimplexPoint, 4> q;
  for (int m = 0; m < r.n; ++m) {
    q[m] = s->p[r.idx[m]];
    s->lambda[m] = r.l[m];
  }
  s->p = q;
  s->n = r.n;
}

// Returns true when the origin is inside the tetrahedron (simplex kept with
// its barycentric weights).
bool ClosestOnTetrahedron(Simplex* s) {
  const Vec3 a = s->p[0].w, b = s->p[1].w, c = s->p[2].w, d = s->p[3].w;
  const double vol = (b - a).cross(c - a).dot(d - a);
  if (std::abs(vol) > 0) {
    // Barycentric weights of the origin.
    const double la = (b).cross(c).dot(d) / vol;  // det[b, c, d] / vol
    const double lb = -(a).cross(c).dot(d) / vol;
    const double lc = (a).cross(b).dot(d) / vol;
    const double ld = 1.0 - la - lb - lc;
    if (la >= 0 && lb >= 0 && lc >= 0 && ld >= 0) {
      s->lambda = {la, lb, lc, ld};
      return true;
    }
  }
  TriResult best;
  double best_d = std::numeric_limits<double>::infinity();
  const std::array<std::array<int, 3>, 4> faces = {
      {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};
  for (const auto& f : faces) {
    const TriResult r = ClosestOnTriangle(*s, f[0], f[1], f[2]);
    if (r.v.squaredNorm() < best_d) {
      best_d = r.v.squaredNorm();
      best = r;
    }
  }
  ApplyTri(best, s);
  return false;
}

double Scale(const ConvexView& a, const ConvexView& b) {
  return 1.0 + std::max(a.vertices()[0].cwiseAbs().maxCoeff(),
                        b.vertices()[0].cwiseAbs().maxCoeff());
}

Proximity Gjk(const ConvexView& A, const ConvexView& B) {
  const double tol = kConvexTolerance * Scale(A, B);
  Simplex s;
  Vec3 v = A.vertices()[0] - B.vertices()[0];
  if (v.squaredNorm() == 0) v = Vec3::UnitX();
  {
    const Vec3 a = Support(A, -v), b = Support(B, v);
    s.p[0] = {a - b, a, b};
    s.lambda[0] = 1;
    s.n = 1;
  }
  v = s.p[0].w;
  Simplex best = s;
  bool inside = false;
  for (int iter = 0; iter < kGjkMaxIterations; ++iter) {
    const double vv = v.squaredNorm();
    if (vv <= tol * tol) {
      inside = true;
      break;
    }
    const Vec3 a = Support(A, -v), b = Support(B, v);
    const Vec3 w = a - b;
    // No progress possible: v is the closest point up to the tolerance.
    if (vv - v.dot(w) <= std::max(kConvexTolerance * vv, tol * tol * 1e-2)) {
      break;
    }
    bool duplicate = false;
    for (int i = 0; i < s.n; ++i) duplicate |= s.p[i].w == w;
    if (duplicate) break;
    s.p[s.n++] = {w, a, b};
    switch (s.n) {
      case 2:
        ClosestOnSegment(&s);
        break;
      case 3:
        ApplyTri(ClosestOnTriangle(s, 0, 1, 2), &s);
        break;
      default:
        inside = ClosestOnTetrahedron(&s);
        break;
    }
    if (inside) {
      best = s;
      break;
    }
    const Vec3 nv = s.Closest();
    if (nv.squaredNorm() >= vv) break;  // no improvement: keep the best
    v = nv;
    best = s;
  }
  Proximity out;
  for (int i = 0; i < best.n; ++i) {
    out.on_a += best.lambda[i] * best.p[i].a;
    out.on_b += best.lambda[i] * best.p[i].b;
  }
  out.distance = inside ? 0.0 : (out.on_a - out.on_b).norm();
  if (out.distance <= tol) {
    out.distance = 0.0;
    out.on_b = out.on_a;
  }
  return out;
}

// ---------------------------------------------------------------------------
// libccd MPR: do the interiors of two convex views overlap (penetration
// depth beyond the tolerance)?

void CcdSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* c = static_cast<const ConvexView*>(obj);
  const Vec3 p = Support(*c, Vec3(dir->v[0], dir->v[1], dir->v[2]));
  ccdVec3Set(out, p.x(), p.y(), p.z());
}

void CcdCenter(const void* obj, ccd_vec3_t* out) {
  const auto* c = static_cast<const ConvexView*>(obj);
  Vec3 m = Vec3::Zero();
  const auto v = c->vertices();
  for (const Vec3& p : v) m += p;
  m /= static_cast<double>(v.size());
  ccdVec3Set(out, m.x(), m.y(), m.z());
}

bool PenetrationBeyondTolerance(const ConvexView& A, const ConvexView& B) {
  const double tol = kConvexTolerance * Scale(A, B);
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = CcdSupport;
  ccd.support2 = CcdSupport;
  ccd.center1 = CcdCenter;
  ccd.center2 = CcdCenter;
  ccd.max_iterations = kMprMaxIterations;
  ccd.mpr_tolerance = tol * 1e-2;
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  if (ccdMPRPenetration(&A, &B, &ccd, &depth, &dir, &pos) != 0) return false;
  return depth > tol;
}

// ---------------------------------------------------------------------------
// Convex pairs.

bool CoveredConvex(const ConvexView& a, const ConvexView& b) {
  if (IsAabb(b)) {
    if (IsAabb(a)) {
      return (b.aabb().min.array() <= a.aabb().min.array()).all() &&
             (a.aabb().max.array() <= b.aabb().max.array()).all();
    }
    for (const Vec3& v : a.vertices()) {
      if (SideOfAabb(b.aabb(), v) == Side::kOutside) return false;
    }
    return true;
  }
  const std::vector<Plane> planes = Planes(b);
  for (const Vec3& v : a.vertices()) {
    for (const Plane& pl : planes) {
      if (Classify(pl, v) > 0) return false;
    }
  }
  return true;
}

// a inside b, strict: a is covered by b and, for every plane bounding b's
// relative interior, some vertex of a is strictly inside it (then the
// centroid of a's vertices, in a's relative interior, is in b's).
bool InsideConvex(const ConvexView& a, const ConvexView& b) {
  if (IsAabb(a) && IsAabb(b)) return AabbInsideAabb(a.aabb(), b.aabb());
  if (IsPoint(a)) return SideOfConvex(b, a.vertices()[0]) == Side::kInside;
  const std::vector<Plane> planes = Planes(b);
  std::vector<char> strict(planes.size(), 0);
  for (const Vec3& v : a.vertices()) {
    for (size_t i = 0; i < planes.size(); ++i) {
      const int s = Classify(planes[i], v);
      if (s > 0) return false;
      if (s < 0) strict[i] = 1;
    }
  }
  for (size_t i = 0; i < planes.size(); ++i) {
    if (!planes[i].eq && !strict[i]) return false;
  }
  return true;
}

bool IntersectsConvex(const ConvexView& a, const ConvexView& b) {
  if (IsPoint(a)) return SideOfConvex(b, a.vertices()[0]) != Side::kOutside;
  if (IsPoint(b)) return SideOfConvex(a, b.vertices()[0]) != Side::kOutside;
  if (IsAabb(a) && IsAabb(b)) return AabbsIntersect(a.aabb(), b.aabb());
  if (IsBox(a) && IsBox(b)) {
    return SatBoxes(AsObb(a), AsObb(b)) != Overlap::kSeparated;
  }
  return Gjk(a, b).distance == 0.0;
}

// Relative interiors meet; only asked when the sets intersect.
bool InteriorsMeetConvex(const ConvexView& a, const ConvexView& b) {
  if (IsPoint(a)) return SideOfConvex(b, a.vertices()[0]) == Side::kInside;
  if (IsPoint(b)) return SideOfConvex(a, b.vertices()[0]) == Side::kInside;
  if (IsAabb(a) && IsAabb(b)) {
    for (int i = 0; i < 3; ++i) {
      if (!RelIntervalsMeet(a.aabb().min[i], a.aabb().max[i], b.aabb().min[i],
                            b.aabb().max[i])) {
        return false;
      }
    }
    return true;
  }
  if (IsBox(a) && IsBox(b)) {
    return SatBoxes(AsObb(a), AsObb(b)) == Overlap::kOverlapping;
  }
  return PenetrationBeyondTolerance(a, b);
}

Proximity ProximityConvex(const ConvexView& a, const ConvexView& b) {
  Proximity out;
  if (IsPoint(a) && IsPoint(b)) {
    out.on_a = a.vertices()[0];
    out.on_b = b.vertices()[0];
  } else if (IsPoint(a) && IsAabb(b)) {
    out.on_a = a.vertices()[0];
    out.on_b = out.on_a.cwiseMax(b.aabb().min).cwiseMin(b.aabb().max);
  } else if (IsAabb(a) && IsPoint(b)) {
    out.on_b = b.vertices()[0];
    out.on_a = out.on_b.cwiseMax(a.aabb().min).cwiseMin(a.aabb().max);
  } else if (IsAabb(a) && IsAabb(b)) {
    return AabbAabbProximity(a.aabb(), b.aabb());
  } else if (IsPoint(a) && b.type() == ConvexView::Type::kObb) {
    out.on_a = a.vertices()[0];
    out.on_b = SideOfConvex(b, out.on_a) == Side::kOutside
                   ? ClampToObb(b.obb(), out.on_a)
                   : out.on_a;
  } else if (a.type() == ConvexView::Type::kObb && IsPoint(b)) {
    out.on_b = b.vertices()[0];
    out.on_a = SideOfConvex(a, out.on_b) == Side::kOutside
                   ? ClampToObb(a.obb(), out.on_b)
                   : out.on_b;
  } else if (IsPoint(a) && SideOfConvex(b, a.vertices()[0]) != Side::kOutside) {
    out.on_a = out.on_b = a.vertices()[0];
  } else if (IsPoint(b) && SideOfConvex(a, b.vertices()[0]) != Side::kOutside) {
    out.on_a = out.on_b = b.vertices()[0];
  } else {
    out = Gjk(a, b);
    if (out.distance > 0 && IsBox(a) && IsBox(b) &&
        SatBoxes(AsObb(a), AsObb(b)) != Overlap::kSeparated) {
      out.distance = 0;
      out.on_b = out.on_a;
    }
    return out;
  }
  out.distance = (out.on_b - out.on_a).norm();
  return out;
}

bool EqualsConvex(const ConvexView& a, const ConvexView& b) {
  if (IsAabb(a) && IsAabb(b)) {
    return a.aabb().min == b.aabb().min && a.aabb().max == b.aabb().max;
  }
  if (IsPoint(a) && IsPoint(b)) return a.vertices()[0] == b.vertices()[0];
  if (a.dim() != b.dim()) return false;
  return CoveredConvex(a, b) && CoveredConvex(b, a);
}

// ---------------------------------------------------------------------------
// 3D operands: a convex view, or a body mesh.

struct Solid {
  std::optional<ConvexView> convex;
  BodyView body;
  bool is_body() const { return body.mesh != nullptr; }
  /** Extreme points (for a body, its hull's vertices). */
  std::span<const Vec3> extreme() const {
    if (is_body()) {
      const auto& v = body.set->hull3.support();
      return {v.data(), v.size()};
    }
    return convex->vertices();
  }
};

[[noreturn]] void BadOperand(const Operand& op, const std::string& why) {
  throw Error(ErrorCode::kBadValue, op.name,
              std::string("3D operand \"") + op.name + "\" (" +
                  ToString(op.kind) + ") " + why);
}

Solid MakeSolid(const Operand& op) {
  if (op.set == nullptr) BadOperand(op, "has no geometry");
  const GeometrySet& s = *op.set;
  Solid out;
  switch (op.kind) {
    case GeometryKind::kPosition3d:
      out.convex.emplace(ConvexView::Point(s.position));
      return out;
    case GeometryKind::kAabb3d:
      if (s.aabb3.is_empty()) BadOperand(op, "has an empty box");
      out.convex.emplace(ConvexView::Box(s.aabb3));
      return out;
    case GeometryKind::kObb3d:
      out.convex.emplace(ConvexView::Box(s.obb3.get()));
      return out;
    case GeometryKind::kHull3d:
      if (s.hull3.support_size() == 0) BadOperand(op, "has an empty hull");
      out.convex.emplace(ConvexView::Hull(s.hull3.get().mesh, &s));
      return out;
    case GeometryKind::kBody:
      if (s.body == nullptr || s.body->empty()) {
        BadOperand(op, "has no body mesh");
      }
      out.body.set = &s;
      out.body.mesh = FindBodyMesh(s);
      if (out.body.mesh == nullptr) {
        if (s.hull3.support_size() == 0) BadOperand(op, "has an empty hull");
        out.convex.emplace(ConvexView::Hull(s.hull3.get().mesh, &s));
      }
      return out;
    default:
      BadOperand(op, "is not a 3D kind");
  }
}

ConvexView HullOf(const BodyView& b) {
  return ConvexView::Hull(b.set->hull3.get().mesh, b.set);
}

Vec3 Centroid(std::span<const Vec3> v) {
  Vec3 m = Vec3::Zero();
  for (const Vec3& p : v) m += p;
  return m / static_cast<double>(v.size());
}

bool SameBody(const BodyView& a, const BodyView& b) {
  return a.set->body == b.set->body &&
         a.X().matrix() == b.X().matrix();
}

bool AabbsOverlapOrTouch(const Aabb3& a, const Aabb3& b) {
  return AabbsIntersect(a, b);
}

// The centre of the overlap of two boxes: a cheap witness point for
// "interiors meet" (sound: only ever used to answer yes).
std::optional<Vec3> OverlapCentre(const Aabb3& a, const Aabb3& b) {
  Aabb3 o;
  o.min = a.min.cwiseMax(b.min);
  o.max = a.max.cwiseMin(b.max);
  if (o.is_empty()) return std::nullopt;
  return o.center();
}

Aabb3 BoxOf(std::span<const Vec3> v) {
  Aabb3 b;
  for (const Vec3& p : v) b.Extend(p);
  return b;
}

// Body against a convex view.
Proximity BodyConvexProximity(const BodyView& b, const ConvexView& c) {
  Vec3 common;
  const Vec3 v0 = c.vertices()[0];
  if (!AabbsIntersect(b.set->aabb3, BoxOf(c.vertices()))) {
    // Disjoint boxes: no contact and no containment possible.
    return IsPoint(c) ? SurfaceDistance(b, v0) : SurfaceDistance(b, c);
  }
  if (SurfacesIntersect(b, c, &common)) return {0.0, common, common};
  if (SideOfBody(b, v0) != Side::kOutside) return {0.0, v0, v0};
  for (const Vec3& seed : ComponentSeeds(b)) {
    if (SideOfConvex(c, seed) != Side::kOutside) return {0.0, seed, seed};
  }
  if (IsPoint(c)) return SurfaceDistance(b, v0);
  return SurfaceDistance(b, c);
}

Proximity BodyBodyProximity(const BodyView& a, const BodyView& b) {
  Vec3 common;
  if (SameBody(a, b)) {
    const Vec3 s = ComponentSeeds(a).front();
    return {0.0, s, s};
  }
  if (!AabbsIntersect(a.set->aabb3, b.set->aabb3)) {
    return SurfaceDistance(a, b);  // no contact, no containment possible
  }
  if (SurfacesIntersect(a, b, &common)) return {0.0, common, common};
  for (const Vec3& seed : ComponentSeeds(b)) {
    if (SideOfBody(a, seed) != Side::kOutside) return {0.0, seed, seed};
  }
  for (const Vec3& seed : ComponentSeeds(a)) {
    if (SideOfBody(b, seed) != Side::kOutside) return {0.0, seed, seed};
  }
  return SurfaceDistance(a, b);
}

// Convex view covered by / inside a body.
bool ConvexInBody(const ConvexView& c, const BodyView& b, bool strict) {
  // In a box known to lie in the body's solid: what the exact tests below
  // find, without them (strictly inside unless the set is flat and on the
  // plane of a face of the body's box).
  if (const InBody in = InBodyBox(b, c.vertices());
      in == InBody::kInterior ||
      (in == InBody::kClosed && (!strict || c.dim() == 3))) {
    return true;
  }
  if (IsPoint(c)) {
    const Side s = SideOfBody(b, c.vertices()[0]);
    return strict ? s == Side::kInside : s != Side::kOutside;
  }
  bool any_inside = false;
  for (const Vec3& v : c.vertices()) {
    const Side s = SideOfBody(b, v);
    if (s == Side::kOutside) return false;
    any_inside |= s == Side::kInside;
  }
  if (SurfacesCross(b, c, /*exits=*/true)) return false;
  if (!strict || c.dim() == 3 || any_inside) return true;
  return SideOfBody(b, Centroid(c.vertices())) == Side::kInside;
}

bool BodyInBody(const BodyView& a, const BodyView& b) {
  if (SameBody(a, b)) return true;
  if (!CoveredConvex(ConvexView::Box(a.set->aabb3),
                     ConvexView::Box(b.set->aabb3))) {
    return false;
  }
  for (const Vec3& v : a.set->body->vertices) {
    if (SideOfBody(b, a.X() * v) == Side::kOutside) return false;
  }
  return !SurfacesCross(a, b, /*exits=*/true);
}

bool InteriorsMeetBodyConvex(const BodyView& b, const ConvexView& c) {
  if (IsPoint(c)) return SideOfBody(b, c.vertices()[0]) == Side::kInside;
  if (const auto w = OverlapCentre(b.set->aabb3, BoxOf(c.vertices()))) {
    if (SideOfBody(b, *w) == Side::kInside &&
        SideOfConvex(c, *w) == Side::kInside) {
      return true;
    }
  }
  for (const Vec3& v : c.vertices()) {
    if (SideOfBody(b, v) == Side::kInside) return true;
  }
  for (const Vec3& v : b.set->hull3.support()) {
    if (SideOfConvex(c, v) == Side::kInside) return true;
  }
  if (SurfacesCross(b, c, /*exits=*/false)) return true;
  return SideOfBody(b, Centroid(c.vertices())) == Side::kInside;
}

bool InteriorsMeetBodyBody(const BodyView& a, const BodyView& b) {
  if (SameBody(a, b)) return true;
  if (const auto w = OverlapCentre(a.set->aabb3, b.set->aabb3)) {
    if (SideOfBody(a, *w) == Side::kInside &&
        SideOfBody(b, *w) == Side::kInside) {
      return true;
    }
  }
  for (const Vec3& v : a.set->body->vertices) {
    if (SideOfBody(b, a.X() * v) == Side::kInside) return true;
  }
  for (const Vec3& v : b.set->body->vertices) {
    if (SideOfBody(a, b.X() * v) == Side::kInside) return true;
  }
  return SurfacesCross(a, b, /*exits=*/false);
}

Proximity ComputeProximity(const Solid& a, const Solid& b) {
  if (!a.is_body() && !b.is_body()) return ProximityConvex(*a.convex, *b.convex);
  if (a.is_body() && b.is_body()) return BodyBodyProximity(a.body, b.body);
  if (a.is_body()) return BodyConvexProximity(a.body, *b.convex);
  Proximity p = BodyConvexProximity(b.body, *a.convex);
  std::swap(p.on_a, p.on_b);
  return p;
}

// Rounding room of a contact between two solids: a face of a turned box
// meets a body's face up to a few ulps of the coordinates (the box test
// SatBoxes allows the same).
double ContactSlack(const Solid& a, const Solid& b) {
  double magnitude = 1.0;
  for (const Solid* s : {&a, &b}) {
    for (const Vec3& p : s->extreme()) {
      magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
    }
  }
  return kRoundingSlack * magnitude;
}

bool SolidsIntersect(const Solid& a, const Solid& b) {
  if (!a.is_body() && !b.is_body()) return IntersectsConvex(*a.convex, *b.convex);
  // A convex set inside a box of a body's interior meets the body.
  if (a.is_body() != b.is_body()) {
    const Solid& body = a.is_body() ? a : b;
    const Solid& convex = a.is_body() ? b : a;
    if (InBodyBox(body.body, convex.convex->vertices()) != InBody::kUnknown) {
      return true;
    }
  }
  if (a.is_body() && b.is_body() &&
      !AabbsOverlapOrTouch(a.body.set->aabb3, b.body.set->aabb3)) {
    return false;
  }
  return ComputeProximity(a, b).distance <= ContactSlack(a, b);
}

bool InteriorsMeet(const Solid& a, const Solid& b) {
  if (!a.is_body() && !b.is_body()) {
    return InteriorsMeetConvex(*a.convex, *b.convex);
  }
  if (a.is_body() && b.is_body()) return InteriorsMeetBodyBody(a.body, b.body);
  if (a.is_body()) return InteriorsMeetBodyConvex(a.body, *b.convex);
  return InteriorsMeetBodyConvex(b.body, *a.convex);
}

// Non-strict containment a ⊆ b.
bool Covered(const Solid& a, const Solid& b) {
  if (!a.is_body() && !b.is_body()) return CoveredConvex(*a.convex, *b.convex);
  if (a.is_body() && b.is_body()) return BodyInBody(a.body, b.body);
  if (a.is_body()) return CoveredConvex(HullOf(a.body), *b.convex);
  return ConvexInBody(*a.convex, b.body, /*strict=*/false);
}

}  // namespace

Side SideOfConvex(const ConvexView& c, const Vec3& p) {
  if (c.type() == ConvexView::Type::kPoint) {
    return p == c.point() ? Side::kInside : Side::kOutside;
  }
  if (c.type() == ConvexView::Type::kAabb) return SideOfAabb(c.aabb(), p);
  return SideOfPlanes(Planes(c), p);
}

// A box or hull kind for GJK alone: a hull3d not yet built (an articulated
// configuration, a large mesh) is read through its support points, whose
// hull it is, so no hull is built for a distance.
std::optional<ConvexView> SupportView(const Operand& op) {
  if (op.set == nullptr) return std::nullopt;
  const GeometrySet& s = *op.set;
  switch (op.kind) {
    case GeometryKind::kAabb3d:
      if (s.aabb3.is_empty()) return std::nullopt;
      return ConvexView::Box(s.aabb3);
    case GeometryKind::kObb3d:
      return ConvexView::Box(s.obb3.get());
    case GeometryKind::kHull3d:
      if (s.hull3.support_size() == 0) return std::nullopt;
      if (s.hull3.known()) {
        return ConvexView::Hull(s.hull3.get().mesh, &s);
      }
      return ConvexView::Points(s.hull3.support());
    default:
      return std::nullopt;
  }
}

bool IsPendingHull(const Operand& op) {
  return op.kind == GeometryKind::kHull3d && op.set != nullptr &&
         !op.set->hull3.known();
}

double MinDistance3d(const Operand& a, const Operand& b) {
  if (IsPendingHull(a) || IsPendingHull(b)) {
    auto va = SupportView(a);
    auto vb = SupportView(b);
    if (va && vb) return Gjk(*va, *vb).distance;
  }
  return ComputeProximity(MakeSolid(a), MakeSolid(b)).distance;
}

double MaxDistance3d(const Operand& a, const Operand& b) {
  const Solid sa = MakeSolid(a);
  const Solid sb = MakeSolid(b);
  double best = 0.0;
  for (const Vec3& p : sa.extreme()) {
    for (const Vec3& q : sb.extreme()) {
      best = std::max(best, (p - q).squaredNorm());
    }
  }
  return std::sqrt(best);
}

ShortestLine ShortestLine3d(const Operand& a, const Operand& b) {
  const Proximity p = ComputeProximity(MakeSolid(a), MakeSolid(b));
  ShortestLine line;
  line.from = p.on_a;
  line.to = p.on_b;
  return line;
}

bool Inside3d(const Operand& subject, const Operand& object) {
  // The 300 x 300 box containment pass of DESIGN section 6: no views built.
  if (subject.kind == GeometryKind::kAabb3d &&
      object.kind == GeometryKind::kAabb3d && subject.set != nullptr &&
      object.set != nullptr && !subject.set->aabb3.is_empty() &&
      !object.set->aabb3.is_empty()) {
    return AabbInsideAabb(subject.set->aabb3, object.set->aabb3);
  }
  const Solid a = MakeSolid(subject);
  const Solid b = MakeSolid(object);
  if (!a.is_body() && !b.is_body()) return InsideConvex(*a.convex, *b.convex);
  if (a.is_body() && b.is_body()) return BodyInBody(a.body, b.body);
  // A body is inside a convex set exactly when its hull is.
  if (a.is_body()) return InsideConvex(HullOf(a.body), *b.convex);
  return ConvexInBody(*a.convex, b.body, /*strict=*/true);
}

bool Intersects3d(const Operand& a, const Operand& b) {
  if (a.kind == GeometryKind::kAabb3d && b.kind == GeometryKind::kAabb3d &&
      a.set != nullptr && b.set != nullptr && !a.set->aabb3.is_empty() &&
      !b.set->aabb3.is_empty()) {
    return AabbsIntersect(a.set->aabb3, b.set->aabb3);
  }
  return SolidsIntersect(MakeSolid(a), MakeSolid(b));
}

bool Touches3d(const Operand& a, const Operand& b) {
  const Solid sa = MakeSolid(a);
  const Solid sb = MakeSolid(b);
  return SolidsIntersect(sa, sb) && !InteriorsMeet(sa, sb);
}

bool Equals3d(const Operand& a, const Operand& b) {
  const Solid sa = MakeSolid(a);
  const Solid sb = MakeSolid(b);
  if (!sa.is_body() && !sb.is_body()) {
    return EqualsConvex(*sa.convex, *sb.convex);
  }
  if (sa.is_body() && sb.is_body() && SameBody(sa.body, sb.body)) return true;
  return Covered(sa, sb) && Covered(sb, sa);
}

}  // namespace semap::internal

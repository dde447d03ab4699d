// SPDX-License-Identifier: Apache-2.0
// The 2D half of the metric and topological tests (planar_internal.h) with
// OGC / PostGIS (GEOS) semantics, on the xy footprints of the geometry kinds.
// Points, boxes, oriented boxes and hulls are convex and go through fast
// paths without heap allocation (separating axes and closed/interior point
// tests built on Boost.Geometry's own side predicate, so the answers equal
// Boost's); the exact footprint (kFootprint2d, the union of the body's
// projected triangles, possibly concave, with holes or in several parts) goes
// through Boost.Geometry's relate and distance. Footprints are computed once
// per body mesh in the body frame (cascaded bg::union_, checked with
// bg::is_valid; when Boost throws or returns an invalid set, CGAL's exact
// union in planar_exact.cpp, and a kBadMesh error naming the operand and
// the triangles when even that does not round to a valid set) and kept in a
// thread-safe cache keyed by the shared mesh; a small per-thread cache keeps
// them mapped into world coordinates for the poses in use. This is the only
// file that includes Boost.Geometry.
#include "core/spatial/planar_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

// Boost.Geometry's overlay code gives false -Wmaybe-uninitialized positives
// (rescale factors, envelopes of Eigen points) at -O2; it is not our code.
// (GCC's warning only: clang has no such group.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/register/point.hpp>

#include "core/common/error.h"

// Vec2 (Eigen) is the Boost.Geometry point type: hull2 points and footprint
// rings are used without copies.
BOOST_GEOMETRY_REGISTER_POINT_2D(semap::Vec2, double,
                                 boost::geometry::cs::cartesian, x(), y())

namespace semap::internal {
namespace {

namespace bg = boost::geometry;

// Counter-clockwise, closed (first point repeated), as bg::correct makes them.
using Polygon = bg::model::polygon<Vec2, /*ClockWise=*/false, /*Closed=*/true>;
using MultiPolygon = bg::model::multi_polygon<Polygon>;
using Linestring = bg::model::linestring<Vec2>;
using MultiLinestring = bg::model::multi_linestring<Linestring>;
// Every 2D operand as an OGC geometry: a point, a convex polygon, lines (a
// degenerate box or footprint), or an areal footprint.
using Geom = std::variant<Vec2, Polygon, MultiLinestring, MultiPolygon>;

// A rotation whose z column and z row differ from ±e_z by at most this keeps
// the z axis: the footprint of the rotated body is then the mapped footprint
// (off by at most this times the body's extent).
constexpr double kYawOnlyTolerance = 1e-12;
// A box, oriented box or hull thinner than this times (1 + its largest
// absolute coordinate) is the segment (or point) it stands for: rotations
// through roll-pitch-yaw give cos(pi/2) = 6e-17, so a vertical wall turned by
// a quarter has an aabb2 1e-16 wide, and Boost's relate gives wrong answers
// for such slivers.
constexpr double kFlatTolerance = 1e-12;
// Slots of the per-thread cache of footprints mapped into world coordinates.
constexpr size_t kWorldCacheSlots = 64;
// The body-frame cache is pruned of dead meshes when it reaches this size
// (then twice its live size).
constexpr size_t kMinPruneSize = 64;

// Boost's orientation predicate: > 0 when p is left of a->b, 0 on the line.
// Boost calls it 0 when |det| <= eps * max(1, |differences|) after permuting
// the points; a determinant far above both that threshold and its own
// rounding error (well below 16 eps M^2) has Boost's sign, so only the
// near-collinear cases pay for Boost's permuted computation.
int Side(const Vec2& a, const Vec2& b, const Vec2& p) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double px = p.x() - a.x(), py = p.y() - a.y();
  const double det = dx * py - dy * px;
  const double m = std::max({std::abs(dx), std::abs(dy), std::abs(px),
                             std::abs(py), 1.0});
  constexpr double kFilter = 64.0 * std::numeric_limits<double>::epsilon();
  if (std::abs(det) > kFilter * m * m) return det > 0.0 ? 1 : -1;
  return bg::strategy::side::side_by_triangle<>::apply(a, b, p);
}

struct Box2 {
  Vec2 min = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 max = Vec2::Constant(-std::numeric_limits<double>::infinity());
  void Extend(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool Disjoint(const Box2& o) const {
    return (max.array() < o.min.array()).any() ||
           (o.max.array() < min.array()).any();
  }
  bool InsideOf(const Box2& o) const {
    return (min.array() >= o.min.array()).all() &&
           (max.array() <= o.max.array()).all();
  }
};

// ---------------------------------------------------------------------------
// Footprints.

// The exact footprint of a body: dim 2 (area), 1 (lines: every triangle is
// vertical) or 0 (a single point).
struct Footprint {
  int dim = 2;
  Geom geom;
  Box2 box;
  std::vector<Vec2> vertices;  // every vertex, for the maximum distance
};

void CollectVertices(Footprint* fp) {
  fp->vertices.clear();
  fp->box = Box2();
  std::visit(
      [&](const auto& g) {
        bg::for_each_point(g, [&](const Vec2& p) {
          fp->vertices.push_back(p);
          fp->box.Extend(p);
        });
      },
      fp->geom);
}

// Removes vertices that lie exactly (by Boost's side) on the segment between
// their neighbours; the set stays the same, later tests get cheaper.
void RemoveCollinear(Polygon::ring_type* ring) {
  bool changed = true;
  while (changed && ring->size() > 4) {
    changed = false;
    const size_t n = ring->size() - 1;  // without the closing point
    for (size_t i = 0; i < n && n > 3; ++i) {
      const Vec2& prev = (*ring)[(i + n - 1) % n];
      const Vec2& cur = (*ring)[i];
      const Vec2& next = (*ring)[(i + 1) % n];
      if (Side(prev, next, cur) == 0 && (cur - prev).dot(next - cur) > 0.0) {
        ring->erase(ring->begin() + static_cast<std::ptrdiff_t>(i));
        if (i == 0) ring->back() = ring->front();
        changed = true;
        break;
      }
    }
  }
}

// Footprint of a mesh with no triangle of non-zero projected area: the
// projected edges, noded at the projected vertices and deduplicated, as a
// multi-linestring (a single point when everything projects to one point).
Footprint LinearFootprint(const std::vector<Vec2>& xy,
                          const std::vector<std::array<uint32_t, 3>>& tris) {
  std::vector<std::pair<Vec2, Vec2>> edges;
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      const Vec2& a = xy[t[k]];
      const Vec2& b = xy[t[(k + 1) % 3]];
      if (a != b) edges.emplace_back(a, b);
    }
  }
  Footprint fp;
  if (edges.empty()) {
    fp.dim = 0;
    fp.geom = xy[tris.front()[0]];
    CollectVertices(&fp);
    return fp;
  }
  auto less = [](const Vec2& p, const Vec2& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  };
  std::vector<Vec2> nodes;
  for (const auto& e : edges) {
    nodes.push_back(e.first);
    nodes.push_back(e.second);
  }
  std::sort(nodes.begin(), nodes.end(), less);
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<std::pair<Vec2, Vec2>> pieces;
  for (auto [a, b] : edges) {
    if (less(b, a)) std::swap(a, b);
    std::vector<Vec2> on = {a, b};
    for (const Vec2& p : nodes) {
      if (less(a, p) && less(p, b) && Side(a, b, p) == 0) on.push_back(p);
    }
    std::sort(on.begin(), on.end(), less);
    for (size_t i = 0; i + 1 < on.size(); ++i) {
      pieces.emplace_back(on[i], on[i + 1]);
    }
  }
  std::sort(pieces.begin(), pieces.end(), [&](const auto& p, const auto& q) {
    if (p.first != q.first) return less(p.first, q.first);
    return less(p.second, q.second);
  });
  pieces.erase(std::unique(pieces.begin(), pieces.end()), pieces.end());
  MultiLinestring lines;
  for (const auto& [a, b] : pieces) lines.push_back(Linestring{a, b});
  fp.dim = 1;
  fp.geom = std::move(lines);
  CollectVertices(&fp);
  return fp;
}

// True when every directed edge appears once and its reverse once: a closed,
// consistently oriented mesh. Its footprint is then covered by the triangles
// that face up (projected counter-clockwise) alone.
bool IsClosedOriented(const std::vector<std::array<uint32_t, 3>>& tris) {
  std::unordered_map<uint64_t, int> count;
  count.reserve(3 * tris.size());
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;
      if (++count[(a << 32) | b] > 1) return false;
    }
  }
  for (const auto& [key, n] : count) {
    const uint64_t rev = (key << 32) | (key >> 32);
    if (count.find(rev) == count.end()) return false;
  }
  return true;
}

// Projected triangles with less than this area (relative to the squared
// extent) are dropped from footprints.
constexpr double kSliverArea = 1e-12;

using TrianglePart = std::array<Vec2, 3>;

// Boost.Geometry's cascaded union, neighbours first (the parts come sorted
// by their lowest vertex); nullopt when Boost throws or its result is not
// valid (Boost 1.74 can return overlapping or empty polygons for nearly
// degenerate input without an error).
std::optional<MultiPolygon> BoostUnion(const std::vector<TrianglePart>& parts) {
  std::vector<MultiPolygon> level;
  level.reserve(parts.size());
  for (const auto& p : parts) {
    Polygon poly;
    poly.outer() = {p[0], p[1], p[2], p[0]};
    level.push_back(MultiPolygon{std::move(poly)});
  }
  try {
    while (level.size() > 1) {
      std::vector<MultiPolygon> next;
      next.reserve((level.size() + 1) / 2);
      for (size_t i = 0; i + 1 < level.size(); i += 2) {
        MultiPolygon u;
        bg::union_(level[i], level[i + 1], u);
        next.push_back(std::move(u));
      }
      if (level.size() % 2 == 1) next.push_back(std::move(level.back()));
      level = std::move(next);
    }
  } catch (const std::exception&) {
    return std::nullopt;  // the exact union below answers instead
  }
  if (level.empty() || level.front().empty() || !bg::is_valid(level.front())) {
    return std::nullopt;
  }
  return std::move(level.front());
}

MultiPolygon ToBoost(const std::vector<PlanePolygon>& polygons) {
  MultiPolygon out;
  for (const PlanePolygon& rings : polygons) {
    Polygon poly;
    for (size_t r = 0; r < rings.size(); ++r) {
      Polygon::ring_type ring(rings[r].begin(), rings[r].end());
      if (!ring.empty()) ring.push_back(ring.front());
      if (r == 0) {
        poly.outer() = std::move(ring);
      } else {
        poly.inners().push_back(std::move(ring));
      }
    }
    out.push_back(std::move(poly));
  }
  bg::correct(out);
  return out;
}

std::vector<PlanePolygon> FromBoost(const MultiPolygon& area) {
  std::vector<PlanePolygon> out;
  auto open_ring = [](const Polygon::ring_type& ring) {
    PlaneRing r(ring.begin(), ring.end());
    if (r.size() > 1 && r.front() == r.back()) r.pop_back();
    return r;
  };
  for (const Polygon& poly : area) {
    PlanePolygon rings = {open_ring(poly.outer())};
    for (const auto& inner : poly.inners()) rings.push_back(open_ring(inner));
    out.push_back(std::move(rings));
  }
  return out;
}

// The first triangles with every digit, for the error message.
std::string DescribeParts(const std::vector<TrianglePart>& parts) {
  constexpr size_t kShown = 4;
  std::ostringstream os;
  os.precision(17);
  for (size_t i = 0; i < std::min(parts.size(), kShown); ++i) {
    os << (i ? ", " : "") << "((" << parts[i][0].x() << " " << parts[i][0].y()
       << ", " << parts[i][1].x() << " " << parts[i][1].y() << ", "
       << parts[i][2].x() << " " << parts[i][2].y() << "))";
  }
  if (parts.size() > kShown) os << ", ... (" << parts.size() << " in all)";
  return os.str();
}

// A rounded polygon set with vertices closer than a tolerance (1e-9 of its
// extent) to the line through their neighbours removed, if that is valid.
std::optional<MultiPolygon> SnapRounded(const MultiPolygon& u) {
  bg::model::box<Vec2> box;
  bg::envelope(u, box);
  const double extent =
      std::max(box.max_corner().x() - box.min_corner().x(),
               box.max_corner().y() - box.min_corner().y());
  if (!std::isfinite(extent) || extent <= 0) return std::nullopt;
  MultiPolygon v;
  bg::simplify(u, v, 1e-9 * extent);
  bg::correct(v);
  if (v.empty() || !bg::is_valid(v)) return std::nullopt;
  return v;
}

// The union of counter-clockwise triangles: Boost.Geometry's, or else
// CGAL's exact union rounded to doubles (kept when the rounding moved no
// vertex or Boost accepts the rounded set as valid).
MultiPolygon UnionParts(const std::vector<TrianglePart>& parts) {
  if (std::optional<MultiPolygon> u = BoostUnion(parts)) return *std::move(u);
  ExactUnion exact = ExactUnionOfTriangles(parts);
  MultiPolygon u = ToBoost(exact.polygons);
  if (exact.exact || bg::is_valid(u)) return u;
  // Rounding can leave slivers and spikes a few ulp wide (near-collinear
  // vertices of nearly parallel edges): drop vertices within 1e-9 of the
  // extent of their neighbours' line, and keep the result when it is valid.
  if (std::optional<MultiPolygon> v = SnapRounded(u)) return *std::move(v);
  throw Error(ErrorCode::kBadMesh, "",
              "the union of " + std::to_string(parts.size()) +
                  " projected triangles has no valid polygon set in double "
                  "precision (Boost.Geometry failed and CGAL's exact union "
                  "does not survive rounding); triangles " +
                  DescribeParts(parts));
}

// The union of the xy projections of the triangles, vertices already mapped.
Footprint ComputeFootprint(const std::vector<Vec3>& vertices,
                           const std::vector<std::array<uint32_t, 3>>& tris) {
  std::vector<Vec2> xy(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) xy[i] = vertices[i].head<2>();
  const bool closed = IsClosedOriented(tris);
  // Non-degenerate projected triangles, counter-clockwise, deduplicated (the
  // floor and roof of an extruded polygon project onto the same triangles).
  std::vector<TrianglePart> parts;
  double extent = 0.0;
  for (const Vec2& p : xy) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  const double min_area = kSliverArea * (1.0 + extent) * (1.0 + extent);
  for (const auto& t : tris) {
    std::array<Vec2, 3> p = {xy[t[0]], xy[t[1]], xy[t[2]]};
    const int side = Side(p[0], p[1], p[2]);
    if (side == 0) continue;  // vertical: its edges lie on other faces
    // Near-vertical faces of tilted bodies project to slivers that only
    // add rounding noise (and make Boost's overlay fail); their area is
    // covered by the neighbouring faces up to that noise.
    const double area2 =
        std::abs((p[1] - p[0]).x() * (p[2] - p[0]).y() -
                 (p[1] - p[0]).y() * (p[2] - p[0]).x());
    if (area2 < min_area) continue;
    if (side < 0) {
      if (closed) continue;  // faces down; the faces above cover it
      std::swap(p[1], p[2]);
    }
    std::rotate(p.begin(),
                std::min_element(p.begin(), p.end(),
                                 [](const Vec2& a, const Vec2& b) {
                                   return a.x() < b.x() ||
                                          (a.x() == b.x() && a.y() < b.y());
                                 }),
                p.end());
    parts.push_back(p);
  }
  if (parts.empty()) return LinearFootprint(xy, tris);
  auto key_less = [](const std::array<Vec2, 3>& a,
                     const std::array<Vec2, 3>& b) {
    return std::lexicographical_compare(
        a.begin(), a.end(), b.begin(), b.end(),
        [](const Vec2& p, const Vec2& q) {
          return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
        });
  };
  std::sort(parts.begin(), parts.end(), key_less);
  parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
  MultiPolygon area = UnionParts(parts);
  for (Polygon& poly : area) {
    RemoveCollinear(&poly.outer());
    for (auto& inner : poly.inners()) RemoveCollinear(&inner);
  }
  bg::correct(area);
  Footprint fp;
  fp.dim = 2;
  fp.geom = std::move(area);
  CollectVertices(&fp);
  return fp;
}

// The footprint under a planar rigid map p -> A p + t (A orthogonal; a
// reflection reverses the rings, which correct() repairs).
Footprint MapFootprint(const Footprint& in, const Eigen::Matrix2d& A,
                       const Vec2& t) {
  Footprint out;
  out.dim = in.dim;
  out.geom = in.geom;
  std::visit(
      [&](auto& g) {
        bg::for_each_point(g, [&](Vec2& p) { p = A * p + t; });
        if constexpr (std::is_same_v<std::decay_t<decltype(g)>,
                                     MultiPolygon>) {
          bg::correct(g);
        }
      },
      out.geom);
  CollectVertices(&out);
  return out;
}

// Body-frame footprints, one per live mesh (shared by every instance).
class FootprintCache {
 public:
  std::shared_ptr<const Footprint> Get(
      const std::shared_ptr<const TriangleMesh>& mesh) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = map_.find(mesh.get());
      if (it != map_.end() && SameOwner(it->second.owner, mesh)) {
        return it->second.footprint;
      }
    }
    // Computed outside the lock; a concurrent computation of the same mesh
    // gives the same footprint, the first one stored wins.
    auto fp = std::make_shared<const Footprint>(
        ComputeFootprint(mesh->vertices, mesh->triangles));
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = map_.find(mesh.get());
    if (it != map_.end() && SameOwner(it->second.owner, mesh)) {
      return it->second.footprint;
    }
    if (map_.size() >= prune_at_) {
      std::erase_if(map_, [](const auto& kv) { return kv.second.owner.expired(); });
      prune_at_ = std::max(kMinPruneSize, 2 * map_.size());
    }
    map_[mesh.get()] = Entry{mesh, fp};
    return fp;
  }

  static bool SameOwner(const std::weak_ptr<const TriangleMesh>& w,
                        const std::shared_ptr<const TriangleMesh>& s) {
    // The weak reference keeps the control block alive, so an equal owner is
    // the same mesh, never a new one at a reused address.
    return !w.owner_before(s) && !s.owner_before(w);
  }

 private:
  struct Entry {
    std::weak_ptr<const TriangleMesh> owner;
    std::shared_ptr<const Footprint> footprint;
  };
  std::mutex mutex_;
  std::unordered_map<const TriangleMesh*, Entry> map_;
  size_t prune_at_ = kMinPruneSize;
};

FootprintCache& BodyCache() {
  static FootprintCache* cache = new FootprintCache();  // never destroyed
  return *cache;
}

bool KeepsZAxis(const Mat3& R) {
  return std::abs(R(0, 2)) <= kYawOnlyTolerance &&
         std::abs(R(1, 2)) <= kYawOnlyTolerance &&
         std::abs(R(2, 0)) <= kYawOnlyTolerance &&
         std::abs(R(2, 1)) <= kYawOnlyTolerance;
}

// The footprint of *set.body mapped through set.X_body, uncached.
// @throws Error kBadMesh when its triangles have no valid union.
std::shared_ptr<const Footprint> FootprintInFrame(const GeometrySet& set) {
  std::shared_ptr<const Footprint> fp;
  const Mat3 R = set.X_body.linear();
  if (KeepsZAxis(R)) {
    std::shared_ptr<const Footprint> local = BodyCache().Get(set.body);
    const Eigen::Matrix2d A = R.topLeftCorner<2, 2>();
    const Vec2 t = set.X_body.translation().head<2>();
    if (A == Eigen::Matrix2d::Identity() && t == Vec2::Zero()) {
      fp = std::move(local);
    } else {
      fp = std::make_shared<const Footprint>(MapFootprint(*local, A, t));
    }
  } else {
    std::vector<Vec3> mapped(set.body->vertices.size());
    for (size_t i = 0; i < mapped.size(); ++i) {
      mapped[i] = set.X_body * set.body->vertices[i];
    }
    fp = std::make_shared<const Footprint>(
        ComputeFootprint(mapped, set.body->triangles));
  }
  return fp;
}

// The footprint of *set.body mapped through set.X_body. When X_body keeps the
// z axis the body-frame footprint is mapped; otherwise (a tilted body) it is
// computed from the mapped triangles. Either way the result is kept in a
// per-thread cache keyed by (mesh, X_body).
std::shared_ptr<const Footprint> WorldFootprint(const GeometrySet& set,
                                                const std::string& name) {
  if (set.body == nullptr || set.body->triangles.empty()) {
    throw Error(ErrorCode::kBadValue, name,
                "footprint2d needs a body mesh with triangles, and " +
                    (name.empty() ? std::string("the operand") : name) +
                    " has " +
                    (set.body == nullptr ? std::string("no body")
                                         : std::string("none")));
  }
  const Eigen::Matrix<double, 3, 4> X = set.X_body.matrix().topRows<3>();
  struct Slot {
    std::weak_ptr<const TriangleMesh> owner;
    Eigen::Matrix<double, 3, 4> X;
    std::shared_ptr<const Footprint> footprint;
  };
  thread_local std::array<Slot, kWorldCacheSlots> slots;
  size_t h = std::hash<const void*>()(set.body.get());
  for (int i = 0; i < 12; ++i) {
    uint64_t bits;
    const double v = X.data()[i];
    std::memcpy(&bits, &v, sizeof bits);
    h = h * 1099511628211ull ^ bits;
  }
  Slot& slot = slots[(h ^ (h >> 29)) % kWorldCacheSlots];
  if (slot.footprint != nullptr &&
      FootprintCache::SameOwner(slot.owner, set.body) && slot.X == X) {
    return slot.footprint;
  }
  std::shared_ptr<const Footprint> fp;
  try {
    fp = FootprintInFrame(set);
  } catch (const Error& e) {
    throw Error(e.code(), name,
                "footprint2d of " +
                    (name.empty() ? std::string("the operand") : name) +
                    ": " + e.info().message);
  }
  slot = Slot{set.body, X, fp};
  return fp;
}

// ---------------------------------------------------------------------------
// Operands.

// A convex operand: 1 point (a point), 2 (a segment) or >= 3 (a convex
// polygon, counter-clockwise, no three consecutive points collinear).
struct Convex {
  std::array<Vec2, 4> local;  // storage for points, boxes, oriented boxes
  const Vec2* ext = nullptr;  // hull2 points, borrowed
  int n = 0;
  const Vec2* pts() const { return ext != nullptr ? ext : local.data(); }
  const Vec2& operator[](int i) const { return pts()[i]; }
  int dim() const { return n >= 3 ? 2 : n - 1; }
};

struct Prepared {
  bool convex = true;
  Convex c;
  std::shared_ptr<const Footprint> fp;
  Box2 box;
  int dim() const { return convex ? c.dim() : fp->dim; }
};

double FlatTolerance(const Vec2& abs_coords) {
  return kFlatTolerance * (1.0 + abs_coords.maxCoeff());
}

// A hull whose points all lie within the flatness tolerance of the line
// through its two extreme points becomes that segment.
void SnapFlatHull(Convex* c) {
  Box2 box;
  for (int i = 0; i < c->n; ++i) box.Extend((*c)[i]);
  const Vec2 ext = box.max - box.min;
  const int axis = ext.x() >= ext.y() ? 0 : 1;
  int lo = 0, hi = 0;
  for (int i = 1; i < c->n; ++i) {
    if ((*c)[i][axis] < (*c)[lo][axis]) lo = i;
    if ((*c)[i][axis] > (*c)[hi][axis]) hi = i;
  }
  const Vec2 a = (*c)[lo], b = (*c)[hi];
  const Vec2 d = b - a;
  const double len = d.norm();
  const double tol =
      FlatTolerance(box.min.cwiseAbs().cwiseMax(box.max.cwiseAbs()));
  for (int i = 0; i < c->n; ++i) {
    const Vec2 e = (*c)[i] - a;
    if (std::abs(d.x() * e.y() - d.y() * e.x()) > tol * len) return;
  }
  c->ext = nullptr;
  c->local[0] = a;
  c->local[1] = b;
  c->n = a == b ? 1 : 2;
}

[[noreturn]] void ThrowEmpty(const Operand& op, const char* what) {
  throw Error(ErrorCode::kBadValue, op.name,
              std::string(ToString(op.kind)) + " of " +
                  (op.name.empty() ? std::string("the operand") : op.name) +
                  " is empty (" + what + ")");
}

Prepared Prepare(const Operand& op) {
  if (op.set == nullptr) {
    throw Error(ErrorCode::kBadValue, op.name,
                "2D operand " + op.name + " has no geometry set");
  }
  const GeometrySet& set = *op.set;
  Prepared p;
  Convex& c = p.c;
  switch (op.kind) {
    case GeometryKind::kPosition2d:
      c.local[0] = set.position.head<2>();
      c.n = 1;
      break;
    case GeometryKind::kAabb2d: {
      const Aabb2& b = set.aabb2;
      if (b.is_empty() || !b.min.allFinite() || !b.max.allFinite()) {
        ThrowEmpty(op, "no box");
      }
      const double tol = FlatTolerance(b.min.cwiseAbs().cwiseMax(b.max.cwiseAbs()));
      const bool wx = b.max.x() - b.min.x() > tol;
      const bool wy = b.max.y() - b.min.y() > tol;
      if (wx && wy) {
        c.local = {b.min, Vec2(b.max.x(), b.min.y()), b.max,
                   Vec2(b.min.x(), b.max.y())};
        c.n = 4;
      } else if (wx || wy) {
        // Collapsed onto the box's min side.
        c.local[0] = b.min;
        c.local[1] = wx ? Vec2(b.max.x(), b.min.y()) : Vec2(b.min.x(), b.max.y());
        c.n = 2;
      } else {
        c.local[0] = b.min;
        c.n = 1;
      }
      break;
    }
    case GeometryKind::kObb2d: {
      const Obb2& o = set.obb2;
      const double tol = 0.5 * FlatTolerance(o.center.cwiseAbs() +
                                             o.half_extents.cwiseAbs());
      const bool wx = o.half_extents.x() > tol, wy = o.half_extents.y() > tol;
      if (wx && wy) {
        c.local = o.Corners();
        c.n = 4;
      } else if (wx || wy) {
        const Vec2 d = wx ? Vec2(o.axes.col(0) * o.half_extents.x())
                          : Vec2(o.axes.col(1) * o.half_extents.y());
        c.local[0] = o.center - d;
        c.local[1] = o.center + d;
        c.n = c.local[0] == c.local[1] ? 1 : 2;
      } else {
        c.local[0] = o.center;
        c.n = 1;
      }
      break;
    }
    case GeometryKind::kHull2d:
      if (set.hull2.points.empty()) ThrowEmpty(op, "no hull points");
      c.ext = set.hull2.points.data();
      c.n = static_cast<int>(set.hull2.points.size());
      if (c.n >= 3) SnapFlatHull(&c);
      break;
    case GeometryKind::kFootprint2d:
      p.convex = false;
      p.fp = WorldFootprint(set, op.name);
      p.box = p.fp->box;
      return p;
    default:
      throw Error(ErrorCode::kBadValue, op.name,
                  std::string("not a 2D geometry kind: ") + ToString(op.kind));
  }
  for (int i = 0; i < c.n; ++i) {
    if (!c[i].allFinite()) ThrowEmpty(op, "not finite");
    p.box.Extend(c[i]);
  }
  return p;
}

// ---------------------------------------------------------------------------
// Convex fast paths. Closed point sets; "interior" is the DE-9IM interior
// (the relative interior of a segment, a point itself).

bool LexLess(const Vec2& a, const Vec2& b) {
  return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
}

bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return Side(a, b, p) == 0 && p.x() >= std::min(a.x(), b.x()) &&
         p.x() <= std::max(a.x(), b.x()) && p.y() >= std::min(a.y(), b.y()) &&
         p.y() <= std::max(a.y(), b.y());
}

bool ClosedContains(const Convex& c, const Vec2& p) {
  if (c.n == 1) return p == c[0];
  if (c.n == 2) return OnSegment(c[0], c[1], p);
  for (int i = 0; i < c.n; ++i) {
    if (Side(c[i], c[(i + 1) % c.n], p) < 0) return false;
  }
  return true;
}

bool InteriorContains(const Convex& c, const Vec2& p) {
  if (c.n == 1) return p == c[0];
  if (c.n == 2) return p != c[0] && p != c[1] && OnSegment(c[0], c[1], p);
  for (int i = 0; i < c.n; ++i) {
    if (Side(c[i], c[(i + 1) % c.n], p) <= 0) return false;
  }
  return true;
}

// Some edge line of `a` (a polygon) has all of `b` strictly (strict) or
// weakly (!strict) on its outer side.
bool SeparatedByEdgeOf(const Convex& a, const Convex& b, bool strict) {
  for (int i = 0; i < a.n; ++i) {
    const Vec2& p = a[i];
    const Vec2& q = a[(i + 1) % a.n];
    bool all = true;
    for (int j = 0; j < b.n && all; ++j) {
      const int s = Side(p, q, b[j]);
      all = strict ? s < 0 : s <= 0;
    }
    if (all) return true;
  }
  return false;
}

// All of `b` strictly (or weakly) on one side of the line of segment `s`.
bool SeparatedBySegmentLine(const Convex& s, const Convex& b, bool strict) {
  bool left = true, right = true;
  for (int j = 0; j < b.n; ++j) {
    const int side = Side(s[0], s[1], b[j]);
    left = left && (strict ? side > 0 : side >= 0);
    right = right && (strict ? side < 0 : side <= 0);
  }
  return left || right;
}

// Sides of the four endpoints against the other segment.
struct SegSides {
  int s1, s2, s3, s4;
  bool collinear() const { return s1 == 0 && s2 == 0 && s3 == 0 && s4 == 0; }
};
SegSides SidesOf(const Convex& a, const Convex& b) {
  return {Side(a[0], a[1], b[0]), Side(a[0], a[1], b[1]),
          Side(b[0], b[1], a[0]), Side(b[0], b[1], a[1])};
}

// Collinear segments as lexicographic intervals.
std::pair<Vec2, Vec2> Sorted(const Convex& s) {
  return LexLess(s[0], s[1]) ? std::pair(s[0], s[1]) : std::pair(s[1], s[0]);
}

bool ConvexIntersects(const Convex& a, const Convex& b) {
  if (a.n == 1) return ClosedContains(b, a[0]);
  if (b.n == 1) return ClosedContains(a, b[0]);
  if (a.n == 2 && b.n == 2) {
    const SegSides s = SidesOf(a, b);
    if (s.collinear()) {
      const auto [alo, ahi] = Sorted(a);
      const auto [blo, bhi] = Sorted(b);
      return !LexLess(ahi, blo) && !LexLess(bhi, alo);
    }
    return s.s1 * s.s2 <= 0 && s.s3 * s.s4 <= 0;
  }
  if (a.n == 2) {
    return !SeparatedBySegmentLine(a, b, true) &&
           !SeparatedByEdgeOf(b, a, true);
  }
  if (b.n == 2) {
    return !SeparatedBySegmentLine(b, a, true) &&
           !SeparatedByEdgeOf(a, b, true);
  }
  return !SeparatedByEdgeOf(a, b, true) && !SeparatedByEdgeOf(b, a, true);
}

// interior(a) ∩ interior(b) ≠ ∅, given that a and b intersect.
bool InteriorsMeet(const Convex& a, const Convex& b) {
  if (a.n == 1) return InteriorContains(b, a[0]);
  if (b.n == 1) return InteriorContains(a, b[0]);
  if (a.n == 2 && b.n == 2) {
    const SegSides s = SidesOf(a, b);
    if (s.collinear()) {
      const auto [alo, ahi] = Sorted(a);
      const auto [blo, bhi] = Sorted(b);
      return LexLess(blo, ahi) && LexLess(alo, bhi);  // overlap has length
    }
    return s.s1 * s.s2 < 0 && s.s3 * s.s4 < 0;  // proper crossing
  }
  if (a.n == 2) {
    return !SeparatedBySegmentLine(a, b, false) &&
           !SeparatedByEdgeOf(b, a, false);
  }
  if (b.n == 2) {
    return !SeparatedBySegmentLine(b, a, false) &&
           !SeparatedByEdgeOf(a, b, false);
  }
  return !SeparatedByEdgeOf(a, b, false) && !SeparatedByEdgeOf(b, a, false);
}

bool ConvexWithin(const Convex& a, const Convex& b) {
  if (a.dim() > b.dim()) return false;
  if (a.n == 1) return InteriorContains(b, a[0]);
  for (int i = 0; i < a.n; ++i) {
    if (!ClosedContains(b, a[i])) return false;
  }
  if (a.n == 2 && b.n >= 3) {
    // A segment on one edge line lies in the boundary only.
    for (int i = 0; i < b.n; ++i) {
      const Vec2& p = b[i];
      const Vec2& q = b[(i + 1) % b.n];
      if (Side(p, q, a[0]) == 0 && Side(p, q, a[1]) == 0) return false;
    }
  }
  return true;
}

bool ConvexEquals(const Convex& a, const Convex& b) {
  if (a.dim() != b.dim()) return false;
  for (int i = 0; i < a.n; ++i) {
    if (!ClosedContains(b, a[i])) return false;
  }
  for (int i = 0; i < b.n; ++i) {
    if (!ClosedContains(a, b[i])) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// Vertices and edges of any operand, for distances and the shortest line.

template <typename F>
void ForEachVertex(const Prepared& p, F&& f) {
  if (p.convex) {
    for (int i = 0; i < p.c.n; ++i) f(p.c[i]);
  } else {
    for (const Vec2& v : p.fp->vertices) f(v);
  }
}

template <typename Range, typename F>
void ForEachChainSegment(const Range& r, F& f) {
  for (size_t i = 0; i + 1 < r.size(); ++i) f(r[i], r[i + 1]);
}

template <typename F>
void ForEachSegment(const Prepared& p, F&& f) {
  if (p.convex) {
    const Convex& c = p.c;
    if (c.n == 2) f(c[0], c[1]);
    if (c.n >= 3) {
      for (int i = 0; i < c.n; ++i) f(c[i], c[(i + 1) % c.n]);
    }
    return;
  }
  std::visit(
      [&](const auto& g) {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, MultiPolygon>) {
          for (const Polygon& poly : g) {
            ForEachChainSegment(poly.outer(), f);
            for (const auto& in : poly.inners()) ForEachChainSegment(in, f);
          }
        } else if constexpr (std::is_same_v<G, MultiLinestring>) {
          for (const Linestring& l : g) ForEachChainSegment(l, f);
        } else if constexpr (std::is_same_v<G, Polygon>) {
          ForEachChainSegment(g.outer(), f);
        }
      },
      p.fp->geom);
}

// Closest point to p on segment [a, b].
Vec2 ClosestOnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 == 0.0) return a;
  const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
  return a + t * d;
}

// Closest pair between the boundaries/vertices of two disjoint operands:
// attained between a vertex of one and an edge (or vertex) of the other.
std::pair<Vec2, Vec2> ClosestPair(const Prepared& a, const Prepared& b) {
  double best = std::numeric_limits<double>::infinity();
  std::pair<Vec2, Vec2> out;
  auto consider = [&](const Vec2& pa, const Vec2& pb) {
    const double d = (pa - pb).squaredNorm();
    if (d < best) {
      best = d;
      out = {pa, pb};
    }
  };
  ForEachVertex(a, [&](const Vec2& va) {
    bool any = false;
    ForEachSegment(b, [&](const Vec2& s, const Vec2& t) {
      any = true;
      consider(va, ClosestOnSegment(s, t, va));
    });
    if (!any) ForEachVertex(b, [&](const Vec2& vb) { consider(va, vb); });
  });
  ForEachVertex(b, [&](const Vec2& vb) {
    ForEachSegment(a, [&](const Vec2& s, const Vec2& t) {
      consider(ClosestOnSegment(s, t, vb), vb);
    });
  });
  return out;
}

// ---------------------------------------------------------------------------
// The Boost.Geometry path (footprints and DE-9IM matrices).

struct BoostView {
  Geom local;
  const Geom* g = nullptr;
};

void MakeBoostView(const Prepared& p, BoostView* v) {
  if (!p.convex) {
    v->g = &p.fp->geom;
    return;
  }
  const Convex& c = p.c;
  if (c.n == 1) {
    v->local = c[0];
  } else if (c.n == 2) {
    v->local = MultiLinestring{Linestring{c[0], c[1]}};
  } else {
    Polygon poly;
    poly.outer().assign(c.pts(), c.pts() + c.n);
    poly.outer().push_back(c[0]);
    v->local = std::move(poly);
  }
  v->g = &v->local;
}

// DE-9IM masks (OGC, as PostGIS's ST_Within and friends define them).
const bg::de9im::mask& WithinMask() {
  static const bg::de9im::mask m("T*F**F***");
  return m;
}
const bg::de9im::mask& DisjointMask() {
  static const bg::de9im::mask m("FF*FF****");
  return m;
}
const bg::de9im::mask& EqualsMask() {
  static const bg::de9im::mask m("T*F**FFF*");
  return m;
}

bool BoostRelate(const Prepared& a, const Prepared& b,
                 const bg::de9im::mask& mask) {
  BoostView va, vb;
  MakeBoostView(a, &va);
  MakeBoostView(b, &vb);
  return std::visit(
      [&](const auto& ga, const auto& gb) { return bg::relate(ga, gb, mask); },
      *va.g, *vb.g);
}

std::string BoostMatrix(const Prepared& a, const Prepared& b) {
  BoostView va, vb;
  MakeBoostView(a, &va);
  MakeBoostView(b, &vb);
  return std::visit(
      [&](const auto& ga, const auto& gb) {
        return bg::relation(ga, gb).str();
      },
      *va.g, *vb.g);
}

double BoostDistance(const Prepared& a, const Prepared& b) {
  BoostView va, vb;
  MakeBoostView(a, &va);
  MakeBoostView(b, &vb);
  return std::visit(
      [&](const auto& ga, const auto& gb) {
        return static_cast<double>(bg::distance(ga, gb));
      },
      *va.g, *vb.g);
}

bool IntersectsPrepared(const Prepared& a, const Prepared& b) {
  if (a.box.Disjoint(b.box)) return false;
  if (a.convex && b.convex) return ConvexIntersects(a.c, b.c);
  return !BoostRelate(a, b, DisjointMask());
}

// A point of a ∩ b, given that they intersect.
Vec2 CommonPoint(const Prepared& a, const Prepared& b) {
  BoostView va, vb;
  MakeBoostView(a, &va);
  MakeBoostView(b, &vb);
  auto covered = [](const Vec2& p, const Geom& g) {
    return std::visit([&](const auto& x) { return bg::covered_by(p, x); }, g);
  };
  std::optional<Vec2> found;
  ForEachVertex(a, [&](const Vec2& p) {
    if (!found && covered(p, *vb.g)) found = p;
  });
  if (found) return *found;
  ForEachVertex(b, [&](const Vec2& p) {
    if (!found && covered(p, *va.g)) found = p;
  });
  if (found) return *found;
  // Boundaries cross: the first proper crossing of two edges.
  ForEachSegment(a, [&](const Vec2& p, const Vec2& q) {
    ForEachSegment(b, [&](const Vec2& r, const Vec2& s) {
      if (found) return;
      const Vec2 d1 = q - p, d2 = s - r;
      const double den = d1.x() * d2.y() - d1.y() * d2.x();
      if (den == 0.0) return;
      const double t = ((r - p).x() * d2.y() - (r - p).y() * d2.x()) / den;
      const double u = ((r - p).x() * d1.y() - (r - p).y() * d1.x()) / den;
      if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) found = p + t * d1;
    });
  });
  // Unreachable for intersecting operands; the nearest vertices otherwise.
  return found ? *found : ClosestPair(a, b).first;
}

}  // namespace

std::vector<PlanePolygon> UnionOfTriangles(
    const std::vector<std::array<Vec2, 3>>& triangles) {
  std::vector<TrianglePart> parts;
  for (TrianglePart t : triangles) {
    // The plain determinant, not Boost's side (which calls triangles a few
    // ulp wide collinear).
    const Vec2 u = t[1] - t[0], w = t[2] - t[0];
    const double det = u.x() * w.y() - u.y() * w.x();
    if (det == 0.0) continue;
    if (det < 0.0) std::swap(t[1], t[2]);
    parts.push_back(t);
  }
  if (parts.empty()) return {};
  return FromBoost(UnionParts(parts));
}

double MinDistance2d(const Operand& a, const Operand& b) {
  const Prepared pa = Prepare(a), pb = Prepare(b);
  if (pa.convex && pb.convex) {
    if (!pa.box.Disjoint(pb.box) && ConvexIntersects(pa.c, pb.c)) return 0.0;
    const auto [p, q] = ClosestPair(pa, pb);
    return (p - q).norm();
  }
  return BoostDistance(pa, pb);
}

double MaxDistance2d(const Operand& a, const Operand& b) {
  // Attained at a vertex pair, for convex and concave polygons and lines.
  const Prepared pa = Prepare(a), pb = Prepare(b);
  double best = 0.0;
  ForEachVertex(pa, [&](const Vec2& p) {
    ForEachVertex(pb, [&](const Vec2& q) {
      best = std::max(best, (p - q).squaredNorm());
    });
  });
  return std::sqrt(best);
}

ShortestLine ShortestLine2d(const Operand& a, const Operand& b) {
  const Prepared pa = Prepare(a), pb = Prepare(b);
  ShortestLine line;
  if (IntersectsPrepared(pa, pb)) {
    const Vec2 p = CommonPoint(pa, pb);
    line.from = line.to = Vec3(p.x(), p.y(), 0.0);
    return line;
  }
  const auto [p, q] = ClosestPair(pa, pb);
  line.from = Vec3(p.x(), p.y(), 0.0);
  line.to = Vec3(q.x(), q.y(), 0.0);
  return line;
}

namespace {

// A box with area on both axes (the test Prepare uses to keep it a
// rectangle); nullptr for any other operand.
const Aabb2* BoxWithArea(const Operand& op) {
  if (op.kind != GeometryKind::kAabb2d || op.set == nullptr) return nullptr;
  const Aabb2& b = op.set->aabb2;
  if (b.is_empty() || !b.min.allFinite() || !b.max.allFinite()) return nullptr;
  const double tol = FlatTolerance(b.min.cwiseAbs().cwiseMax(b.max.cwiseAbs()));
  if (!(b.max.x() - b.min.x() > tol && b.max.y() - b.min.y() > tol)) {
    return nullptr;
  }
  return &b;
}

}  // namespace

bool Inside2d(const Operand& subject, const Operand& object) {
  // Rooms against boxes (DESIGN section 6): a rectangle with area lies
  // within another exactly when its corners do, and then their interiors
  // meet; no polygon is built.
  if (const Aabb2* s = BoxWithArea(subject)) {
    if (const Aabb2* o = BoxWithArea(object)) {
      return (s->min.array() >= o->min.array()).all() &&
             (s->max.array() <= o->max.array()).all();
    }
  }
  const Prepared a = Prepare(subject), b = Prepare(object);
  if (!a.box.InsideOf(b.box)) return false;
  if (a.convex && b.convex) return ConvexWithin(a.c, b.c);
  if (a.dim() > b.dim()) return false;
  return BoostRelate(a, b, WithinMask());
}

bool Intersects2d(const Operand& a, const Operand& b) {
  return IntersectsPrepared(Prepare(a), Prepare(b));
}

bool Touches2d(const Operand& a, const Operand& b) {
  const Prepared pa = Prepare(a), pb = Prepare(b);
  if (pa.box.Disjoint(pb.box)) return false;
  if (pa.convex && pb.convex) {
    return ConvexIntersects(pa.c, pb.c) && !InteriorsMeet(pa.c, pb.c);
  }
  if (pa.dim() == 0 && pb.dim() == 0) return false;
  const std::string m = BoostMatrix(pa, pb);
  // FT*******, F**T***** or F***T****
  return m[0] == 'F' && (m[1] != 'F' || m[3] != 'F' || m[4] != 'F');
}

bool Equals2d(const Operand& a, const Operand& b) {
  const Prepared pa = Prepare(a), pb = Prepare(b);
  if (pa.dim() != pb.dim() || pa.box.Disjoint(pb.box)) return false;
  if (pa.convex && pb.convex) return ConvexEquals(pa.c, pb.c);
  return BoostRelate(pa, pb, EqualsMask());
}

std::string Relate2dMatrix(const Operand& a, const Operand& b) {
  return BoostMatrix(Prepare(a), Prepare(b));
}

}  // namespace semap::internal

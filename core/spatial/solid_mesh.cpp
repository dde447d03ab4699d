// SPDX-License-Identifier: Apache-2.0
// Closed body meshes for the 3D tests: the per-mesh cache (FCL
// BVHModel<OBBRSS>, CGAL AABB tree with Side_of_triangle_mesh, one seed
// vertex per connected component), built once per shared body mesh in the
// body's own frame and queried through X_body; FCL distance and collision
// between a body and a convex shape or another body; exact strict-crossing
// tests between surfaces; CGAL's exact orientation predicate. This is the
// only file of core/spatial that includes FCL or CGAL.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <vector>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "core/spatial/solid_mesh_internal.h"

namespace semap::internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using SideOfMesh = CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>;
using MeshTree = SideOfMesh::AABB_tree;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

struct MeshData {
  SurfaceMesh surface;
  std::unique_ptr<MeshTree> tree;
  std::unique_ptr<SideOfMesh> side;
  std::shared_ptr<Bvh> bvh;
  std::vector<Vec3> seeds;  // body frame, one per connected component
};

namespace {

// FCL's GJK stops when the distance improves by less than this (absolute,
// metres); FCL's default of 1e-6 is too coarse to give the same distances
// as the brute-force reference.
constexpr double kFclDistanceTolerance = 1e-12;
// Expired cache entries are swept after this many insertions.
constexpr size_t kCacheSweepInterval = 64;

Point3 ToCgal(const Vec3& v) { return Point3(v.x(), v.y(), v.z()); }
Vec3 FromCgal(const Point3& p) { return Vec3(p.x(), p.y(), p.z()); }

int Find(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return static_cast<int>(i);
}

// Welds identical vertices, then tries to build a closed CGAL surface;
// returns nullptr when the mesh is open, non-manifold or inconsistently
// oriented.
std::shared_ptr<const MeshData> BuildMeshData(const TriangleMesh& mesh) {
  auto data = std::make_shared<MeshData>();
  std::map<std::array<double, 3>, uint32_t> index;
  std::vector<uint32_t> weld(mesh.vertices.size());
  std::vector<Vec3> verts;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    auto [it, inserted] = index.try_emplace(
        {v.x(), v.y(), v.z()}, static_cast<uint32_t>(verts.size()));
    if (inserted) verts.push_back(v);
    weld[i] = it->second;
  }
  std::vector<std::array<uint32_t, 3>> tris;
  for (const auto& t : mesh.triangles) {
    const std::array<uint32_t, 3> w = {weld[t[0]], weld[t[1]], weld[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    tris.push_back(w);
  }
  if (tris.size() < 4) return nullptr;
  SurfaceMesh& sm = data->surface;
  std::vector<SurfaceMesh::Vertex_index> vi;
  vi.reserve(verts.size());
  for (const Vec3& v : verts) vi.push_back(sm.add_vertex(ToCgal(v)));
  for (const auto& t : tris) {
    if (sm.add_face(vi[t[0]], vi[t[1]], vi[t[2]]) ==
        SurfaceMesh::null_face()) {
      return nullptr;
    }
  }
  if (!CGAL::is_closed(sm)) return nullptr;

  data->tree = std::make_unique<MeshTree>(faces(sm).first, faces(sm).second,
                                          sm);
  data->tree->build();
  data->tree->accelerate_distance_queries();
  // Force the lazily built search structure now, so that later queries are
  // read-only and may run concurrently.
  (void)data->tree->closest_point(ToCgal(verts[0]));
  data->side = std::make_unique<SideOfMesh>(*data->tree);

  std::vector<fcl::Vector3d> fv(verts.begin(), verts.end());
  std::vector<fcl::Triangle> ft;
  ft.reserve(tris.size());
  for (const auto& t : tris) ft.emplace_back(t[0], t[1], t[2]);
  data->bvh = std::make_shared<Bvh>();
  data->bvh->beginModel(static_cast<int>(ft.size()),
                        static_cast<int>(fv.size()));
  data->bvh->addSubModel(fv, ft);
  data->bvh->endModel();
  data->bvh->computeLocalAABB();

  std::vector<uint32_t> parent(verts.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (const auto& t : tris) {
    for (int k = 1; k < 3; ++k) {
      const int a = Find(parent, t[0]);
      const int b = Find(parent, t[k]);
      if (a != b) parent[a] = static_cast<uint32_t>(b);
    }
  }
  std::vector<bool> used(verts.size(), false);
  for (const auto& t : tris) used[t[0]] = true;
  std::vector<bool> seen(verts.size(), false);
  for (uint32_t i = 0; i < verts.size(); ++i) {
    if (!used[i]) continue;
    const int r = Find(parent, i);
    if (!seen[r]) {
      seen[r] = true;
      data->seeds.push_back(verts[i]);
    }
  }
  return data;
}

struct CacheEntry {
  std::weak_ptr<const TriangleMesh> owner;
  std::shared_ptr<const MeshData> data;  // null: the mesh is open
};

struct MeshCache {
  std::mutex mutex;
  std::unordered_map<const TriangleMesh*, CacheEntry> entries;
  size_t insertions = 0;
};

MeshCache& Cache() {
  static MeshCache* cache = new MeshCache;  // never destroyed: no order issue
  return *cache;
}

bool SameOwner(const std::weak_ptr<const TriangleMesh>& w,
               const std::shared_ptr<const TriangleMesh>& s) {
  return !w.owner_before(s) && !s.owner_before(w);
}

// A convex view as an FCL shape with its pose in world coordinates.
struct FclShape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d X = fcl::Transform3d::Identity();
};

FclShape MakeFclShape(const ConvexView& c) {
  FclShape s;
  switch (c.type()) {
    case ConvexView::Type::kPoint:
      s.geometry = std::make_shared<fcl::Boxd>(0.0, 0.0, 0.0);
      s.X.translation() = c.point();
      return s;
    case ConvexView::Type::kAabb:
      s.geometry = std::make_shared<fcl::Boxd>(c.aabb().size());
      s.X.translation() = c.aabb().center();
      return s;
    case ConvexView::Type::kObb: {
      s.geometry = std::make_shared<fcl::Boxd>(2.0 * c.obb().half_extents);
      Mat3 R = c.obb().axes;
      if (R.determinant() < 0) R.col(2) = -R.col(2);  // the box is symmetric
      s.X.linear() = R;
      s.X.translation() = c.obb().center;
      return s;
    }
    case ConvexView::Type::kHull:
      break;
  }
  const TriangleMesh& h = c.hull();
  if (c.dim() == 0) {
    s.geometry = std::make_shared<fcl::Boxd>(0.0, 0.0, 0.0);
    s.X.translation() = h.vertices[0];
    return s;
  }
  if (c.dim() == 1) {
    const Vec3 d = h.vertices[1] - h.vertices[0];
    const Vec3 z = d.normalized();
    const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 x = helper.cross(z).normalized();
    s.X.linear().col(0) = x;
    s.X.linear().col(1) = z.cross(x);
    s.X.linear().col(2) = z;
    s.X.translation() = 0.5 * (h.vertices[0] + h.vertices[1]);
    s.geometry = std::make_shared<fcl::Capsuled>(0.0, d.norm());
    return s;
  }
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>(
      h.vertices.begin(), h.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * h.triangles.size());
  for (const auto& t : h.triangles) {
    faces->push_back(3);
    for (uint32_t i : t) faces->push_back(static_cast<int>(i));
  }
  s.geometry = std::make_shared<fcl::Convexd>(
      verts, static_cast<int>(h.triangles.size()), faces);
  return s;
}

// FCL's shape-mesh queries run GJK per leaf triangle, which is slow for
// hulls of hundreds of faces; FCL's exact triangle-triangle traversal on a
// BVH of the hull's triangles is much faster. The BVH is built once per body
// mesh in the body frame (X_body^-1 applied to the first hull seen; hull3 of
// a set is the hull of its mapped body) and cached like MeshData; a hull
// without a body gets a throw-away BVH in world coordinates.
struct HullBvhEntry {
  std::weak_ptr<const TriangleMesh> owner;
  std::shared_ptr<const Bvh> bvh;
};

struct HullBvhCache {
  std::mutex mutex;
  std::unordered_map<const TriangleMesh*, HullBvhEntry> entries;
  size_t insertions = 0;
};

std::shared_ptr<const Bvh> BuildBvh(const TriangleMesh& h,
                                    const Transform& X) {
  std::vector<fcl::Vector3d> fv;
  fv.reserve(h.vertices.size());
  for (const Vec3& v : h.vertices) fv.push_back(X * v);
  std::vector<fcl::Triangle> ft;
  ft.reserve(h.triangles.size());
  for (const auto& t : h.triangles) ft.emplace_back(t[0], t[1], t[2]);
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(static_cast<int>(ft.size()), static_cast<int>(fv.size()));
  bvh->addSubModel(fv, ft);
  bvh->endModel();
  return bvh;
}

// The hull as a BVH and its pose; bvh is null for points, segments and
// boxes (FCL's box shape is fast).
struct HullBvhPose {
  std::shared_ptr<const Bvh> bvh;
  fcl::Transform3d X = fcl::Transform3d::Identity();
};

HullBvhPose HullBvh(const ConvexView& c) {
  HullBvhPose out;
  if (c.type() != ConvexView::Type::kHull || c.dim() < 2) return out;
  const GeometrySet* set = c.owner();
  if (set == nullptr || set->body == nullptr) {
    out.bvh = BuildBvh(c.hull(), Transform::Identity());
    return out;
  }
  static HullBvhCache* cache = new HullBvhCache;  // never destroyed
  const std::shared_ptr<const TriangleMesh>& body = set->body;
  out.X = set->X_body;
  {
    std::lock_guard<std::mutex> lock(cache->mutex);
    auto it = cache->entries.find(body.get());
    if (it != cache->entries.end() && SameOwner(it->second.owner, body)) {
      out.bvh = it->second.bvh;
      return out;
    }
  }
  auto bvh = BuildBvh(c.hull(), set->X_body.inverse());
  std::lock_guard<std::mutex> lock(cache->mutex);
  auto& e = cache->entries[body.get()];
  if (!SameOwner(e.owner, body)) e = HullBvhEntry{body, bvh};
  out.bvh = e.bvh;
  if (++cache->insertions % kCacheSweepInterval == 0) {
    std::erase_if(cache->entries,
                  [](const auto& x) { return x.second.owner.expired(); });
  }
  return out;
}

bool SegmentCrossesTriangle(const Point3& p, const Point3& q, const Point3& a,
                            const Point3& b, const Point3& c) {
  const auto o1 = CGAL::orientation(a, b, c, p);
  const auto o2 = CGAL::orientation(a, b, c, q);
  if (o1 == CGAL::COPLANAR || o2 == CGAL::COPLANAR || o1 == o2) return false;
  const auto s1 = CGAL::orientation(p, q, a, b);
  const auto s2 = CGAL::orientation(p, q, b, c);
  const auto s3 = CGAL::orientation(p, q, c, a);
  return s1 != CGAL::COPLANAR && s1 == s2 && s2 == s3;
}

bool TrianglesCross(const std::array<Point3, 3>& t,
                    const std::array<Point3, 3>& u) {
  for (int i = 0; i < 3; ++i) {
    if (SegmentCrossesTriangle(t[i], t[(i + 1) % 3], u[0], u[1], u[2])) {
      return true;
    }
    if (SegmentCrossesTriangle(u[i], u[(i + 1) % 3], t[0], t[1], t[2])) {
      return true;
    }
  }
  return false;
}

std::array<Point3, 3> FacePoints(const SurfaceMesh& sm,
                                 SurfaceMesh::Face_index f) {
  std::array<Point3, 3> out;
  int k = 0;
  for (auto v : vertices_around_face(sm.halfedge(f), sm)) {
    if (k < 3) out[k] = sm.point(v);
    ++k;
  }
  return out;
}

// Does triangle t (in the body frame of m) strictly cross m's surface?
bool TriangleCrossesMesh(const MeshData& m, const std::array<Point3, 3>& t) {
  std::vector<MeshTree::Primitive_id> hits;
  if (!CGAL::collinear(t[0], t[1], t[2])) {
    m.tree->all_intersected_primitives(Kernel::Triangle_3(t[0], t[1], t[2]),
                                       std::back_inserter(hits));
    for (auto f : hits) {
      if (TrianglesCross(t, FacePoints(m.surface, f))) return true;
    }
    return false;
  }
  // Degenerate (a flat box's side, a segment): its edges can still cross.
  for (int i = 0; i < 3; ++i) {
    const Point3& p = t[i];
    const Point3& q = t[(i + 1) % 3];
    if (p == q) continue;
    hits.clear();
    m.tree->all_intersected_primitives(Kernel::Segment_3(p, q),
                                       std::back_inserter(hits));
    for (auto f : hits) {
      const auto u = FacePoints(m.surface, f);
      if (SegmentCrossesTriangle(p, q, u[0], u[1], u[2])) return true;
    }
  }
  return false;
}

}  // namespace

int ExactOrientation(const Vec3& a, const Vec3& b, const Vec3& c,
                     const Vec3& d) {
  switch (CGAL::orientation(ToCgal(a), ToCgal(b), ToCgal(c), ToCgal(d))) {
    case CGAL::POSITIVE:
      return 1;
    case CGAL::NEGATIVE:
      return -1;
    default:
      return 0;
  }
}

std::shared_ptr<const MeshData> FindClosedMesh(const GeometrySet& set) {
  const std::shared_ptr<const TriangleMesh>& body = set.body;
  if (body == nullptr) return nullptr;
  MeshCache& cache = Cache();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    auto it = cache.entries.find(body.get());
    if (it != cache.entries.end() && SameOwner(it->second.owner, body)) {
      return it->second.data;
    }
  }
  std::shared_ptr<const MeshData> data = BuildMeshData(*body);
  std::lock_guard<std::mutex> lock(cache.mutex);
  auto it = cache.entries.find(body.get());
  if (it != cache.entries.end() && SameOwner(it->second.owner, body)) {
    return it->second.data;  // another thread was quicker
  }
  cache.entries[body.get()] = CacheEntry{body, data};
  if (++cache.insertions % kCacheSweepInterval == 0) {
    std::erase_if(cache.entries,
                  [](const auto& e) { return e.second.owner.expired(); });
  }
  return data;
}

Side SideOfBody(const BodyView& b, const Vec3& p_W) {
  const Vec3 p_B = b.X().inverse() * p_W;
  switch ((*b.mesh->side)(ToCgal(p_B))) {
    case CGAL::ON_BOUNDED_SIDE:
      return Side::kInside;
    case CGAL::ON_BOUNDARY:
      return Side::kBoundary;
    default:
      return Side::kOutside;
  }
}

std::vector<Vec3> ComponentSeeds(const BodyView& b) {
  std::vector<Vec3> out;
  out.reserve(b.mesh->seeds.size());
  for (const Vec3& s : b.mesh->seeds) out.push_back(b.X() * s);
  return out;
}

bool SurfacesIntersect(const BodyView& b, const ConvexView& c, Vec3* common) {
  if (c.type() == ConvexView::Type::kPoint ||
      (c.type() == ConvexView::Type::kHull && c.dim() == 0)) {
    const Vec3& p = c.vertices()[0];
    if (SideOfBody(b, p) != Side::kBoundary) return false;
    *common = p;
    return true;
  }
  fcl::CollisionRequestd request(1, true);
  fcl::CollisionResultd result;
  if (const HullBvhPose h = HullBvh(c); h.bvh != nullptr) {
    fcl::collide(b.mesh->bvh.get(), b.X(), h.bvh.get(), h.X, request,
                 result);
  } else {
    const FclShape s = MakeFclShape(c);
    fcl::collide(b.mesh->bvh.get(), b.X(), s.geometry.get(), s.X, request,
                 result);
  }
  if (!result.isCollision()) return false;
  *common = result.numContacts() > 0 ? Vec3(result.getContact(0).pos)
                                     : c.vertices()[0];
  return true;
}

bool SurfacesIntersect(const BodyView& a, const BodyView& b, Vec3* common) {
  fcl::CollisionRequestd request(1, true);
  fcl::CollisionResultd result;
  fcl::collide(a.mesh->bvh.get(), a.X(), b.mesh->bvh.get(), b.X(), request,
               result);
  if (!result.isCollision()) return false;
  *common = result.numContacts() > 0 ? Vec3(result.getContact(0).pos)
                                     : ComponentSeeds(a).front();
  return true;
}

Proximity SurfaceDistance(const BodyView& b, const Vec3& p) {
  const Transform X_BW = b.X().inverse();
  const Point3 q = b.mesh->tree->closest_point(ToCgal(X_BW * p));
  Proximity out;
  out.on_a = b.X() * FromCgal(q);
  out.on_b = p;
  out.distance = (out.on_a - p).norm();
  return out;
}

Proximity SurfaceDistance(const BodyView& b, const ConvexView& c) {
  if (c.type() == ConvexView::Type::kPoint ||
      (c.type() == ConvexView::Type::kHull && c.dim() == 0)) {
    return SurfaceDistance(b, c.vertices()[0]);
  }
  if (const HullBvhPose h = HullBvh(c); h.bvh != nullptr) {
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(b.mesh->bvh.get(), b.X(), h.bvh.get(), h.X, request,
                  result);
    Proximity out;
    out.distance = std::max(0.0, result.min_distance);
    out.on_a = result.nearest_points[0];
    out.on_b = result.nearest_points[1];
    return out;
  }
  const FclShape s = MakeFclShape(c);
  fcl::DistanceRequestd request(true);
  request.distance_tolerance = kFclDistanceTolerance;
  fcl::DistanceResultd result;
  fcl::distance(b.mesh->bvh.get(), b.X(), s.geometry.get(), s.X, request,
                result);
  Proximity out;
  out.distance = std::max(0.0, result.min_distance);
  out.on_a = result.nearest_points[0];
  out.on_b = result.nearest_points[1];
  return out;
}

Proximity SurfaceDistance(const BodyView& a, const BodyView& b) {
  fcl::DistanceRequestd request(true);
  fcl::DistanceResultd result;
  fcl::distance(a.mesh->bvh.get(), a.X(), b.mesh->bvh.get(), b.X(), request,
                result);
  Proximity out;
  out.distance = std::max(0.0, result.min_distance);
  out.on_a = result.nearest_points[0];
  out.on_b = result.nearest_points[1];
  return out;
}

bool SurfacesCross(const BodyView& b, const ConvexView& c) {
  if (c.dim() == 0) return false;
  const Transform X_BW = b.X().inverse();
  for (const auto& t : c.Triangles()) {
    const std::array<Point3, 3> tb = {ToCgal(X_BW * t[0]), ToCgal(X_BW * t[1]),
                                      ToCgal(X_BW * t[2])};
    if (TriangleCrossesMesh(*b.mesh, tb)) return true;
  }
  return false;
}

bool SurfacesCross(const BodyView& a, const BodyView& b) {
  const Transform X_BA = b.X().inverse() * a.X();
  const SurfaceMesh& sa = a.mesh->surface;
  for (auto f : faces(sa)) {
    const auto t = FacePoints(sa, f);
    const std::array<Point3, 3> tb = {ToCgal(X_BA * FromCgal(t[0])),
                                      ToCgal(X_BA * FromCgal(t[1])),
                                      ToCgal(X_BA * FromCgal(t[2]))};
    if (TriangleCrossesMesh(*b.mesh, tb)) return true;
  }
  return false;
}

}  // namespace semap::internal

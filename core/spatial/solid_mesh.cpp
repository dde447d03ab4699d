// SPDX-License-Identifier: Apache-2.0
// Body meshes for the 3D tests: the per-mesh cache (welded vertices, the
// connected components, each with its box and a seed vertex; CGAL's
// Side_of_triangle_mesh for every component that is a closed 2-manifold
// surface, the generalised winding number for the others; a CGAL AABB tree
// and an FCL BVHModel<OBBRSS> over all triangles), built once per shared
// body mesh in the body's own frame and queried through X_body; the side of
// a point with respect to the union of the components; FCL distance and
// collision between a body's surface and a convex shape or another body;
// exact strict-crossing tests between surfaces; CGAL's exact orientation
// predicate. This is the only file of core/spatial that includes FCL or CGAL.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Iso_cuboid_3.h>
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
using Triangle3 = Kernel::Triangle_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using SideOfMesh = CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>;
using MeshTree = SideOfMesh::AABB_tree;
using SoupPrimitive =
    CGAL::AABB_triangle_primitive<Kernel,
                                  std::vector<Triangle3>::const_iterator>;
using SoupTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, SoupPrimitive>>;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// One connected component of the welded triangles (body frame).
struct Component {
  Aabb3 box;
  std::vector<uint32_t> triangles;  // indices into MeshData::triangles
  Vec3 seed = Vec3::Zero();
  // Set when the component is a closed 2-manifold surface (every edge
  // shared by two consistently oriented triangles, accepted by CGAL): ray
  // parity decides its inside. Other components use the winding number.
  std::unique_ptr<SurfaceMesh> surface;
  std::unique_ptr<MeshTree> tree;
  std::unique_ptr<SideOfMesh> side;
  bool closed() const { return side != nullptr; }
};

// A box of the body frame and what is known of it: kInside when the closed
// box meets no triangle and its centre is inside (so every point of it is
// inside, away from the surface), kOutside likewise, kMixed when a triangle
// meets it (children split it across its longest side, or none
// when the budget ran out).
struct InteriorNode {
  enum class State : uint8_t { kInside, kOutside, kMixed };
  Aabb3 box;
  State state = State::kMixed;
  int32_t first_child = -1;  // the two children are adjacent
};

struct MeshData {
  std::vector<Vec3> vertices;                     // welded
  std::vector<std::array<uint32_t, 3>> triangles;  // three distinct vertices
  std::vector<uint32_t> component_of;             // per triangle
  std::vector<Component> components;
  double scale = 0.0;            // largest absolute vertex coordinate
  std::vector<Triangle3> soup;  // the triangles, same order
  std::unique_ptr<SoupTree> soup_tree;
  std::shared_ptr<Bvh> bvh;
  // Boxes known to lie inside the solid (InBodyBox), built on first use.
  mutable std::once_flag interior_once;
  mutable std::vector<InteriorNode> interior;
};

namespace {

// FCL's GJK stops when the distance improves by less than this (absolute,
// metres); FCL's default of 1e-6 is too coarse to give the same distances
// as the brute-force reference.
constexpr double kFclDistanceTolerance = 1e-12;
// The interior boxes of a body (InBodyBox): at most this many nodes and
// this depth.
constexpr size_t kInteriorNodes = 512;
constexpr int kInteriorDepth = 10;
// Where a node splits along its longest side: off the middle, so that walls
// on round coordinates (a room's inner corner at half its width) do not lie
// on a split plane, touching both children.
constexpr double kInteriorSplit = 0.46875;
// Expired cache entries are swept after this many insertions.
constexpr size_t kCacheSweepInterval = 64;
// A point on a face is inside the union when the points this far (times
// 1 + the mesh's largest coordinate) on both sides of the face are: parts
// thinner than that are not resolved.
constexpr double kProbeOffset = 1e-7;
// See InsideOwnPart.
constexpr double kOwnPartWinding = 1.25;
// Below this times the product of the vertex distances the sign of the
// solid angle's numerator (a 3x3 determinant) is decided exactly.
constexpr double kOrientFilter =
    64.0 * std::numeric_limits<double>::epsilon();

Point3 ToCgal(const Vec3& v) { return Point3(v.x(), v.y(), v.z()); }
Vec3 FromCgal(const Point3& p) { return Vec3(p.x(), p.y(), p.z()); }

bool InBox(const Aabb3& b, const Vec3& p) {
  return (p.array() >= b.min.array()).all() &&
         (p.array() <= b.max.array()).all();
}

uint32_t Find(std::vector<uint32_t>& parent, uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Welds identical vertices and drops triangles that lose a vertex to it.
void Weld(const TriangleMesh& mesh, MeshData* data) {
  std::map<std::array<double, 3>, uint32_t> index;
  std::vector<uint32_t> weld(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    auto [it, inserted] = index.try_emplace(
        {v.x(), v.y(), v.z()}, static_cast<uint32_t>(data->vertices.size()));
    if (inserted) data->vertices.push_back(v);
    weld[i] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    const std::array<uint32_t, 3> w = {weld[t[0]], weld[t[1]], weld[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    data->triangles.push_back(w);
  }
}

// Groups the triangles into components connected through shared vertices.
void SplitComponents(MeshData* data) {
  std::vector<uint32_t> parent(data->vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (const auto& t : data->triangles) {
    for (int k = 1; k < 3; ++k) {
      const uint32_t a = Find(parent, t[0]);
      const uint32_t b = Find(parent, t[k]);
      if (a != b) parent[a] = b;
    }
  }
  std::unordered_map<uint32_t, uint32_t> component_of_root;
  data->component_of.resize(data->triangles.size());
  for (uint32_t i = 0; i < data->triangles.size(); ++i) {
    const auto& t = data->triangles[i];
    const uint32_t root = Find(parent, t[0]);
    auto [it, inserted] = component_of_root.try_emplace(
        root, static_cast<uint32_t>(data->components.size()));
    if (inserted) {
      data->components.emplace_back();
      data->components.back().seed = data->vertices[t[0]];
    }
    Component& c = data->components[it->second];
    c.triangles.push_back(i);
    for (uint32_t v : t) c.box.Extend(data->vertices[v]);
    data->component_of[i] = it->second;
  }
}

// Builds CGAL's inside oracle when the component is a closed surface.
void ClassifyComponent(const MeshData& data, Component* c) {
  if (c->triangles.size() < 4) return;
  auto sm = std::make_unique<SurfaceMesh>();
  std::unordered_map<uint32_t, SurfaceMesh::Vertex_index> local;
  for (uint32_t t : c->triangles) {
    std::array<SurfaceMesh::Vertex_index, 3> vi;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = data.triangles[t][k];
      auto it = local.find(v);
      if (it == local.end()) {
        it = local.emplace(v, sm->add_vertex(ToCgal(data.vertices[v]))).first;
      }
      vi[k] = it->second;
    }
    if (sm->add_face(vi[0], vi[1], vi[2]) == SurfaceMesh::null_face()) return;
  }
  if (!CGAL::is_closed(*sm)) return;
  c->tree = std::make_unique<MeshTree>(faces(*sm).first, faces(*sm).second,
                                       *sm);
  c->tree->build();
  c->surface = std::move(sm);
  c->side = std::make_unique<SideOfMesh>(*c->tree);
}

void BuildSurfaceQueries(MeshData* data) {
  for (const Vec3& v : data->vertices) {
    data->scale = std::max(data->scale, v.cwiseAbs().maxCoeff());
  }
  data->soup.reserve(data->triangles.size());
  for (const auto& t : data->triangles) {
    data->soup.emplace_back(ToCgal(data->vertices[t[0]]),
                            ToCgal(data->vertices[t[1]]),
                            ToCgal(data->vertices[t[2]]));
  }
  data->soup_tree =
      std::make_unique<SoupTree>(data->soup.cbegin(), data->soup.cend());
  data->soup_tree->build();
  data->soup_tree->accelerate_distance_queries();
  // Force the lazily built search structure now, so that later queries are
  // read-only and may run concurrently.
  (void)data->soup_tree->closest_point(ToCgal(data->vertices[0]));

  std::vector<fcl::Vector3d> fv(data->vertices.begin(), data->vertices.end());
  std::vector<fcl::Triangle> ft;
  ft.reserve(data->triangles.size());
  for (const auto& t : data->triangles) ft.emplace_back(t[0], t[1], t[2]);
  data->bvh = std::make_shared<Bvh>();
  data->bvh->beginModel(static_cast<int>(ft.size()),
                        static_cast<int>(fv.size()));
  data->bvh->addSubModel(fv, ft);
  data->bvh->endModel();
  data->bvh->computeLocalAABB();
}

// nullptr when no triangle keeps three distinct vertices.
std::shared_ptr<const MeshData> BuildMeshData(const TriangleMesh& mesh) {
  auto data = std::make_shared<MeshData>();
  Weld(mesh, data.get());
  if (data->triangles.empty()) return nullptr;
  SplitComponents(data.get());
  for (Component& c : data->components) ClassifyComponent(*data, &c);
  BuildSurfaceQueries(data.get());
  return data;
}

// The signed solid angle triangle (u, v, w) subtends at p (Van Oosterom and
// Strackee's formula). A triangle whose plane holds p subtends nothing; that
// is decided exactly, since the formula jumps by 4 pi across the triangle.
double SolidAngle(const Vec3& u, const Vec3& v, const Vec3& w,
                  const Vec3& p) {
  const Vec3 a = u - p, b = v - p, c = w - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  double num = a.dot(b.cross(c));
  if (std::abs(num) <= kOrientFilter * la * lb * lc) {
    // det[a, b, c] = -det[v - u, w - u, p - u]
    const int side = ExactOrientation(u, v, w, p);
    if (side == 0) return 0.0;
    num = -side * std::max(std::abs(num), std::numeric_limits<double>::min());
  }
  const double den =
      la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2.0 * std::atan2(num, den);
}

// The generalised winding number of a component at p (body frame), the
// solid angle its triangles subtend over 4 pi, unsigned: 1 inside a closed
// surface, 0 outside, 1/2 on a face, fractions for open surfaces.
double WindingNumber(const MeshData& m, const Component& c, const Vec3& p) {
  double sum = 0.0;
  for (uint32_t t : c.triangles) {
    const auto& tri = m.triangles[t];
    sum += SolidAngle(m.vertices[tri[0]], m.vertices[tri[1]],
                      m.vertices[tri[2]], p);
  }
  return std::abs(sum) / (4.0 * std::numbers::pi);
}

// Strictly inside component c, for a point off c's surface.
bool InsidePart(const MeshData& m, const Component& c, const Vec3& p) {
  if (!InBox(c.box, p)) return false;  // outside its hull: winding <= 1/2
  if (c.closed()) return (*c.side)(ToCgal(p)) == CGAL::ON_BOUNDED_SIDE;
  return WindingNumber(m, c, p) > 0.5;
}

// A point q on the surface of component c (up to rounding) inside c's own
// volume: c is not a closed 2-manifold, and q on one of c's parts lies
// inside another (welded boxes that overlap). The winding number there is
// 1/2 for the part q is on plus 1 per part around it; rounding q off the
// surface moves it by at most 1/2.
bool InsideOwnPart(const MeshData& m, const Component& c, const Vec3& q) {
  return !c.closed() && InBox(c.box, q) &&
         WindingNumber(m, c, q) > kOwnPartWinding;
}

// Strictly inside some component whose surface does not pass through p.
bool InsideSomePart(const MeshData& m, const Vec3& p,
                    const std::vector<uint32_t>& through_p) {
  for (uint32_t i = 0; i < m.components.size(); ++i) {
    if (std::find(through_p.begin(), through_p.end(), i) != through_p.end()) {
      continue;
    }
    if (InsidePart(m, m.components[i], p)) return true;
  }
  return false;
}

// The components whose triangles hold p (exact); *first is one of those
// triangles.
std::vector<uint32_t> PartsThrough(const MeshData& m, const Vec3& p,
                                   size_t* first) {
  std::vector<SoupTree::Primitive_id> hits;
  m.soup_tree->all_intersected_primitives(ToCgal(p), std::back_inserter(hits));
  std::vector<uint32_t> out;
  for (auto id : hits) {
    *first = static_cast<size_t>(id - m.soup.cbegin());
    const uint32_t c = m.component_of[*first];
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  return out;
}

// p lies on triangle f (up to rounding): is the union of the components on
// both sides of f there (the shared face of two stacked parts, a wall of a
// part inside another)? Probed kProbeOffset times the mesh's scale away.
bool BothSidesInside(const MeshData& m, size_t f, const Vec3& p) {
  const auto& t = m.triangles[f];
  const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]])
                     .cross(m.vertices[t[2]] - m.vertices[t[0]])
                     .normalized();
  const double delta = kProbeOffset * (1.0 + m.scale);
  for (const Vec3& q : {Vec3(p + delta * n), Vec3(p - delta * n)}) {
    if (!InsideSomePart(m, q, {})) return false;
  }
  return true;
}

// Side of p (body frame) with respect to the union of the components.
Side SideInMesh(const MeshData& m, const Vec3& p) {
  size_t f = 0;
  const std::vector<uint32_t> through = PartsThrough(m, p, &f);
  if (InsideSomePart(m, p, through)) return Side::kInside;
  if (through.empty()) return Side::kOutside;
  return BothSidesInside(m, f, p) ? Side::kInside : Side::kBoundary;
}

// True when the triangle lies in one of the planes of box's faces.
bool InFacePlane(const Triangle3& t, const Aabb3& box) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const double c : {box.min[axis], box.max[axis]}) {
      if (t[0][axis] == c && t[1][axis] == c && t[2][axis] == c) return true;
    }
  }
  return false;
}

// The interior boxes of m: a binary split of the mesh's box while a
// triangle meets a node. Triangles in the planes of the mesh box's faces
// (a room's floor, ceiling and outer walls) are left out of that check:
// they meet a node only on its faces in those planes, so a node that no
// other triangle meets and whose centre is inside lies in the closed solid,
// and in its interior off those planes. Only for meshes whose components
// are all closed surfaces, where ray parity decides the inside exactly;
// other meshes get no nodes.
void BuildInterior(const MeshData& m) {
  for (const Component& c : m.components) {
    if (!c.closed()) return;
  }
  const Aabb3 root = ComputeAabb(m.vertices);
  if ((root.max.array() <= root.min.array()).any()) return;
  std::vector<Triangle3> walls;
  for (const Triangle3& t : m.soup) {
    if (!InFacePlane(t, root)) walls.push_back(t);
  }
  const SoupTree tree(walls.cbegin(), walls.cend());
  std::vector<InteriorNode>& nodes = m.interior;
  std::vector<int> depth;
  nodes.push_back(InteriorNode{root});
  depth.push_back(0);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Aabb3 box = nodes[i].box;
    const Kernel::Iso_cuboid_3 q(box.min.x(), box.min.y(), box.min.z(),
                                 box.max.x(), box.max.y(), box.max.z());
    if (walls.empty() || !tree.do_intersect(q)) {
      const Side s = SideInMesh(m, box.center());
      nodes[i].state = s == Side::kInside ? InteriorNode::State::kInside
                                          : InteriorNode::State::kOutside;
      continue;
    }
    if (depth[i] >= kInteriorDepth || nodes.size() + 2 > kInteriorNodes) {
      continue;
    }
    int axis = 0;
    (box.max - box.min).maxCoeff(&axis);
    const double mid =
        box.min[axis] + kInteriorSplit * (box.max[axis] - box.min[axis]);
    if (!(mid > box.min[axis] && mid < box.max[axis])) continue;
    Aabb3 lo = box, hi = box;
    lo.max[axis] = mid;
    hi.min[axis] = mid;
    nodes[i].first_child = static_cast<int32_t>(nodes.size());
    const int d = depth[i] + 1;
    nodes.push_back(InteriorNode{lo});
    nodes.push_back(InteriorNode{hi});
    depth.push_back(d);
    depth.push_back(d);
  }
}

struct CacheEntry {
  std::weak_ptr<const TriangleMesh> owner;
  std::shared_ptr<const MeshData> data;  // null: no usable triangle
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

// Where segment pq passes strictly through the inside of triangle abc, if
// it does (exact decision; the point itself is rounded).
std::optional<Vec3> SegmentCrossing(const Point3& p, const Point3& q,
                                    const Point3& a, const Point3& b,
                                    const Point3& c) {
  const auto o1 = CGAL::orientation(a, b, c, p);
  const auto o2 = CGAL::orientation(a, b, c, q);
  if (o1 == CGAL::COPLANAR || o2 == CGAL::COPLANAR || o1 == o2) {
    return std::nullopt;
  }
  const auto s1 = CGAL::orientation(p, q, a, b);
  const auto s2 = CGAL::orientation(p, q, b, c);
  const auto s3 = CGAL::orientation(p, q, c, a);
  if (s1 == CGAL::COPLANAR || s1 != s2 || s2 != s3) return std::nullopt;
  const Vec3 vp = FromCgal(p), vq = FromCgal(q), va = FromCgal(a);
  const Vec3 n = (FromCgal(b) - va).cross(FromCgal(c) - va);
  const double s = n.dot(va - vp) / n.dot(vq - vp);
  return vp + std::clamp(s, 0.0, 1.0) * (vq - vp);
}

std::array<Point3, 3> SoupPoints(const MeshData& m, size_t f) {
  return {m.soup[f].vertex(0), m.soup[f].vertex(1), m.soup[f].vertex(2)};
}

// Does a crossing at x leave the union of m's components? With `exits`
// false every crossing counts. Otherwise the crossing edge is probed on
// both sides of x: an edge of the other surface leaves when either probe
// is outside the union; an edge of m's triangle f leaves unless a probe is
// strictly inside another component (a wall inside another part).
bool Leaves(const MeshData& m, const Vec3& x, const Vec3& along,
            std::optional<size_t> f, bool exits) {
  if (!exits) return true;
  const Vec3 d = kProbeOffset * (1.0 + m.scale) * along.normalized();
  if (f) {
    const uint32_t c = m.component_of[*f];
    const std::vector<uint32_t> own = {c};
    for (const Vec3& q : {Vec3(x + d), Vec3(x - d)}) {
      if (InsideSomePart(m, q, own) || InsideOwnPart(m, m.components[c], q)) {
        return false;
      }
    }
    return true;
  }
  return SideInMesh(m, x + d) == Side::kOutside ||
         SideInMesh(m, x - d) == Side::kOutside;
}

// Does an edge of t (the other surface, in m's body frame) or of m's
// triangle f cross the other triangle strictly, leaving the union?
bool TrianglesCross(const MeshData& m, const std::array<Point3, 3>& t,
                    size_t f, bool exits) {
  const std::array<Point3, 3> u = SoupPoints(m, f);
  for (int i = 0; i < 3; ++i) {
    const Point3& p = t[i];
    const Point3& q = t[(i + 1) % 3];
    if (auto x = SegmentCrossing(p, q, u[0], u[1], u[2])) {
      const Vec3 along = FromCgal(q) - FromCgal(p);
      if (Leaves(m, *x, along, std::nullopt, exits)) return true;
    }
    const Point3& r = u[i];
    const Point3& w = u[(i + 1) % 3];
    if (auto x = SegmentCrossing(r, w, t[0], t[1], t[2])) {
      if (Leaves(m, *x, FromCgal(w) - FromCgal(r), f, exits)) return true;
    }
  }
  return false;
}

// Does triangle t (in the body frame of m) strictly cross m's surface?
bool TriangleCrossesMesh(const MeshData& m, const std::array<Point3, 3>& t,
                         bool exits) {
  std::vector<SoupTree::Primitive_id> hits;
  if (!CGAL::collinear(t[0], t[1], t[2])) {
    m.soup_tree->all_intersected_primitives(Triangle3(t[0], t[1], t[2]),
                                            std::back_inserter(hits));
    for (auto id : hits) {
      const size_t f = static_cast<size_t>(id - m.soup.cbegin());
      if (TrianglesCross(m, t, f, exits)) return true;
    }
    return false;
  }
  // Degenerate (a flat box's side, a segment): its edges can still cross.
  for (int i = 0; i < 3; ++i) {
    const Point3& p = t[i];
    const Point3& q = t[(i + 1) % 3];
    if (p == q) continue;
    hits.clear();
    m.soup_tree->all_intersected_primitives(Kernel::Segment_3(p, q),
                                            std::back_inserter(hits));
    for (auto id : hits) {
      const auto u = SoupPoints(m, static_cast<size_t>(id - m.soup.cbegin()));
      const auto x = SegmentCrossing(p, q, u[0], u[1], u[2]);
      if (x && Leaves(m, *x, FromCgal(q) - FromCgal(p), std::nullopt, exits)) {
        return true;
      }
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

std::shared_ptr<const MeshData> FindBodyMesh(const GeometrySet& set) {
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
  return SideInMesh(*b.mesh, b.X().inverse() * p_W);
}

std::vector<Vec3> ComponentSeeds(const BodyView& b) {
  std::vector<Vec3> out;
  out.reserve(b.mesh->components.size());
  for (const Component& c : b.mesh->components) out.push_back(b.X() * c.seed);
  return out;
}

bool SurfacesIntersect(const BodyView& b, const ConvexView& c, Vec3* common) {
  if (c.type() == ConvexView::Type::kPoint ||
      (c.type() == ConvexView::Type::kHull && c.dim() == 0)) {
    const Vec3& p = c.vertices()[0];
    if (!b.mesh->soup_tree->do_intersect(ToCgal(b.X().inverse() * p))) {
      return false;
    }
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
  const Point3 q = b.mesh->soup_tree->closest_point(ToCgal(X_BW * p));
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

bool SurfacesCross(const BodyView& b, const ConvexView& c, bool exits) {
  if (c.dim() == 0) return false;
  const Transform X_BW = b.X().inverse();
  for (const auto& t : c.Triangles()) {
    const std::array<Point3, 3> tb = {ToCgal(X_BW * t[0]), ToCgal(X_BW * t[1]),
                                      ToCgal(X_BW * t[2])};
    if (TriangleCrossesMesh(*b.mesh, tb, exits)) return true;
  }
  return false;
}

bool SurfacesCross(const BodyView& a, const BodyView& b, bool exits) {
  const Transform X_BA = b.X().inverse() * a.X();
  const MeshData& ma = *a.mesh;
  for (const auto& t : ma.triangles) {
    const std::array<Point3, 3> tb = {ToCgal(X_BA * ma.vertices[t[0]]),
                                      ToCgal(X_BA * ma.vertices[t[1]]),
                                      ToCgal(X_BA * ma.vertices[t[2]])};
    if (TriangleCrossesMesh(*b.mesh, tb, exits)) return true;
  }
  return false;
}

InBody InBodyBox(const BodyView& b, std::span<const Vec3> points_W) {
  if (points_W.empty()) return InBody::kUnknown;
  const MeshData& m = *b.mesh;
  std::call_once(m.interior_once, [&m] { BuildInterior(m); });
  if (m.interior.empty()) return InBody::kUnknown;
  // The same mapping into the body frame as SideOfBody's and SurfacesCross's.
  const Transform X_BW = b.X().inverse();
  std::array<Vec3, 8> local;
  std::vector<Vec3> more;
  std::span<const Vec3> p;
  if (points_W.size() <= local.size()) {
    for (size_t i = 0; i < points_W.size(); ++i) local[i] = X_BW * points_W[i];
    p = std::span<const Vec3>(local.data(), points_W.size());
  } else {
    more.reserve(points_W.size());
    for (const Vec3& q : points_W) more.push_back(X_BW * q);
    p = more;
  }
  auto all_in = [&p](const Aabb3& box) {
    for (const Vec3& q : p) {
      if (!InBox(box, q)) return false;
    }
    return true;
  };
  const Aabb3& root = m.interior[0].box;
  if (!all_in(root)) return InBody::kUnknown;
  int i = 0;
  for (;;) {
    const InteriorNode& n = m.interior[i];
    if (n.state == InteriorNode::State::kInside) break;
    if (n.state == InteriorNode::State::kOutside || n.first_child < 0) {
      return InBody::kUnknown;
    }
    if (all_in(m.interior[n.first_child].box)) {
      i = n.first_child;
    } else if (all_in(m.interior[n.first_child + 1].box)) {
      i = n.first_child + 1;
    } else {
      return InBody::kUnknown;  // the points straddle the split
    }
  }
  for (const Vec3& q : p) {
    if ((q.array() == root.min.array()).any() ||
        (q.array() == root.max.array()).any()) {
      return InBody::kClosed;  // on the plane of a face of the mesh's box
    }
  }
  return InBody::kInterior;
}

}  // namespace semap::internal

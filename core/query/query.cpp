// SPDX-License-Identifier: Apache-2.0
// One-shot queries (query.h). A query is validated, its two sides expanded
// into parties (SideParties, name order), and then, when the test bounds
// where a subject can lie relative to an object, a broad phase culls pairs:
// every party gets a world box that contains its operand (the "extent" of
// its geometry kind), the object side may instead get the box of the region
// the test looks into (projection or half-space box, the space above the
// top for `on`), and a static BVH over one side's boxes, grouped by
// instance so that a whole object is tested before its links, is queried
// with the other side's boxes under the relation the test implies (overlap
// after growing by a range, or containment). Survivors pass cheap
// necessary conditions on convex supersets before the expensive kinds
// (oriented box, then hull, before a body mesh or an exact footprint), and
// only then Evaluate(). Every box and plane test is padded by a tolerance
// far above the geometry kernels' own, so culling never drops a pair that
// the brute force keeps.
#include "core/query/query.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "core/common/error.h"
#include "core/query/static_bvh_internal.h"
#include "core/spatial/metric.h"
#include "core/spatial/test_catalogue.h"

namespace semap {
namespace {

using internal::StaticBvh;

// Pad of every culling test, relative to 1 + the largest finite coordinate
// magnitude of the boxes involved. The geometry kernels accept up to 1e-9
// (containment of body vertices in hulls and boxes, kContainmentTolerance)
// and 1e-10 (GJK/MPR "meet") of the same scale, so a pad 100x larger keeps
// every culling step a necessary condition despite rounding.
constexpr double kRelativePad = 1e-7;
// Hull faces whose corner angle is below this sine, or with an edge shorter
// than kMinEdgeFraction of the hull's size, are skipped by the cascade (their
// normals are not accurate to the pad): fewer planes only weaken a necessary
// condition, never break it.
constexpr double kMinFaceSine = 1e-3;
constexpr double kMinEdgeFraction = 1e-6;
// The cascade's plane test on hulls costs (planes x vertices); above this it
// is skipped (skipping a necessary condition is always allowed).
constexpr size_t kMaxCascadeWork = 200000;

// ---------------------------------------------------------------------------
// Validation.

bool HasValue(TestKind test) { return GetTestInfo(test).has_value; }


[[noreturn]] void BadValue(const std::string& message) {
  throw Error(ErrorCode::kBadValue, "query", message);
}

// Checks a selector's class and returns the selector to read, with sorted,
// unique names: `side` itself when they already are, else a sorted copy in
// `storage`. LoadSide reports names that are no instance.
const Selector& CheckSelector(const World& world, const Selector& side,
                              const char* which,
                              std::optional<Selector>* storage) {
  if (!side.class_name.empty()) {
    if (!world.taxonomy().Find(side.class_name).has_value()) {
      throw Error(ErrorCode::kUnknownClass, std::string("query ") + which,
                  "class \"" + side.class_name + "\" is not in the taxonomy");
    }
    return side;
  }
  if (std::adjacent_find(side.names.begin(), side.names.end(),
                         std::greater_equal<>()) == side.names.end()) {
    return side;
  }
  Selector& out = storage->emplace(side);
  std::sort(out.names.begin(), out.names.end());
  out.names.erase(std::unique(out.names.begin(), out.names.end()),
                  out.names.end());
  return out;
}

// The query without its name lists (what the plan and the cascade read).
Query WithoutNames(const Query& in) {
  Query q;
  q.test = in.test;
  q.params = in.params;
  for (auto [to, from] : {std::pair{&q.subject, &in.subject},
                          std::pair{&q.object, &in.object}}) {
    to->class_name = from->class_name;
    to->geometry = from->geometry;
    to->per_link = from->per_link;
  }
  q.min_value = in.min_value;
  q.max_value = in.max_value;
  q.sort = in.sort;
  q.limit = in.limit;
  return q;
}

void CheckQuery(const Query& q) {
  const char* test = ToString(q.test);
  if (auto problem = CheckKinds(q.test, q.subject.geometry, q.object.geometry)) {
    BadValue(*problem);
  }
  if (q.test == TestKind::kWithinRange ||
      q.test == TestKind::kFullyWithinRange) {
    if (!q.params.range || !std::isfinite(*q.params.range) ||
        *q.params.range < 0) {
      BadValue(std::string("test ") + test + " needs a finite range >= 0");
    }
  }
  if (DirectionOf(q.test) || q.test == TestKind::kOn) {
    if (!std::isfinite(q.params.scale) || q.params.scale < 0) {
      BadValue(std::string("test ") + test +
               " needs a finite scale >= 0, got " +
               std::to_string(q.params.scale));
    }
  }
  if ((q.min_value || q.max_value) && !HasValue(q.test)) {
    BadValue(std::string("a value range needs a test with a value (metric "
                         "tests, on); ") +
             test + " has none");
  }
  if (q.sort != SortOrder::kNone && !HasValue(q.test)) {
    BadValue(std::string("sorting by value needs a test with a value "
                         "(metric tests, on); ") +
             test + " has none");
  }
  for (const auto& v : {q.min_value, q.max_value}) {
    if (v && std::isnan(*v)) BadValue("value range bound is not a number");
  }
  if (q.min_value && q.max_value && *q.min_value > *q.max_value) {
    BadValue("min value " + std::to_string(*q.min_value) +
             " is larger than max value " + std::to_string(*q.max_value));
  }
}

// ---------------------------------------------------------------------------
// Boxes.

Aabb3 PointBox(const Vec3& p) { return Aabb3{p, p}; }

Aabb3 Flat(const Aabb3& b) {
  Aabb3 out = b;
  out.min.z() = 0.0;
  out.max.z() = 0.0;
  return out;
}

Aabb3 Grown(const Aabb3& b, double by) {
  return Aabb3{b.min.array() - by, b.max.array() + by};
}

// The reference box of the directional tests: the object's own frame box
// (intrinsic) or its world-axes box (extrinsic), as relation_test.cpp and
// geometry_set.h define it.
Obb3 ReferenceBox(const GeometrySet& object, FrameMode frame) {
  if (frame == FrameMode::kExtrinsic) return MakeObb3(object.aabb3);
  return object.frame_box;
}

Aabb3 CornerBox(const Obb3& box, bool flat) {
  Aabb3 b;
  for (const Vec3& c : box.Corners()) b.Extend(c);
  return flat ? Flat(b) : b;
}

// ---------------------------------------------------------------------------
// Cascade: convex supersets and their planes.

struct Plane {
  Vec3 normal;  // unit; 2D: z = 0
  double offset;  // inside: normal . x <= offset
};

struct Convex {
  std::vector<Vec3> vertices;  // 2D: z = 0
  std::vector<Plane> planes;
};

void AddBoxPlanes(const Obb3& b, Convex* c) {
  for (int i = 0; i < 3; ++i) {
    const Vec3 n = b.axes.col(i);
    const double d = n.dot(b.center);
    c->planes.push_back({n, d + b.half_extents[i]});
    c->planes.push_back({-n, -d + b.half_extents[i]});
  }
}

Convex BoxConvex(const Obb3& b) {
  Convex c;
  for (const Vec3& v : b.Corners()) c.vertices.push_back(v);
  AddBoxPlanes(b, &c);
  return c;
}

Convex HullConvex(const ConvexHull3& hull) {
  Convex c;
  const TriangleMesh& m = hull.mesh;
  c.vertices = m.vertices;
  const double min_edge =
      kMinEdgeFraction * ComputeAabb(m.vertices).size().norm();
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& d = m.vertices[t[2]];
    const Vec3 e1 = b - a;
    const Vec3 e2 = d - a;
    const Vec3 n = e1.cross(e2);
    const double len = n.norm();
    const double l1 = e1.norm();
    const double l2 = e2.norm();
    if (!(l1 > min_edge && l2 > min_edge)) continue;
    if (!(len > kMinFaceSine * l1 * l2)) continue;
    const Vec3 u = n / len;
    c.planes.push_back({u, std::max({u.dot(a), u.dot(b), u.dot(d)})});
  }
  return c;
}

// A counter-clockwise convex polygon: outward edge normals.
Convex PolygonConvex(const std::vector<Vec2>& ccw) {
  Convex c;
  for (const Vec2& p : ccw) c.vertices.push_back(Vec3(p.x(), p.y(), 0.0));
  if (ccw.size() < 3) return c;
  const double min_edge =
      kMinEdgeFraction * ComputeAabb(c.vertices).size().norm();
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Vec2& p = ccw[i];
    const Vec2& q = ccw[(i + 1) % ccw.size()];
    const Vec2 e = q - p;
    const double len = e.norm();
    if (!(len > min_edge) || !(len > 0)) continue;
    const Vec3 n(e.y() / len, -e.x() / len, 0.0);
    c.planes.push_back({n, std::max(n.dot(c.vertices[i]),
                                    n.dot(c.vertices[(i + 1) % ccw.size()]))});
  }
  return c;
}

Convex Obb2Convex(const Obb2& b) {
  const auto corners = b.Corners();
  return PolygonConvex({corners.begin(), corners.end()});
}

// The operand's own convex set, for the kinds that are convex.
Convex OwnConvex(const GeometrySet& s, GeometryKind kind) {
  switch (kind) {
    case GeometryKind::kPosition3d: return Convex{{s.position}, {}};
    case GeometryKind::kPosition2d:
      return Convex{{Vec3(s.position.x(), s.position.y(), 0.0)}, {}};
    case GeometryKind::kAabb3d: return BoxConvex(MakeObb3(s.aabb3));
    case GeometryKind::kObb3d: return BoxConvex(s.obb3.get());
    case GeometryKind::kHull3d:
    case GeometryKind::kBody:  // its convex hull
      return HullConvex(s.hull3.get());
    case GeometryKind::kAabb2d: {
      const Vec2& lo = s.aabb2.min;
      const Vec2& hi = s.aabb2.max;
      return PolygonConvex({lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())});
    }
    case GeometryKind::kObb2d: return Obb2Convex(s.obb2);
    case GeometryKind::kHull2d:
    case GeometryKind::kFootprint2d:  // its convex hull
      return PolygonConvex(s.hull2.points);
  }
  return {};
}

bool IsExpensive(GeometryKind kind) {
  return kind == GeometryKind::kBody || kind == GeometryKind::kFootprint2d;
}

// The convex supersets of one party's operand, cheapest first: for a body
// its oriented box, then its hull; for a footprint its oriented rectangle,
// then its hull; for any other kind the operand itself. `hull` is the
// operand's convex hull (its vertices are what "inside" needs of a subject).
struct Proxies {
  std::vector<Convex> supersets;
  Convex hull;
};

Proxies MakeProxies(const GeometrySet& s, GeometryKind kind) {
  Proxies p;
  p.hull = OwnConvex(s, kind);
  if (kind == GeometryKind::kBody) {
    p.supersets.push_back(BoxConvex(s.obb3.get()));
  } else if (kind == GeometryKind::kFootprint2d) {
    p.supersets.push_back(Obb2Convex(s.obb2));
  }
  p.supersets.push_back(p.hull);
  return p;
}

// True when some plane of a or b has every vertex of the other beyond it by
// more than `gap`: then the distance between the sets exceeds `gap`.
bool Separated(const Convex& a, const Convex& b, double gap) {
  if (a.planes.size() * b.vertices.size() + b.planes.size() * a.vertices.size() >
      kMaxCascadeWork) {
    return false;
  }
  auto beyond = [gap](const Convex& planes, const Convex& points) {
    for (const Plane& pl : planes.planes) {
      bool all = !points.vertices.empty();
      for (const Vec3& v : points.vertices) {
        if (pl.normal.dot(v) - pl.offset <= gap) {
          all = false;
          break;
        }
      }
      if (all) return true;
    }
    return false;
  };
  return beyond(a, b) || beyond(b, a);
}

// True when every vertex of `inner` satisfies every plane of `outer` within
// `pad` (or the check is too costly to run).
bool VerticesInside(const Convex& inner, const Convex& outer, double pad) {
  if (inner.vertices.size() * outer.planes.size() > kMaxCascadeWork) {
    return true;
  }
  for (const Plane& pl : outer.planes) {
    for (const Vec3& v : inner.vertices) {
      if (pl.normal.dot(v) - pl.offset > pad) return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// The plan of one query.

using Plan = CullCondition;

// The smallest distance bound among a range that must hold and a max value.
std::optional<double> DistanceBound(const Query& q, bool range_binds) {
  std::optional<double> bound;
  if (range_binds && q.params.range) bound = *q.params.range;
  if (q.max_value) bound = bound ? std::min(*bound, *q.max_value) : *q.max_value;
  if (bound && (std::isnan(*bound) || std::isinf(*bound))) return std::nullopt;
  return bound;
}

// The catalogue's cull condition, with the query's value bound: metric
// tests hold only when their distance <= range (when a range is set) and
// are kept only when value <= max value; MaxDistance >= MinDistance, so
// all imply MinDistance <= the smaller bound.
Plan MakePlan(const Query& q) {
  return GetCullCondition(q.test, q.params,
                          IsMetric(q.test) ? DistanceBound(q, true)
                                           : std::nullopt);
}

struct SideData {
  std::vector<Party> parties;
  std::vector<const GeometrySet*> sets;
  std::vector<Aabb3> boxes;  // subject: extent (grown); object: target box
};

// The parties of a side with their geometry: the same parties in the same
// order as SideParties (relation_spec.cpp), found faster: class tests by
// class index, cached per model; names looked up directly; names compared
// in place.
SideData LoadSide(const World& world, const Selector& sel, const char* which) {
  std::vector<InstanceId> ids;
  if (!sel.class_name.empty()) {
    const Taxonomy& taxonomy = world.taxonomy();
    const std::optional<int> cls = taxonomy.Find(sel.class_name);
    std::vector<int8_t> model_matches;  // by model index; -1: not yet known
    for (InstanceId id : world.instances()) {
      if (!cls) break;
      const ModelId m = world.instance(id).model();
      if (m.index() >= model_matches.size()) {
        model_matches.resize(m.index() + 1, -1);
      }
      int8_t& match = model_matches[m.index()];
      if (match < 0) {
        const std::optional<int> c = taxonomy.Find(world.model(m).class_name);
        match = c && taxonomy.IsA(*c, *cls) ? 1 : 0;
      }
      if (match == 1 || (!world.instance(id).derived_classes().empty() &&
                         world.IsA(id, *cls))) {
        ids.push_back(id);
      }
    }
  } else {
    for (const std::string& name : sel.names) {  // sorted, unique
      const std::optional<InstanceId> id = world.FindInstance(name);
      if (!id) {
        throw Error(ErrorCode::kUnknownInstance, std::string("query ") + which,
                    "no instance named \"" + name + "\"");
      }
      ids.push_back(*id);
    }
  }
  struct Entry {
    std::string_view name;
    Party party;
    const GeometrySet* set;
  };
  std::vector<Entry> entries;
  entries.reserve(ids.size());
  std::deque<std::string> link_names;  // stable storage for the views
  for (InstanceId id : ids) {
    const Instance& inst = world.instance(id);
    const Model& model = world.model(inst.model());
    if (!sel.per_link || model.links.size() == 1) {
      if (const GeometrySet* g = world.geometry(id)) {
        entries.push_back({inst.name(), Party{id, -1}, g});
      }
      continue;
    }
    for (size_t l = 0; l < model.links.size(); ++l) {
      if (!model.links[l].geometry) continue;
      const Party p{id, static_cast<int>(l)};
      link_names.push_back(PartyName(world, p));
      entries.push_back({link_names.back(), p, world.link_geometry(id, p.link)});
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.name < b.name; });
  SideData side;
  side.parties.reserve(entries.size());
  side.sets.reserve(entries.size());
  for (const Entry& e : entries) {
    side.parties.push_back(e.party);
    side.sets.push_back(e.set);
  }
  return side;
}

// The axis along which the boxes' centres spread most (finite ones).
int SweepAxis(const SideData& a, const SideData& b) {
  Aabb3 centres;
  for (const SideData* side : {&a, &b}) {
    for (const Aabb3& box : side->boxes) {
      const Vec3 c = 0.5 * (box.min + box.max);
      if (c.allFinite()) centres.Extend(c);
    }
  }
  if (!centres.min.allFinite()) return 0;
  const Vec3 spread = centres.max - centres.min;
  int axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (spread[i] > spread[axis]) axis = i;
  }
  return axis;
}

// A box's interval on the sweep axis, widened by `slack`.
struct SweepItem {
  double lo = 0.0;
  double hi = 0.0;
  uint32_t index = 0;
};

// Splits a side into sortable intervals and "wild" boxes (an empty or
// non-finite interval: unbounded regions), which meet everything.
void SweepItems(const SideData& side, int axis, double slack,
                std::vector<SweepItem>* items, std::vector<uint32_t>* wild) {
  items->reserve(side.boxes.size());
  for (uint32_t i = 0; i < side.boxes.size(); ++i) {
    const double lo = side.boxes[i].min[axis];
    const double hi = side.boxes[i].max[axis];
    if (std::isfinite(lo) && std::isfinite(hi) && lo <= hi) {
      items->push_back({lo - slack, hi + slack, i});
    } else {
      wild->push_back(i);
    }
  }
  std::sort(items->begin(), items->end(),
            [](const SweepItem& x, const SweepItem& y) { return x.lo < y.lo; });
}

// Candidate pairs (subject, object) of distinct instances whose boxes pass
// `rel` (BoxesPass), sorted. Every relation but kNone implies that the two
// boxes' intervals meet on any axis (after `pad`), so one sort-and-sweep
// along the axis of widest spread visits only the pairs whose intervals
// meet there; the exact box test decides. The intervals are widened by a
// slack above `pad` so that rounding never drops a pair the test passes.
std::vector<std::pair<uint32_t, uint32_t>> CullPairs(const SideData& subjects,
                                                     const SideData& objects,
                                                     BoxRelation rel,
                                                     double pad) {
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  auto test = [&](uint32_t s, uint32_t o) {
    if (subjects.parties[s].instance == objects.parties[o].instance) return;
    if (BoxesPass(rel, subjects.boxes[s], objects.boxes[o], pad)) {
      pairs.emplace_back(s, o);
    }
  };
  if (rel == BoxRelation::kNone) {
    for (uint32_t s = 0; s < subjects.parties.size(); ++s) {
      for (uint32_t o = 0; o < objects.parties.size(); ++o) test(s, o);
    }
    return pairs;
  }
  const int axis = SweepAxis(subjects, objects);
  const double slack = std::abs(pad) + 1e-6;
  std::vector<SweepItem> S, O;
  std::vector<uint32_t> wild_s, wild_o;
  SweepItems(subjects, axis, slack, &S, &wild_s);
  SweepItems(objects, axis, slack, &O, &wild_o);
  // Active intervals of each side; one ending before the current start is
  // dropped when met.
  std::vector<uint32_t> active_s, active_o;
  size_t i = 0, j = 0;
  while (i < S.size() || j < O.size()) {
    const bool take_subject = j == O.size() || (i < S.size() && S[i].lo <= O[j].lo);
    const SweepItem& cur = take_subject ? S[i] : O[j];
    std::vector<uint32_t>& others = take_subject ? active_o : active_s;
    const std::vector<SweepItem>& other_items = take_subject ? O : S;
    for (size_t k = 0; k < others.size();) {
      const SweepItem& other = other_items[others[k]];
      if (other.hi < cur.lo) {
        others[k] = others.back();
        others.pop_back();
        continue;
      }
      if (take_subject) {
        test(cur.index, other.index);
      } else {
        test(other.index, cur.index);
      }
      ++k;
    }
    if (take_subject) {
      active_s.push_back(static_cast<uint32_t>(i++));
    } else {
      active_o.push_back(static_cast<uint32_t>(j++));
    }
  }
  for (uint32_t s : wild_s) {
    for (uint32_t o = 0; o < objects.parties.size(); ++o) test(s, o);
  }
  for (uint32_t o : wild_o) {
    for (const SweepItem& s : S) test(s.index, o);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Narrow-phase necessary conditions for the expensive kinds. Returns false
// when the pair cannot hold.
class Cascade {
 public:
  Cascade(const Query& q, const SideData& subjects, const SideData& objects,
          double pad)
      : q_(q), subjects_(subjects), objects_(objects), pad_(pad) {
    subject_proxies_.resize(subjects.parties.size());
    object_proxies_.resize(objects.parties.size());
    const bool expensive =
        IsExpensive(q.subject.geometry) || IsExpensive(q.object.geometry);
    const bool strict = q.params.mode == Mode::kStrict;
    switch (q.test) {
      case TestKind::kIntersects:
      case TestKind::kTouches:
      case TestKind::kEquals:
        kind_ = expensive ? Kind::kSeparation : Kind::kNone;
        break;
      case TestKind::kMinDistance:
      case TestKind::kMaxDistance:
      case TestKind::kWithinRange:
      case TestKind::kFullyWithinRange:
      case TestKind::kShortestLine: {
        const std::optional<double> bound = DistanceBound(q, true);
        if (expensive && bound) {
          kind_ = Kind::kSeparation;
          gap_ = *bound;
        }
        break;
      }
      case TestKind::kInside:
      case TestKind::kIn:
        kind_ = !expensive ? Kind::kNone
                : strict   ? Kind::kSubjectInside
                           : Kind::kSeparation;
        break;
      case TestKind::kContains:
        kind_ = !expensive ? Kind::kNone
                : strict   ? Kind::kObjectInside
                           : Kind::kSeparation;
        break;
      case TestKind::kInFrontOf:
      case TestKind::kBehind:
      case TestKind::kLeftOf:
      case TestKind::kRightOf:
      case TestKind::kAbove:
      case TestKind::kBelow:
        if (IsExpensive(q.subject.geometry)) {
          kind_ = strict ? Kind::kRegionInside : Kind::kRegionSeparation;
        }
        break;
      case TestKind::kOn:
        if (IsExpensive(q.subject.geometry)) kind_ = Kind::kOnPrism;
        break;
      default:
        break;
    }
  }

  bool Pass(uint32_t s, uint32_t o) {
    switch (kind_) {
      case Kind::kNone: return true;
      case Kind::kSeparation: {
        // Distance (0 for intersecting) <= gap_ needs every pair of
        // supersets, box level first, to be no farther apart than gap_.
        const Proxies& a = SubjectProxies(s);
        const Proxies& b = ObjectProxies(o);
        const size_t levels = std::max(a.supersets.size(), b.supersets.size());
        for (size_t l = 0; l < levels; ++l) {
          const Convex& ca = a.supersets[std::min(l, a.supersets.size() - 1)];
          const Convex& cb = b.supersets[std::min(l, b.supersets.size() - 1)];
          if (Separated(ca, cb, gap_ + pad_)) return false;
        }
        return true;
      }
      case Kind::kSubjectInside:
        return HullInside(SubjectProxies(s), ObjectProxies(o));
      case Kind::kObjectInside:
        return HullInside(ObjectProxies(o), SubjectProxies(s));
      case Kind::kRegionInside:
        return VerticesInside(SubjectProxies(s).hull, Region(o), pad_);
      case Kind::kRegionSeparation: {
        const Convex& region = Region(o);
        for (const Convex& c : SubjectProxies(s).supersets) {
          if (Separated(c, region, pad_)) return false;
        }
        return true;
      }
      case Kind::kOnPrism:
        return VerticesInside(SubjectProxies(s).hull, Region(o), pad_);
    }
    return true;
  }

 private:
  enum class Kind {
    kNone,
    kSeparation,        // supersets no farther apart than gap_
    kSubjectInside,     // subject hull inside the object's supersets
    kObjectInside,      // object hull inside the subject's supersets
    kRegionInside,      // subject hull inside the directional region
    kRegionSeparation,  // subject supersets meet the directional region
    kOnPrism,           // subject hull inside the prism above the top face
  };

  // A within B, so conv(A) within every convex superset of B.
  bool HullInside(const Proxies& inner, const Proxies& outer) const {
    for (const Convex& c : outer.supersets) {
      if (!VerticesInside(inner.hull, c, pad_)) return false;
    }
    return true;
  }

  const Proxies& SubjectProxies(uint32_t i) {
    auto& p = subject_proxies_[i];
    if (!p) p = MakeProxies(*subjects_.sets[i], q_.subject.geometry);
    return *p;
  }
  const Proxies& ObjectProxies(uint32_t i) {
    auto& p = object_proxies_[i];
    if (!p) p = MakeProxies(*objects_.sets[i], q_.object.geometry);
    return *p;
  }

  // The region of object o as a convex set (2D: its footprint polygon, which
  // is what relation_test.cpp tests 2D subjects against). For `on`, the
  // prism above the top face without its (subject-dependent) lid.
  const Convex& Region(uint32_t o) {
    auto it = regions_.find(o);
    if (it != regions_.end()) return it->second;
    const GeometrySet& set = *objects_.sets[o];
    Convex c;
    if (kind_ == Kind::kOnPrism) {
      const Obb3 box = ReferenceBox(set, q_.params.frame);
      AddBoxPlanes(ProjectionBox(box, Direction::kAbove, 0.0), &c);
      // Planes in order +x, -x, +y, -y, +z (lid), -z (the top face): drop
      // the lid.
      c.planes.erase(c.planes.begin() + 4);
    } else {
      const Obb3 region = DirectionalRegion(set, q_.test, q_.params);
      if (Is2d(q_.subject.geometry)) {
        std::vector<Vec2> xy;
        for (const Vec3& v : region.Corners()) xy.push_back(v.head<2>());
        c = PolygonConvex(ComputeConvexHull2(xy).points);
      } else {
        c = BoxConvex(region);
      }
    }
    return regions_.emplace(o, std::move(c)).first->second;
  }

  const Query& q_;
  const SideData& subjects_;
  const SideData& objects_;
  double pad_;
  Kind kind_ = Kind::kNone;
  double gap_ = 0.0;
  std::vector<std::optional<Proxies>> subject_proxies_;
  std::vector<std::optional<Proxies>> object_proxies_;
  std::unordered_map<uint32_t, Convex> regions_;
};

bool InValueRange(const Query& q, const std::optional<double>& value) {
  if (!q.min_value && !q.max_value) return true;
  if (!value) return false;
  if (q.min_value && !(*value >= *q.min_value)) return false;
  if (q.max_value && !(*value <= *q.max_value)) return false;
  return true;
}

Operand OperandOf(const SideData& side, uint32_t i, GeometryKind kind) {
  Operand op;
  op.set = side.sets[i];
  op.kind = kind;
  return op;
}

}  // namespace

const char* ToString(SortOrder order) {
  switch (order) {
    case SortOrder::kNone: return "none";
    case SortOrder::kAscending: return "asc";
    case SortOrder::kDescending: return "desc";
  }
  return "none";
}

RelationSpec ToSpec(const Query& query) {
  RelationSpec spec;
  spec.name = "query";
  spec.test = query.test;
  spec.params = query.params;
  spec.subject = query.subject;
  spec.object = query.object;
  for (Selector* s : {&spec.subject, &spec.object}) {
    std::sort(s->names.begin(), s->names.end());
  }
  return spec;
}

std::vector<PairFact> RunQuery(const World& world, const Query& query_in,
                               QueryStats* stats) {
  std::optional<Selector> subject_storage;
  std::optional<Selector> object_storage;
  const Selector& subject_sel =
      CheckSelector(world, query_in.subject, "subject", &subject_storage);
  const Selector& object_sel =
      CheckSelector(world, query_in.object, "object", &object_storage);
  const Query q = WithoutNames(query_in);
  CheckQuery(q);

  SideData subjects = LoadSide(world, subject_sel, "subject");
  SideData objects = LoadSide(world, object_sel, "object");
  QueryStats st;
  st.subjects = subjects.parties.size();
  st.objects = objects.parties.size();
  {
    // Ordered pairs of distinct instances.
    std::vector<uint32_t> per_instance;
    for (const Party& p : objects.parties) {
      if (p.instance.index() >= per_instance.size()) {
        per_instance.resize(p.instance.index() + 1, 0);
      }
      ++per_instance[p.instance.index()];
    }
    for (const Party& p : subjects.parties) {
      const uint32_t i = p.instance.index();
      st.all_pairs +=
          objects.parties.size() - (i < per_instance.size() ? per_instance[i] : 0);
    }
  }

  const Plan plan = MakePlan(q);
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  double pad = 0.0;
  if (plan.relation == BoxRelation::kNone) {
    for (uint32_t s = 0; s < subjects.parties.size(); ++s) {
      for (uint32_t o = 0; o < objects.parties.size(); ++o) {
        if (subjects.parties[s].instance == objects.parties[o].instance) {
          continue;
        }
        pairs.emplace_back(s, o);
      }
    }
  } else {
    st.culled = true;
    double magnitude = 0.0;
    double z_max = -std::numeric_limits<double>::infinity();
    subjects.boxes.reserve(subjects.sets.size());
    for (const GeometrySet* s : subjects.sets) {
      subjects.boxes.push_back(ExtentBox(*s, q.subject.geometry));
      magnitude = std::max(magnitude, MaxFiniteMagnitude(subjects.boxes.back()));
      z_max = std::max(z_max, subjects.boxes.back().max.z());
    }
    const bool flat = Is2d(q.subject.geometry);
    objects.boxes.reserve(objects.sets.size());
    for (const GeometrySet* s : objects.sets) {
      switch (plan.target) {
        case TargetBox::kExtent:
          objects.boxes.push_back(ExtentBox(*s, q.object.geometry));
          break;
        case TargetBox::kDirectional:
          objects.boxes.push_back(CornerBox(
              DirectionalRegion(*s, q.test, q.params), flat));
          break;
        case TargetBox::kOn:
          objects.boxes.push_back(OnRegion(*s, q.params, z_max));
          break;
      }
      magnitude = std::max(magnitude, MaxFiniteMagnitude(objects.boxes.back()));
    }
    pad = kRelativePad * (1.0 + magnitude + std::abs(plan.grow));
    if (plan.relation == BoxRelation::kOverlap && plan.grow != 0.0) {
      for (Aabb3& b : subjects.boxes) b = Grown(b, plan.grow);
    }
    pairs = CullPairs(subjects, objects, plan.relation, pad);
  }
  st.candidates = pairs.size();

  Cascade cascade(q, subjects, objects, pad);
  std::optional<double> on_gap_bound;
  if (q.test == TestKind::kOn) {
    on_gap_bound = q.params.gap;
    if (q.max_value) on_gap_bound = std::min(*on_gap_bound, *q.max_value);
  }
  std::vector<PairFact> facts;
  for (const auto& [s, o] : pairs) {
    if (on_gap_bound) {
      // `on` measures gap = subject bottom - object top (set AABBs, whatever
      // the kinds) and fails beyond params.gap; a fact is kept only when
      // its value (the gap) is <= max_value. Same arithmetic as On().
      const double gap =
          subjects.sets[s]->aabb3.min.z() - objects.sets[o]->aabb3.max.z();
      if (gap > *on_gap_bound) {
        ++st.cascade_rejected;
        continue;
      }
    }
    if (!cascade.Pass(s, o)) {
      ++st.cascade_rejected;
      continue;
    }
    ++st.narrow_tests;
    const TestOutcome out =
        Evaluate(q.test, q.params, OperandOf(subjects, s, q.subject.geometry),
                 OperandOf(objects, o, q.object.geometry));
    if (!out.holds || !InValueRange(q, out.value)) continue;
    facts.push_back(
        {subjects.parties[s], objects.parties[o], out.value, out.label});
  }

  // Facts are in (subject name, object name) order; a stable sort by value
  // keeps that order among equal values.
  if (q.sort != SortOrder::kNone) {
    const bool asc = q.sort == SortOrder::kAscending;
    std::stable_sort(facts.begin(), facts.end(),
                     [asc](const PairFact& a, const PairFact& b) {
                       const double va = a.value.value_or(0.0);
                       const double vb = b.value.value_or(0.0);
                       return asc ? va < vb : va > vb;
                     });
  }
  if (q.limit && facts.size() > *q.limit) facts.resize(*q.limit);
  st.results = facts.size();
  if (stats != nullptr) *stats = st;
  return facts;
}

// ---------------------------------------------------------------------------
// Point queries.

namespace {

struct PointQuery {
  Selector selector;
  GeometryKind kind;
  Vec3 point;
  std::optional<InstanceId> exclude;
};

PointQuery MakePointQuery(const World& world, const Selector& candidates,
                          const Anchor& anchor,
                          std::optional<GeometryKind> kind) {
  PointQuery pq;
  std::optional<Selector> storage;
  pq.selector = CheckSelector(world, candidates, "candidates", &storage);
  pq.kind = kind.value_or(candidates.geometry);
  pq.selector.geometry = pq.kind;
  if (const Vec3* p = std::get_if<Vec3>(&anchor)) {
    if (!p->allFinite()) {
      throw Error(ErrorCode::kNotANumber, "query anchor",
                  "anchor point is not finite");
    }
    pq.point = *p;
  } else {
    const FrameId f = std::get<FrameId>(anchor);
    if (!world.frame_tree().contains(f)) {
      throw Error(ErrorCode::kUnknownFrame, "query anchor",
                  "anchor frame is not in the frame tree");
    }
    pq.point = world.frame_tree().world_pose(f).translation();
    pq.exclude = world.instance_of(f);
  }
  return pq;
}

// Measures party i against the anchor point.
class PointMeasure {
 public:
  // Not copyable or movable: anchor_ points into anchor_set_.
  PointMeasure(const PointMeasure&) = delete;
  PointMeasure& operator=(const PointMeasure&) = delete;
  PointMeasure(const PointQuery& pq, const SideData& side)
      : pq_(pq), side_(side) {
    anchor_set_.position = pq.point;
    anchor_.set = &anchor_set_;
    anchor_.kind = Is2d(pq.kind) ? GeometryKind::kPosition2d
                                 : GeometryKind::kPosition3d;
    anchor_.name = "anchor";
  }
  double Distance(uint32_t i) const {
    return MinDistance(OperandOf(side_, i, pq_.kind), anchor_);
  }
  // The anchor as the extent boxes see it (2D kinds: z = 0).
  Vec3 Point() const {
    return Is2d(pq_.kind) ? Vec3(pq_.point.x(), pq_.point.y(), 0.0)
                          : pq_.point;
  }

 private:
  const PointQuery& pq_;
  const SideData& side_;
  GeometrySet anchor_set_;
  Operand anchor_;
};

double BoxDistance(const Aabb3& b, const Vec3& p) {
  const Vec3 d = (b.min - p).cwiseMax(p - b.max).cwiseMax(Vec3::Zero());
  return d.norm();
}

void SortNeighbors(std::vector<std::pair<Neighbor, uint32_t>>* found) {
  // By distance, ties by name (party index is name order).
  std::sort(found->begin(), found->end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.distance, a.second) <
           std::tie(b.first.distance, b.second);
  });
}

struct PointSide {
  SideData side;
  std::vector<uint32_t> members;  // parties not excluded
  double pad = 0.0;
};

PointSide LoadPointSide(const World& world, const PointQuery& pq) {
  PointSide ps;
  ps.side = LoadSide(world, pq.selector, "candidates");
  double magnitude = pq.point.cwiseAbs().maxCoeff();
  for (uint32_t i = 0; i < ps.side.parties.size(); ++i) {
    ps.side.boxes.push_back(ExtentBox(*ps.side.sets[i], pq.kind));
    if (pq.exclude && ps.side.parties[i].instance == *pq.exclude) continue;
    ps.members.push_back(i);
    magnitude = std::max(magnitude, MaxFiniteMagnitude(ps.side.boxes.back()));
  }
  ps.pad = kRelativePad * (1.0 + magnitude);
  return ps;
}

}  // namespace

std::vector<Neighbor> Nearest(const World& world, const Selector& candidates,
                              const Anchor& anchor, size_t k,
                              std::optional<GeometryKind> kind) {
  const PointQuery pq = MakePointQuery(world, candidates, anchor, kind);
  if (k == 0) return {};
  const PointSide ps = LoadPointSide(world, pq);
  const PointMeasure measure(pq, ps.side);
  const Vec3 p = measure.Point();

  std::vector<Aabb3> boxes;
  boxes.reserve(ps.members.size());
  for (uint32_t i : ps.members) boxes.push_back(ps.side.boxes[i]);
  const StaticBvh bvh(std::move(boxes));

  // Best-first: nodes by the distance from the point to their box, which
  // bounds the distance to every operand below (each lies in its box, up to
  // the pad). Stop when the nearest unvisited box is farther than the k-th
  // distance found: every party left is farther still, so ties at the k-th
  // distance are all seen and broken by name.
  std::vector<std::pair<Neighbor, uint32_t>> found;
  std::vector<double> best;  // max-heap of the k smallest distances
  auto kth = [&]() {
    return best.size() < k ? std::numeric_limits<double>::infinity()
                           : best.front();
  };
  using Entry = std::pair<double, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  if (!bvh.nodes().empty()) {
    open.push({BoxDistance(bvh.nodes()[0].box, p), 0});
  }
  while (!open.empty()) {
    const auto [bound, n] = open.top();
    open.pop();
    if (bound - ps.pad > kth()) break;
    const StaticBvh::Node& node = bvh.nodes()[n];
    if (!node.is_leaf()) {
      for (uint32_t c : {node.left, node.left + 1}) {
        open.push({BoxDistance(bvh.nodes()[c].box, p), c});
      }
      continue;
    }
    for (uint32_t slot = node.first; slot < node.first + node.count; ++slot) {
      const uint32_t item = bvh.item(slot);
      if (BoxDistance(bvh.box(item), p) - ps.pad > kth()) continue;
      const uint32_t i = ps.members[item];
      const double d = measure.Distance(i);
      found.push_back({Neighbor{ps.side.parties[i], d}, i});
      if (best.size() < k) {
        best.push_back(d);
        std::push_heap(best.begin(), best.end());
      } else if (d < best.front()) {
        std::pop_heap(best.begin(), best.end());
        best.back() = d;
        std::push_heap(best.begin(), best.end());
      }
    }
  }
  SortNeighbors(&found);
  if (found.size() > k) found.resize(k);
  std::vector<Neighbor> out;
  out.reserve(found.size());
  for (auto& [n, i] : found) out.push_back(n);
  return out;
}

std::vector<Neighbor> WithinRangeOf(const World& world,
                                    const Selector& candidates,
                                    const Anchor& anchor, double radius,
                                    std::optional<GeometryKind> kind) {
  if (!std::isfinite(radius) || radius < 0) {
    BadValue("radius must be finite and >= 0, got " + std::to_string(radius));
  }
  const PointQuery pq = MakePointQuery(world, candidates, anchor, kind);
  const PointSide ps = LoadPointSide(world, pq);
  const PointMeasure measure(pq, ps.side);
  const Vec3 p = measure.Point();
  const double pad = ps.pad * (1.0 + radius);

  std::vector<Aabb3> boxes;
  boxes.reserve(ps.members.size());
  for (uint32_t i : ps.members) boxes.push_back(ps.side.boxes[i]);
  const StaticBvh bvh(std::move(boxes));

  // MinDistance <= radius puts the operand, hence its box, within radius of
  // the point: the point's box grown by radius meets it.
  const Aabb3 query = Grown(PointBox(p), radius);
  std::vector<std::pair<Neighbor, uint32_t>> found;
  bvh.Visit([&](const Aabb3& node) { return BoxesOverlap(query, node, pad); },
            [&](uint32_t item) {
              if (!BoxesOverlap(query, bvh.box(item), pad)) return;
              const uint32_t i = ps.members[item];
              const double d = measure.Distance(i);
              if (d <= radius) found.push_back({Neighbor{ps.side.parties[i], d}, i});
            });
  SortNeighbors(&found);
  std::vector<Neighbor> out;
  out.reserve(found.size());
  for (auto& [n, i] : found) out.push_back(n);
  return out;
}

std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string FormatNumber(double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::to_string(v);
}

std::string FormatQueryLine(const std::string& test,
                            const std::string& subject,
                            const std::string& object,
                            std::optional<double> value,
                            const std::string& label) {
  std::string out = "{\"test\":" + JsonQuote(test) +
                    ",\"subject\":" + JsonQuote(subject) +
                    ",\"object\":" + JsonQuote(object);
  if (value) out += ",\"value\":" + FormatNumber(*value);
  if (!label.empty()) out += ",\"label\":" + JsonQuote(label);
  return out + "}";
}

}  // namespace semap

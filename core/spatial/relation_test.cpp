// SPDX-License-Identifier: Apache-2.0
// Evaluate(): the test catalogue. Metric and topological tests delegate to
// metric.h / topology.h; directional tests build the object's projection or
// half-space box and test the subject against it; `on` adds the vertical gap;
// the calculi map to core/qsr on boxes and to topological predicates on the
// other kinds.
#include "core/spatial/relation_test.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <sstream>
#include <vector>

#include "core/qsr/qsr.h"
#include "core/spatial/metric.h"
#include "core/spatial/test_catalogue.h"

namespace semap {
namespace {

// Points within this distance (relative to the object's size) of a face
// plane count as lying on it when telling tpp from ntpp on convex solids.
constexpr double kTangentTolerance = 1e-9;

[[noreturn]] void Fail(const std::string& what, const Operand& s,
                       const Operand& o) {
  std::ostringstream os;
  os << what << " (subject \"" << s.name << "\" " << ToString(s.kind)
     << ", object \"" << o.name << "\" " << ToString(o.kind) << ")";
  throw Error(ErrorCode::kBadValue, "test", os.str());
}


// The box the directional regions grow from: the object's own frame box
// (intrinsic) or its world-axes box (extrinsic).
Obb3 ReferenceBox(const Operand& object, FrameMode frame) {
  if (frame == FrameMode::kExtrinsic) return MakeObb3(object.set->aabb3);
  return object.set->frame_box;
}

// A GeometrySet holding just one oriented box, with the kinds a test of a
// subject against that box reads: obb3 and aabb3 (3D), hull2 (2D footprint).
GeometrySet RegionSet(const Obb3& box) {
  GeometrySet region;
  region.position = box.center;
  region.obb3 = box;
  std::vector<Vec2> footprint;
  for (const Vec3& c : box.Corners()) {
    region.aabb3.Extend(c);
    footprint.push_back(c.head<2>());
  }
  region.aabb2.min = region.aabb3.min.head<2>();
  region.aabb2.max = region.aabb3.max.head<2>();
  region.hull2 = ComputeConvexHull2(footprint);
  return region;
}

bool SubjectInRegion(const Operand& subject, const Obb3& region_box,
                     Mode mode) {
  const GeometrySet region = RegionSet(region_box);
  const Operand target{&region,
                       subject.is_2d() ? GeometryKind::kHull2d
                                       : GeometryKind::kObb3d,
                       "region"};
  return mode == Mode::kStrict ? Inside(subject, target, Mode::kStrict)
                               : Intersects(subject, target);
}

TestOutcome Directional(TestKind kind, const TestParams& p,
                        const Operand& subject, const Operand& object) {
  const Direction d = *DirectionOf(kind);
  if (subject.is_2d() &&
      (d == Direction::kAbove || d == Direction::kBelow)) {
    Fail(std::string(ToString(kind)) + " is not defined on 2D footprints",
         subject, object);
  }
  const Obb3 box = ReferenceBox(object, p.frame);
  const Obb3 region = p.model == DirectionModel::kProjection
                          ? ProjectionBox(box, d, p.scale)
                          : HalfSpaceBox(box, d, p.scale);
  return {SubjectInRegion(subject, region, p.mode), std::nullopt, {}};
}

// The subject's extent along a unit direction: its body's hull vertices
// (exact for any kind, the gap is measured on the body), else its box.
bool IsWorldUp(const Vec3& u) { return u.x() == 0 && u.y() == 0 && u.z() > 0; }

std::pair<double, double> ExtentAlong(const GeometrySet& s, const Vec3& u) {
  if (IsWorldUp(u)) {
    return {s.aabb3.min.z(), s.aabb3.max.z()};  // world up: the box is exact
  }
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  auto add = [&](const Vec3& v) {
    lo = std::min(lo, u.dot(v));
    hi = std::max(hi, u.dot(v));
  };
  if (s.hull3.support_size() != 0) {
    for (const Vec3& v : s.hull3.support()) add(v);
  } else {
    for (const Vec3& v : MakeObb3(s.aabb3).Corners()) add(v);
  }
  return {lo, hi};
}

// on: strict above the reference box's top face, with the gap along the
// box's up axis (world z for an upright object) at most `gap`. The
// projection box is made tall enough to hold the subject, so tall things
// (monitors on desks) are on too. An object turned over (its up axis at or
// below the horizon) has no top face to carry anything: on never holds.
TestOutcome On(const TestParams& p, const Operand& subject,
               const Operand& object) {
  if (subject.is_2d() || object.is_2d()) {
    Fail("on needs 3D operands", subject, object);
  }
  const Obb3 box = ReferenceBox(object, p.frame);
  const Vec3 up = box.axes.col(2);
  const double height = 2.0 * box.half_extents.z();
  const double top = IsWorldUp(up) ? object.set->aabb3.max.z()
                                   : up.dot(box.center) + box.half_extents.z();
  const auto [low, high] = ExtentAlong(*subject.set, up);
  TestOutcome out{false, low - top, {}};
  if (*out.value > p.gap || !(height > 0) || !(up.z() > kOnMinUpZ)) return out;
  const double scale = std::max(p.scale, (high - top + p.gap) / height);
  out.holds = SubjectInRegion(subject, ProjectionBox(box, Direction::kAbove,
                                                     scale),
                              Mode::kStrict);
  return out;
}

std::vector<Vec3> ConvexVertices(const Operand& op) {
  const GeometrySet& s = *op.set;
  switch (op.kind) {
    case GeometryKind::kPosition3d: return {s.position};
    case GeometryKind::kAabb3d: {
      const auto c = MakeObb3(s.aabb3).Corners();
      return {c.begin(), c.end()};
    }
    case GeometryKind::kObb3d: {
      const auto c = s.obb3.get().Corners();
      return {c.begin(), c.end()};
    }
    case GeometryKind::kHull3d: return s.hull3.support();
    default: return {};
  }
}

struct Plane {
  Vec3 normal;
  double offset;  // normal . x <= offset inside
};

// Outward face planes of a convex 3D operand (boxes and hulls).
std::vector<Plane> ConvexPlanes(const Operand& op) {
  std::vector<Plane> planes;
  auto box_planes = [&](const Obb3& b) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 n = b.axes.col(i);
      const double c = n.dot(b.center);
      planes.push_back({n, c + b.half_extents[i]});
      planes.push_back({-n, -c + b.half_extents[i]});
    }
  };
  switch (op.kind) {
    case GeometryKind::kAabb3d: box_planes(MakeObb3(op.set->aabb3)); break;
    case GeometryKind::kObb3d: box_planes(op.set->obb3.get()); break;
    case GeometryKind::kHull3d: {
      const TriangleMesh& m = op.set->hull3.get().mesh;
      for (const auto& t : m.triangles) {
        const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]])
                           .cross(m.vertices[t[2]] - m.vertices[t[0]]);
        if (n.norm() == 0) continue;
        const Vec3 u = n.normalized();
        planes.push_back({u, u.dot(m.vertices[t[0]])});
      }
      break;
    }
    default: break;
  }
  return planes;
}

// Whether some vertex of `inner` lies on the boundary of the convex `outer`
// (given that inner is inside outer): tangential proper part.
bool TouchesBoundaryFromInside(const Operand& inner, const Operand& outer) {
  const std::vector<Vec3> vertices = ConvexVertices(inner);
  const std::vector<Plane> planes = ConvexPlanes(outer);
  const double size = outer.set->aabb3.is_empty()
                          ? 1.0
                          : 1.0 + outer.set->aabb3.size().maxCoeff();
  for (const Vec3& v : vertices) {
    for (const Plane& pl : planes) {
      if (pl.normal.dot(v) - pl.offset >= -kTangentTolerance * size) {
        return true;
      }
    }
  }
  return false;
}

QsrBox2 QsrBox(const Aabb2& b) { return {b.min, b.max}; }
QsrBox3 QsrBox(const Aabb3& b) { return {b.min, b.max}; }

// RCC8 from DE-9IM on 2D footprints (any 2D kind).
Rcc8 Rcc8FromRelate(const std::string& m) {
  // Order: II IB IE / BI BB BE / EI EB EE.
  auto f = [&](int i) { return m[i] == 'F'; };
  const bool intersects = !(f(0) && f(1) && f(3) && f(4));
  if (!intersects) return Rcc8::kDc;
  const bool a_in_b = f(2) && f(5);  // a's interior and boundary miss b's ext
  const bool b_in_a = f(6) && f(7);
  if (f(0)) {
    // Interiors apart: externally connected, unless one side has no area
    // (a point, a segment) and lies on the other's border: tpp / tppi.
    if (a_in_b && !b_in_a) return Rcc8::kTpp;
    if (b_in_a && !a_in_b) return Rcc8::kTppi;
    return Rcc8::kEc;
  }
  const bool boundaries_meet = !f(4);
  if (a_in_b && b_in_a) return Rcc8::kEq;
  if (a_in_b) return boundaries_meet ? Rcc8::kTpp : Rcc8::kNtpp;
  if (b_in_a) return boundaries_meet ? Rcc8::kTppi : Rcc8::kNtppi;
  return Rcc8::kPo;
}

bool IsConvex3d(GeometryKind k) {
  return k == GeometryKind::kPosition3d || k == GeometryKind::kAabb3d ||
         k == GeometryKind::kObb3d || k == GeometryKind::kHull3d;
}

Rcc8 ComputeRcc8(const Operand& s, const Operand& o) {
  if (s.is_2d() != o.is_2d()) Fail("mixed 2D and 3D operands", s, o);
  if (s.is_2d()) {
    if (s.kind == GeometryKind::kAabb2d && o.kind == GeometryKind::kAabb2d) {
      return ComputeRcc8(QsrBox(s.set->aabb2), QsrBox(o.set->aabb2));
    }
    return Rcc8FromRelate(Relate2d(s, o));
  }
  if (s.kind == GeometryKind::kAabb3d && o.kind == GeometryKind::kAabb3d) {
    return ComputeRcc8(QsrBox(s.set->aabb3), QsrBox(o.set->aabb3));
  }
  if (!IsConvex3d(s.kind) || !IsConvex3d(o.kind)) {
    Fail("rcc8/rcc5 in 3D need convex kinds (position3d, aabb3d, obb3d, "
         "hull3d)",
         s, o);
  }
  if (!Intersects(s, o)) return Rcc8::kDc;
  if (Touches(s, o)) {
    // A point touching a set lies on its surface, so in its closure.
    if (s.kind == GeometryKind::kPosition3d) return Rcc8::kTpp;
    if (o.kind == GeometryKind::kPosition3d) return Rcc8::kTppi;
    return Rcc8::kEc;
  }
  const bool s_in_o = Inside(s, o, Mode::kStrict);
  const bool o_in_s = Inside(o, s, Mode::kStrict);
  if (s_in_o && o_in_s) return Rcc8::kEq;
  if (s_in_o) return TouchesBoundaryFromInside(s, o) ? Rcc8::kTpp
                                                      : Rcc8::kNtpp;
  if (o_in_s) return TouchesBoundaryFromInside(o, s) ? Rcc8::kTppi
                                                      : Rcc8::kNtppi;
  return Rcc8::kPo;
}

TestOutcome Calculus(TestKind kind, const Operand& s, const Operand& o) {
  TestOutcome out{true, std::nullopt, {}};
  switch (kind) {
    case TestKind::kRcc8: out.label = ToString(ComputeRcc8(s, o)); break;
    case TestKind::kRcc5:
      out.label = ToString(ToRcc5(ComputeRcc8(s, o)));
      break;
    case TestKind::kCardinal:
      out.label = ToString(ComputeCardinalDirection(QsrBox(s.set->aabb2),
                                                    QsrBox(o.set->aabb2)));
      break;
    case TestKind::kRectangle:
      out.label = ToString(ComputeRectangleRelation(QsrBox(s.set->aabb2),
                                                    QsrBox(o.set->aabb2)));
      break;
    default: SEMAP_DEMAND(false);
  }
  return out;
}

double RequireRange(const TestParams& p, TestKind kind, const Operand& s,
                    const Operand& o) {
  if (!p.range || !std::isfinite(*p.range) || *p.range < 0) {
    Fail(std::string(ToString(kind)) + " needs a finite range >= 0", s, o);
  }
  return *p.range;
}

}  // namespace

const char* ToString(Mode mode) {
  return mode == Mode::kStrict ? "strict" : "relaxed";
}

const char* ToString(DirectionModel model) {
  return model == DirectionModel::kProjection ? "projection" : "halfspace";
}

const char* ToString(FrameMode frame) {
  return frame == FrameMode::kIntrinsic ? "intrinsic" : "extrinsic";
}

const char* ToString(TestKind kind) { return GetTestInfo(kind).name; }

std::optional<TestKind> ParseTestKind(const std::string& name) {
  const TestInfo* t = FindTest(name);
  if (t == nullptr) return std::nullopt;
  return t->kind;
}

bool IsMetric(TestKind kind) {
  return kind == TestKind::kMinDistance || kind == TestKind::kMaxDistance ||
         kind == TestKind::kWithinRange ||
         kind == TestKind::kFullyWithinRange ||
         kind == TestKind::kShortestLine;
}

bool IsCalculus(TestKind kind) {
  return kind == TestKind::kRcc8 || kind == TestKind::kRcc5 ||
         kind == TestKind::kCardinal || kind == TestKind::kRectangle;
}

TestOutcome Evaluate(TestKind kind, const TestParams& params,
                     const Operand& subject, const Operand& object) {
  if (subject.set == nullptr || object.set == nullptr) {
    Fail("an operand has no geometry", subject, object);
  }
  if (auto problem = CheckKinds(kind, subject.kind, object.kind)) {
    Fail(*problem, subject, object);
  }
  switch (kind) {
    case TestKind::kMinDistance: {
      const double d = MinDistance(subject, object);
      return {!params.range || d <= *params.range, d, {}};
    }
    case TestKind::kMaxDistance: {
      const double d = MaxDistance(subject, object);
      return {!params.range || d <= *params.range, d, {}};
    }
    case TestKind::kWithinRange: {
      const double r = RequireRange(params, kind, subject, object);
      const double d = MinDistance(subject, object);
      return {d <= r, d, {}};
    }
    case TestKind::kFullyWithinRange: {
      const double r = RequireRange(params, kind, subject, object);
      const double d = MaxDistance(subject, object);
      return {d <= r, d, {}};
    }
    case TestKind::kShortestLine: {
      const ShortestLine line = ComputeShortestLine(subject, object);
      return {!params.range || line.length() <= *params.range, line.length(),
              {}};
    }
    case TestKind::kInside:
    case TestKind::kIn:
      return {Inside(subject, object, params.mode), std::nullopt, {}};
    case TestKind::kContains:
      return {Contains(subject, object, params.mode), std::nullopt, {}};
    case TestKind::kIntersects:
      return {Intersects(subject, object), std::nullopt, {}};
    case TestKind::kTouches:
      return {Touches(subject, object), std::nullopt, {}};
    case TestKind::kEquals:
      return {Equals(subject, object), std::nullopt, {}};
    case TestKind::kInFrontOf:
    case TestKind::kBehind:
    case TestKind::kLeftOf:
    case TestKind::kRightOf:
    case TestKind::kAbove:
    case TestKind::kBelow:
      return Directional(kind, params, subject, object);
    case TestKind::kOn:
      return On(params, subject, object);
    case TestKind::kRcc8:
    case TestKind::kRcc5:
    case TestKind::kCardinal:
    case TestKind::kRectangle:
      return Calculus(kind, subject, object);
  }
  SEMAP_DEMAND(false);
}

}  // namespace semap

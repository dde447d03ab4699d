// SPDX-License-Identifier: Apache-2.0
// The rows of the test catalogue and the culling regions they name.
#include "core/spatial/test_catalogue.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace semap {
namespace {

constexpr ParamSet P(Param p) { return ParamBit(p); }

// Parameters every maintained spec may set, whatever its test.
constexpr ParamSet kSpecParams = P(Param::kPerLink) | P(Param::kBind);
// Parameters of tests that measure a value with a bound.
constexpr ParamSet kValueParams = P(Param::kHysteresis) | P(Param::kThreshold);
constexpr ParamSet kMetric = P(Param::kRange) | kValueParams | kSpecParams;
constexpr ParamSet kTopological = kSpecParams;
constexpr ParamSet kContainment = P(Param::kMode) | kSpecParams;
constexpr ParamSet kDirectional = P(Param::kMode) | P(Param::kModel) |
                                  P(Param::kScale) | P(Param::kFrame) |
                                  kSpecParams;
// on is strict and a projection by definition: mode and model do not apply.
constexpr ParamSet kOn = P(Param::kScale) | P(Param::kFrame) | P(Param::kGap) |
                         kValueParams | kSpecParams;
constexpr ParamSet kCalculus = kSpecParams;

constexpr KindSet K(GeometryKind k) { return KindBit(k); }
constexpr KindSet k2d = K(GeometryKind::kPosition2d) | K(GeometryKind::kAabb2d) |
                        K(GeometryKind::kObb2d) | K(GeometryKind::kHull2d) |
                        K(GeometryKind::kFootprint2d);
constexpr KindSet k3d = K(GeometryKind::kPosition3d) | K(GeometryKind::kAabb3d) |
                        K(GeometryKind::kObb3d) | K(GeometryKind::kHull3d) |
                        K(GeometryKind::kBody);
constexpr KindSet kConvex3d = k3d & ~K(GeometryKind::kBody);
constexpr KindSet kAll = k2d | k3d;

constexpr GeometryKind kBox3 = GeometryKind::kAabb3d;
constexpr GeometryKind kBox2 = GeometryKind::kAabb2d;

const char* const kGrowByBound =
    "with a range: the boxes meet after growing the subject's by the range "
    "plus the exit hysteresis; without: none";
const char* const kDirRegion =
    "strict: the subject's box lies inside the box of the object's region; "
    "relaxed: it meets it";

const std::array<TestInfo, 22> kTests = {{
    {TestKind::kMinDistance, "min_distance", kMetric, 0, kAll, kBox3, true,
     false, "always holds (value: minimum distance); with range: <= range",
     kGrowByBound},
    {TestKind::kMaxDistance, "max_distance", kMetric, 0, kAll, kBox3, true,
     false, "always holds (value: maximum distance); with range: <= range",
     kGrowByBound},
    {TestKind::kWithinRange, "within_range", kMetric, P(Param::kRange), kAll,
     kBox3, true, false, "minimum distance <= range", kGrowByBound},
    {TestKind::kFullyWithinRange, "fully_within_range", kMetric,
     P(Param::kRange), kAll, kBox3, true, false, "maximum distance <= range",
     kGrowByBound},
    {TestKind::kShortestLine, "shortest_line", kMetric, 0, kAll, kBox3, true,
     false, "always holds (value: length of the shortest line); with range: "
            "<= range",
     kGrowByBound},
    {TestKind::kInside, "inside", kContainment, 0, kAll, kBox3, false, false,
     "subject inside object (strict) or inside or intersecting (relaxed)",
     "strict: the subject's box lies inside the object's; relaxed: they meet"},
    {TestKind::kContains, "contains", kContainment, 0, kAll, kBox3, false,
     false, "the converse of inside",
     "strict: the object's box lies inside the subject's; relaxed: they meet"},
    {TestKind::kIntersects, "intersects", kTopological, 0, kAll, kBox3, false,
     false, "the closed sets share a point", "the boxes meet"},
    {TestKind::kTouches, "touches", kTopological, 0, kAll, kBox3, false, false,
     "boundaries meet, interiors do not", "the boxes meet"},
    {TestKind::kEquals, "equals", kTopological, 0, kAll, kBox3, false, false,
     "the same point set", "each box lies inside the other"},
    {TestKind::kInFrontOf, "in_front_of", kDirectional, 0, kAll, kBox3, false,
     false, "subject in the object's front region (+x)", kDirRegion},
    {TestKind::kBehind, "behind", kDirectional, 0, kAll, kBox3, false, false,
     "subject in the object's back region (-x)", kDirRegion},
    {TestKind::kLeftOf, "left_of", kDirectional, 0, kAll, kBox3, false, false,
     "subject in the object's left region (+y)", kDirRegion},
    {TestKind::kRightOf, "right_of", kDirectional, 0, kAll, kBox3, false,
     false, "subject in the object's right region (-y)", kDirRegion},
    {TestKind::kAbove, "above", kDirectional, 0, k3d, kBox3, false, false,
     "subject in the object's upper region (+z)", kDirRegion},
    {TestKind::kBelow, "below", kDirectional, 0, k3d, kBox3, false, false,
     "subject in the object's lower region (-z)", kDirRegion},
    {TestKind::kOn, "on", kOn, 0, k3d, kBox3, true, false,
     "strict above, with the vertical gap (value) at most `gap`",
     "the subject's box lies in (planner) or meets (engine) the box of the "
     "prism above the object's top face, up to the gap plus the exit "
     "hysteresis"},
    {TestKind::kIn, "in", kContainment, 0, kAll, kBox3, false, false,
     "inside on the chosen geometry",
     "strict: the subject's box lies inside the object's; relaxed: they meet"},
    {TestKind::kRcc8, "rcc8", kCalculus, 0, k2d | kConvex3d, kBox2, false,
     true, "the RCC8 relation (label); always holds", "none"},
    {TestKind::kRcc5, "rcc5", kCalculus, 0, k2d | kConvex3d, kBox2, false,
     true, "the RCC5 relation (label); always holds", "none"},
    {TestKind::kCardinal, "cardinal", kCalculus, 0, K(kBox2), kBox2, false,
     true, "the cardinal direction of the footprint boxes (label)", "none"},
    {TestKind::kRectangle, "rectangle", kCalculus, 0, K(kBox2), kBox2, false,
     true, "Allen's relations on both axes of the footprint boxes (label)",
     "none"},
}};

const std::vector<ParamInfo>& Params() {
  static const std::vector<ParamInfo> kParams = {
      {Param::kRange, "range", ParamType::kNonNegative, {}, "none"},
      {Param::kGap, "gap", ParamType::kNonNegative, {}, "0.02"},
      {Param::kMode, "mode", ParamType::kEnum, {"strict", "relaxed"}, "strict"},
      {Param::kModel, "model", ParamType::kEnum, {"projection", "halfspace"},
       "projection"},
      {Param::kScale, "scale", ParamType::kPositive, {}, "1"},
      {Param::kFrame, "frame", ParamType::kEnum, {"intrinsic", "extrinsic"},
       "intrinsic"},
      {Param::kHysteresis, "hysteresis", ParamType::kMargins, {}, "0"},
      {Param::kThreshold, "threshold", ParamType::kNonNegative, {},
       "none (values are not reported)"},
      {Param::kPerLink, "per_link", ParamType::kBool, {}, "false"},
      {Param::kBind, "bind", ParamType::kBool, {}, "false"},
  };
  return kParams;
}

const Aabb3 kEverything{Vec3::Constant(-std::numeric_limits<double>::infinity()),
                        Vec3::Constant(std::numeric_limits<double>::infinity())};

// Relative padding of the culling boxes: rounding in the geometry kinds
// (hull vertices vs body vertices, region corners) never drops a pair that
// the exact test accepts.
constexpr double kRelativePad = 1e-7;

Obb3 ReferenceBox(const GeometrySet& object, FrameMode frame) {
  if (frame == FrameMode::kExtrinsic) return MakeObb3(object.aabb3);
  return object.frame_box;
}

Aabb3 Flat(Aabb3 b) {
  b.min.z() = 0.0;
  b.max.z() = 0.0;
  return b;
}

std::string JoinNames() {
  std::string out;
  for (const TestInfo& t : kTests) out += (out.empty() ? "" : " ") + std::string(t.name);
  return out;
}

std::string KindText(KindSet set) {
  std::string out;
  for (int k = 0; k <= static_cast<int>(GeometryKind::kFootprint2d); ++k) {
    if ((set & (KindSet{1} << k)) == 0) continue;
    out += (out.empty() ? "" : ", ") +
           std::string(ToString(static_cast<GeometryKind>(k)));
  }
  return out;
}

}  // namespace

std::span<const ParamInfo> ParamCatalogue() { return Params(); }

std::optional<Direction> DirectionOf(TestKind kind) {
  switch (kind) {
    case TestKind::kInFrontOf: return Direction::kFront;
    case TestKind::kBehind: return Direction::kBehind;
    case TestKind::kLeftOf: return Direction::kLeft;
    case TestKind::kRightOf: return Direction::kRight;
    case TestKind::kAbove: case TestKind::kOn: return Direction::kAbove;
    case TestKind::kBelow: return Direction::kBelow;
    default: return std::nullopt;
  }
}

double MaxFiniteMagnitude(const Aabb3& b) {
  double m = 0.0;
  for (int a = 0; a < 3; ++a) {
    for (double v : {b.min[a], b.max[a]}) {
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
    }
  }
  return m;
}

const ParamInfo& GetParamInfo(Param param) {
  return Params()[static_cast<size_t>(param)];
}

std::optional<Param> ParseParam(std::string_view name) {
  for (const ParamInfo& p : Params()) {
    if (name == p.name) return p.param;
  }
  return std::nullopt;
}

std::span<const TestInfo> TestCatalogue() { return kTests; }

const TestInfo& GetTestInfo(TestKind kind) {
  return kTests[static_cast<size_t>(kind)];
}

const TestInfo* FindTest(std::string_view name) {
  for (const TestInfo& t : kTests) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

const std::string& TestNameList() {
  static const std::string kList = JoinNames();
  return kList;
}

const std::string& KindNameList() {
  static const std::string kList = KindText(k2d | k3d);
  return kList;
}

bool Takes(TestKind kind, Param param) {
  return (GetTestInfo(kind).takes & ParamBit(param)) != 0;
}

std::optional<std::string> CheckKinds(TestKind kind, GeometryKind subject,
                                      GeometryKind object) {
  const TestInfo& t = GetTestInfo(kind);
  if (Is2d(subject) != Is2d(object)) {
    return std::string("subject geometry ") + ToString(subject) +
           " and object geometry " + ToString(object) +
           " must both be 2D or both 3D";
  }
  for (GeometryKind k : {subject, object}) {
    if ((t.kinds & KindBit(k)) == 0 && (t.kinds & k2d) == 0) {
      return std::string("test ") + t.name + " needs 3D geometry, got " +
             ToString(k);
    }
    if ((t.kinds & KindBit(k)) == 0) {
      return std::string(t.name) + " is defined on " + KindText(t.kinds) +
             ", not on " + ToString(k);
    }
  }
  return std::nullopt;
}

std::optional<double> MetricBound(TestKind kind, const TestParams& params) {
  if (!IsMetric(kind)) return std::nullopt;
  return params.range;
}

CullCondition GetCullCondition(TestKind kind, const TestParams& params,
                               std::optional<double> bound) {
  CullCondition c;
  const bool strict = params.mode == Mode::kStrict;
  switch (kind) {
    case TestKind::kMinDistance:
    case TestKind::kMaxDistance:
    case TestKind::kWithinRange:
    case TestKind::kFullyWithinRange:
    case TestKind::kShortestLine:
      // Each holds only when its distance <= bound; MaxDistance >=
      // MinDistance, so all imply MinDistance <= bound: the boxes grown by
      // the bound meet.
      if (bound) {
        c.relation = BoxRelation::kOverlap;
        c.grow = *bound;
      }
      return c;
    case TestKind::kInside:
    case TestKind::kIn:
      c.relation = strict ? BoxRelation::kSubjectInside : BoxRelation::kOverlap;
      return c;
    case TestKind::kContains:
      c.relation = strict ? BoxRelation::kObjectInside : BoxRelation::kOverlap;
      return c;
    case TestKind::kIntersects:
    case TestKind::kTouches:  // touching sets intersect
      c.relation = BoxRelation::kOverlap;
      return c;
    case TestKind::kEquals:
      c.relation = BoxRelation::kSameBox;
      return c;
    case TestKind::kInFrontOf:
    case TestKind::kBehind:
    case TestKind::kLeftOf:
    case TestKind::kRightOf:
    case TestKind::kAbove:
    case TestKind::kBelow:
      c.target = TargetBox::kDirectional;
      c.relation = strict ? BoxRelation::kSubjectInside : BoxRelation::kOverlap;
      return c;
    case TestKind::kOn:
      c.target = TargetBox::kOn;
      c.relation = BoxRelation::kSubjectInside;
      return c;
    case TestKind::kRcc8:
    case TestKind::kRcc5:
    case TestKind::kCardinal:
    case TestKind::kRectangle:
      return c;  // a label for every pair
  }
  return c;
}

Aabb3 ExtentBox(const GeometrySet& s, GeometryKind kind) {
  switch (kind) {
    case GeometryKind::kPosition3d: return Aabb3{s.position, s.position};
    case GeometryKind::kPosition2d: return Flat(Aabb3{s.position, s.position});
    case GeometryKind::kAabb3d:
    case GeometryKind::kHull3d:
    case GeometryKind::kBody:
      return s.aabb3;
    case GeometryKind::kAabb2d:
    case GeometryKind::kHull2d:
    case GeometryKind::kFootprint2d: {
      Aabb3 b;
      b.min = Vec3(s.aabb2.min.x(), s.aabb2.min.y(), 0.0);
      b.max = Vec3(s.aabb2.max.x(), s.aabb2.max.y(), 0.0);
      return b;
    }
    case GeometryKind::kObb3d: {
      Aabb3 b;
      for (const Vec3& c : s.obb3.get().Corners()) b.Extend(c);
      return b;
    }
    case GeometryKind::kObb2d: {
      Aabb3 b;
      for (const Vec2& c : s.obb2.Corners()) b.Extend(Vec3(c.x(), c.y(), 0.0));
      return b;
    }
  }
  return kEverything;
}

Obb3 DirectionalRegion(const GeometrySet& object, TestKind kind,
                       const TestParams& p) {
  const Obb3 box = ReferenceBox(object, p.frame);
  const Direction d = DirectionOf(kind).value_or(Direction::kAbove);
  return p.model == DirectionModel::kProjection
             ? ProjectionBox(box, d, p.scale)
             : HalfSpaceBox(box, d, p.scale);
}

// `on` tests the subject strictly inside the reference box's top face swept
// up (axis z of the box) by a height that grows with the subject. Of that
// prism, only the part below z_max can hold a subject: with F the top face
// and a its up axis, a point f + t a with f.z + t a.z <= z_max has
// t <= (z_max - min F.z) / a.z when a.z > 0, so the box of F and F + t_max a
// bounds it. An up axis not pointing up gives no bound.
Aabb3 OnRegion(const GeometrySet& object, const TestParams& p, double z_max) {
  const Obb3 box = ReferenceBox(object, p.frame);
  if (!(2.0 * box.half_extents.z() > 0)) return Aabb3{};  // On never holds
  const Vec3 up = box.axes.col(2);
  if (!(up.z() > kOnMinUpZ)) return Aabb3{};  // turned over: On never holds
  const Obb3 face = ProjectionBox(box, Direction::kAbove, 0.0);
  Aabb3 b;
  double min_z = std::numeric_limits<double>::infinity();
  for (const Vec3& c : face.Corners()) {
    b.Extend(c);
    min_z = std::min(min_z, c.z());
  }
  const double t_max = std::max(0.0, (z_max - min_z) / up.z());
  if (!std::isfinite(t_max)) return kEverything;
  for (const Vec3& c : face.Corners()) b.Extend(Vec3(c + t_max * up));
  return b;
}

bool PassesCull(TestKind kind, const TestParams& params,
                std::optional<double> bound, const Operand& subject,
                const Operand& object) {
  const CullCondition c = GetCullCondition(kind, params, bound);
  if (c.relation == BoxRelation::kNone) return true;
  if (c.grow < 0) return false;
  const bool flat = Is2d(subject.kind);
  Aabb3 s = ExtentBox(*subject.set, subject.kind);
  Aabb3 o;
  switch (c.target) {
    case TargetBox::kExtent: o = ExtentBox(*object.set, object.kind); break;
    case TargetBox::kDirectional: {
      for (const Vec3& v : DirectionalRegion(*object.set, kind, params).Corners()) {
        o.Extend(v);
      }
      if (flat) o = Flat(o);
      break;
    }
    case TargetBox::kOn: o = OnRegion(*object.set, params, s.max.z()); break;
  }
  if (o.is_empty()) return false;
  const double pad = kRelativePad *
                     (1.0 + std::max(MaxFiniteMagnitude(s), MaxFiniteMagnitude(o)) +
                      c.grow);
  if (c.relation == BoxRelation::kOverlap && c.grow != 0.0) {
    s = Aabb3{s.min.array() - c.grow, s.max.array() + c.grow};
  }
  return BoxesPass(c.relation, s, o, pad);
}

}  // namespace semap

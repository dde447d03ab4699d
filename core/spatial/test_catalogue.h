// SPDX-License-Identifier: Apache-2.0
// The catalogue of spatial tests: one row per TestKind with its name, the
// parameters it takes and requires (with their ranges and defaults), the
// geometry kinds it accepts on each side, its default kind, what it
// measures, and the box condition that culling may assume. Every reader of
// tests reads this table: scene files, update batches, one-shot query
// options (command line and DDS), the compiled specs, the engine's broad
// phase, the query planner and the tests' generators. The box regions that
// the conditions compare (directional and `on` regions) are computed here
// too, so that the planner and the engine cull with the same shapes.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/geometry/geometry_set.h"
#include "core/spatial/relation_test.h"

namespace semap {

/** The parameters a relation spec or a query may set. */
enum class Param {
  kRange,       // metres >= 0: bound of the metric tests
  kGap,         // metres >= 0: largest vertical gap of `on`
  kMode,        // strict | relaxed
  kModel,       // projection | halfspace
  kScale,       // > 0: directional extrusion
  kFrame,       // intrinsic | extrinsic
  kHysteresis,  // metres >= 0, or {enter, exit}
  kThreshold,   // metres >= 0: smallest value change reported as `~`
  kPerLink,     // bool: test link by link
  kBind,        // bool: reparent the subject to the object while it holds
};
inline constexpr int kNumParams = 10;

/** How a parameter's value is written. */
enum class ParamType { kNonNegative, kPositive, kEnum, kBool, kMargins };

struct ParamInfo {
  Param param;
  const char* name;  // the scene key: `range`, `per_link`, ...
  ParamType type;
  std::vector<std::string_view> choices;  // kEnum only
  const char* default_text;               // as docs/tests.md prints it
};

/** Every parameter, in enum order. */
std::span<const ParamInfo> ParamCatalogue();
const ParamInfo& GetParamInfo(Param param);
std::optional<Param> ParseParam(std::string_view name);

/** A set of parameters (bit i = Param i). */
using ParamSet = uint32_t;
constexpr ParamSet ParamBit(Param p) { return ParamSet{1} << static_cast<int>(p); }

/** A set of geometry kinds (bit i = GeometryKind i). */
using KindSet = uint32_t;
constexpr KindSet KindBit(GeometryKind k) {
  return KindSet{1} << static_cast<int>(k);
}

/** How a pair's boxes must relate for the test to be able to hold. */
enum class BoxRelation {
  kNone,           // every pair may hold
  kOverlap,        // the boxes meet (after growing, see CullCondition)
  kSubjectInside,  // the subject's box lies inside the object's
  kObjectInside,   // the object's box lies inside the subject's
  kSameBox,        // each box lies inside the other
};

/** Which box of the object culling compares with the subject's box. */
enum class TargetBox {
  kExtent,       // the box of the object's operand
  kDirectional,  // the box of its projection or half-space region
  kOn,           // the box of the prism above its top face
};

/** What culling may assume of a spec's (or query's) test: `test holds =>
 * relation(subject box grown by grow, target box of the object)`. */
struct CullCondition {
  BoxRelation relation = BoxRelation::kNone;
  TargetBox target = TargetBox::kExtent;
  /** Growth of the subject's box (metres) for kOverlap; negative: the
   * test holds for no pair. */
  double grow = 0.0;
};

/** One row of the catalogue. */
struct TestInfo {
  TestKind kind;
  const char* name;
  ParamSet takes;     // parameters the test accepts
  ParamSet required;  // of those, the ones that must be given
  KindSet kinds;      // kinds accepted on either side (same dimension)
  GeometryKind default_kind;
  bool has_value;  // measures a value (distance, gap)
  bool has_label;  // answers with a label (calculi)
  const char* meaning;  // one line for docs and help
  const char* cull;     // the box condition, in words
};

/** Every test, in the order DESIGN section 3 lists them. */
std::span<const TestInfo> TestCatalogue();
const TestInfo& GetTestInfo(TestKind kind);
/** The row named `name`, or nullptr. */
const TestInfo* FindTest(std::string_view name);
/** "min_distance max_distance ... rectangle" (for error messages). */
const std::string& TestNameList();
/** "position2d, position3d, ..." of every geometry kind. */
const std::string& KindNameList();

/** Whether the test takes the parameter. */
bool Takes(TestKind kind, Param param);

/**
 * Checks that the test is defined on the two kinds: both accepted and of
 * one dimension. @returns nothing when it is, else the sentence saying why
 * not (e.g. `cardinal compares aabb2d footprints only, not hull2d`).
 */
std::optional<std::string> CheckKinds(TestKind kind, GeometryKind subject,
                                      GeometryKind object);

/**
 * The condition culling may assume for a test with these parameters. For
 * bounded metric tests (and the `on` gap), `bound` is the largest value a
 * fact may hold with (range or gap plus any exit hysteresis); unbounded
 * metric tests and the calculi give kNone.
 */
CullCondition GetCullCondition(TestKind kind, const TestParams& params,
                               std::optional<double> bound);

/** The largest bound of a metric test's answer: the range, when given. */
std::optional<double> MetricBound(TestKind kind, const TestParams& params);

/** The object's directional region (projection or half-space box of its
 * reference box, intrinsic or extrinsic) of a directional test. */
Obb3 DirectionalRegion(const GeometrySet& object, TestKind kind,
                       const TestParams& params);

/**
 * `on` needs the object's top face to face up: the z component of the
 * reference box's up axis above this (rounding). Otherwise `on` never holds
 * (the test and OnRegion agree).
 */
inline constexpr double kOnMinUpZ = 1e-9;

/**
 * A box holding the part of the region above the object's top face where a
 * subject of `on` can lie, given that the subject's box reaches no higher
 * than z_max (or, for a box-meets-region cull, that its lowest point is no
 * higher). An empty box: `on` holds for no subject (also when the object is
 * turned over, kOnMinUpZ).
 */
Aabb3 OnRegion(const GeometrySet& object, const TestParams& params,
               double z_max);

/**
 * Whether the pair passes the culling condition of the test, computed on
 * the operands' boxes as the planner and the engine do (with a relative
 * padding for rounding). Used by the catalogue's own test: a pair that
 * fails it must fail the test.
 */
bool PassesCull(TestKind kind, const TestParams& params,
                std::optional<double> bound, const Operand& subject,
                const Operand& object);

/** The direction of a directional test (kAbove for `on`); nothing for
 * the other tests. */
std::optional<Direction> DirectionOf(TestKind kind);

/** Whether the boxes meet, allowing `pad` of rounding. Inline: culling
 * calls it per node and per candidate. */
inline bool BoxesOverlap(const Aabb3& a, const Aabb3& b, double pad) {
  return a.min.x() <= b.max.x() + pad && b.min.x() <= a.max.x() + pad &&
         a.min.y() <= b.max.y() + pad && b.min.y() <= a.max.y() + pad &&
         a.min.z() <= b.max.z() + pad && b.min.z() <= a.max.z() + pad;
}
/** Whether `inner` lies in `outer`, allowing `pad` of rounding. */
inline bool BoxInside(const Aabb3& inner, const Aabb3& outer, double pad) {
  return inner.min.x() >= outer.min.x() - pad &&
         inner.max.x() <= outer.max.x() + pad &&
         inner.min.y() >= outer.min.y() - pad &&
         inner.max.y() <= outer.max.y() + pad &&
         inner.min.z() >= outer.min.z() - pad &&
         inner.max.z() <= outer.max.z() + pad;
}
/** Whether a subject box s and an object target box o satisfy `rel`. */
inline bool BoxesPass(BoxRelation rel, const Aabb3& s, const Aabb3& o,
                      double pad) {
  switch (rel) {
    case BoxRelation::kNone: return true;
    case BoxRelation::kOverlap: return BoxesOverlap(s, o, pad);
    case BoxRelation::kSubjectInside: return BoxInside(s, o, pad);
    case BoxRelation::kObjectInside: return BoxInside(o, s, pad);
    case BoxRelation::kSameBox:
      return BoxInside(s, o, pad) && BoxInside(o, s, pad);
  }
  return true;
}
/** The largest finite absolute coordinate of a box (0 for none). */
double MaxFiniteMagnitude(const Aabb3& b);

/** A box holding the operand of a kind (positions: the point; obb kinds:
 * the box of its corners; every other kind: the body's box). */
Aabb3 ExtentBox(const GeometrySet& set, GeometryKind kind);

}  // namespace semap

// SPDX-License-Identifier: Apache-2.0
// RelationSpec: a relation spec of the scene file compiled against a world —
// the test and its parameters, and which instances (or links) may be subject
// and object. Also the plain brute-force grounding of a spec (every ordered
// pair, no culling), the oracle every faster path is tested against, and the
// change-stream line format of DESIGN section 5.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/id.h"
#include "core/geometry/geometry_set.h"
#include "core/spatial/relation_test.h"
#include "core/world/world.h"

namespace semap {

/**
 * The `subject` or `object` of a relation: exactly one of `class_name`
 * (matches subclasses through the taxonomy) or `names` (instances) is set.
 */
struct SelectorDesc {
  std::string class_name;
  std::vector<std::string> names;
  /** Geometry kind the test runs on; the spec builder picks when absent. */
  std::optional<GeometryKind> geometry;

  bool by_class() const { return !class_name.empty(); }
  friend bool operator==(const SelectorDesc&, const SelectorDesc&) = default;
};

/**
 * One maintained relation spec as a scene file or an update batch gives it.
 * `test` names a row of the test catalogue (core/spatial/test_catalogue.h).
 * Every parameter is optional; which ones a test takes and requires is the
 * catalogue's (DecodeSpecParams, CheckSpecDesc; e.g. `range` is required by
 * within_range and refused by `on`).
 */
struct RelationSpecDesc {
  std::string name;
  std::string test;
  SelectorDesc subject;
  SelectorDesc object;
  std::optional<double> range;      // metres, >= 0
  std::optional<double> gap;        // metres, >= 0 (`on`; kDefaultOnGap)
  std::optional<Mode> mode;
  std::optional<DirectionModel> model;
  std::optional<double> scale;      // > 0
  std::optional<double> hysteresis_enter;  // metres, >= 0
  std::optional<double> hysteresis_exit;   // metres, >= 0
  std::optional<double> threshold;  // >= 0, for `~` value changes
  std::optional<bool> per_link;
  /** Reparent the subject to the object's frame while the relation holds. */
  std::optional<bool> bind;
  std::optional<FrameMode> frame;

  /** `gap`, or kDefaultOnGap when absent. */
  double gap_or_default() const { return gap.value_or(kDefaultOnGap); }
  friend bool operator==(const RelationSpecDesc&,
                         const RelationSpecDesc&) = default;
};


/**
 * One side of a spec: instances of a class (and its subclasses) or named
 * instances, tested on one geometry kind, whole or link by link.
 */
struct Selector {
  std::string class_name;          // empty when by names
  std::vector<std::string> names;  // instance names, when not by class
  GeometryKind geometry = GeometryKind::kAabb3d;
  bool per_link = false;

  /** Whether the instance belongs to this side (class or name). */
  bool Matches(const World& world, InstanceId id) const;
};

struct RelationSpec {
  std::string name;
  TestKind test = TestKind::kIntersects;
  TestParams params;
  Selector subject;
  Selector object;
  /** Hysteresis margins (metres) of metric and `on` specs. */
  double hysteresis_enter = 0.0;
  double hysteresis_exit = 0.0;
  /** Smallest value change reported as `~`; none: values never reported. */
  std::optional<double> threshold;
  bool bind = false;
};

/** Default geometry kind of a test when the spec names none. */
GeometryKind DefaultGeometry(TestKind test);

/**
 * Compiles a scene spec.
 * @throws Error kBadValue (unknown test; a 2D kind with a 3D-only test;
 * mixed 2D and 3D sides), kUnknownClass (class absent from the taxonomy).
 */
RelationSpec CompileSpec(const RelationSpecDesc& desc, const World& world);

/** One side of a pair: an instance, or one of its links. */
struct Party {
  InstanceId instance;
  int link = -1;  // -1: the whole instance

  friend bool operator==(const Party&, const Party&) = default;
  friend auto operator<=>(const Party&, const Party&) = default;
};

/** A grounded fact of a spec: the pair and its measured value or label. */
struct PairFact {
  Party subject;
  Party object;
  std::optional<double> value;
  std::string label;  // calculi
};

/** `mug3` or, for a link, `kuka/link_7`. */
std::string PartyName(const World& world, const Party& party);

/** The operand a side of `spec` reads for a party; set null if no geometry. */
Operand MakeOperand(const World& world, const Party& party,
                    const Selector& side);

/**
 * Parties of one side: the matching instances (or, per link, their links
 * with geometry; single-link instances stay whole), in name order.
 */
std::vector<Party> SideParties(const World& world, const Selector& side);

/**
 * Every fact of the spec by testing every ordered pair of distinct
 * instances: the reference answer. Sorted by (subject name, object name).
 * Hysteresis is not applied (a from-scratch grounding has no history).
 */
std::vector<PairFact> GroundBruteForce(const World& world,
                                       const RelationSpec& spec);

/** One change-stream line (DESIGN section 5), without a newline. */
struct ChangeLine {
  uint64_t seq = 0;
  char op = '+';  // '+', '-', '~'
  std::string rel;
  std::string subject;
  std::string object;  // empty for unary facts
  std::optional<double> value;
  std::string label;
};
std::string FormatChangeLine(const ChangeLine& line);
/** Sort order of a batch: (op, rel, subject, object). */
bool ChangeLineLess(const ChangeLine& a, const ChangeLine& b);

}  // namespace semap

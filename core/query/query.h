// SPDX-License-Identifier: Apache-2.0
// One-shot queries, the query system of the paper (section 3.6, Fig. 6,
// Tables 4 and 5): a test with its parameters between a subject set and an
// object set (each chosen by class through the taxonomy or by instance
// names, on one geometry kind, whole or per link), an optional range on the
// measured value, a sort order and a limit; and the two point queries
// "which k of these are nearest to a point or frame" and "which of these
// lie within r of it". Answers are exactly those of the brute-force
// grounding (GroundBruteForce in relation_spec.h): a static BVH over the
// candidates' world boxes culls the pairs the test cannot hold for, and
// cheap necessary conditions (box, then hull, then mesh or footprint) run
// before the expensive kinds, but neither ever changes the answer.
#pragma once

#include <cstddef>
#include <optional>
#include <variant>
#include <vector>

#include "core/common/id.h"
#include "core/common/pose.h"
#include "core/query/relation_spec.h"
#include "core/spatial/relation_test.h"
#include "core/world/world.h"

namespace semap {

/** Order of a query's answer. */
enum class SortOrder {
  kNone,        // by subject name, then object name
  kAscending,   // by value, ties by subject name, then object name
  kDescending,  // by value, largest first, ties as kAscending
};

/** `none`, `asc`, `desc`. */
const char* ToString(SortOrder order);

/**
 * A one-shot question: which (subject, object) pairs does `test` hold for?
 * Subject and object are never the same instance (nor two links of one
 * instance).
 */
struct Query {
  TestKind test = TestKind::kIntersects;
  TestParams params;
  /** Class or names, geometry kind and per_link of each side. The names
   * need not be sorted. */
  Selector subject;
  Selector object;
  /** Keep only facts whose value lies in [min_value, max_value]; needs a
   * test with a value (metric tests, `on`). */
  std::optional<double> min_value;
  std::optional<double> max_value;
  SortOrder sort = SortOrder::kNone;
  /** At most this many facts, taken after sorting. */
  std::optional<size_t> limit;
};

/** What a query did: for `--stats` and for measuring the culling. */
struct QueryStats {
  size_t subjects = 0;    // parties of the subject side
  size_t objects = 0;     // parties of the object side
  size_t all_pairs = 0;   // ordered pairs of distinct instances
  bool culled = false;    // whether the broad phase ran (else all pairs)
  size_t candidates = 0;  // pairs left after the broad phase
  size_t cascade_rejected = 0;  // candidates a necessary condition dropped
  size_t narrow_tests = 0;      // Evaluate() calls
  size_t results = 0;           // facts returned (after value range, limit)
};

/**
 * Runs a one-shot query.
 *
 * The answer equals GroundBruteForce(world, ToSpec(query)) restricted to the
 * value range, sorted and cut to the limit. Pairs are culled with a static
 * BVH over world boxes when the test bounds where its subject can lie
 * relative to the object (range tests, min/max distance with a range or a
 * max value, topological tests, directional tests, `on`); tests that hold
 * for every pair (max_distance and min_distance without a bound, the
 * calculi) test all pairs.
 *
 * @param stats when not null, filled with the counts above.
 * @returns the facts, in the order of `query.sort`.
 * @throws Error kUnknownClass (a class absent from the taxonomy),
 *   kUnknownInstance (a name that is no instance), kBadValue (mixed 2D and
 *   3D sides; above, below or on on 2D kinds; within_range or
 *   fully_within_range without a finite range >= 0; a negative or
 *   non-finite scale; a value range or a sort on a test that has no value;
 *   min_value > max_value; limit 0 is allowed and gives nothing), and
 *   whatever Evaluate() throws for a pair (e.g. rcc8 on body).
 */
std::vector<PairFact> RunQuery(const World& world, const Query& query,
                               QueryStats* stats = nullptr);

/**
 * The relation spec GroundBruteForce needs for the same question (names
 * sorted, name "query"); value range, sort and limit are not part of it.
 */
RelationSpec ToSpec(const Query& query);

/** Where a point query is centred: a world point or a frame's origin. */
using Anchor = std::variant<Vec3, FrameId>;

/** One answer of a point query. */
struct Neighbor {
  Party party;
  double distance = 0.0;  // MinDistance from the party to the anchor point

  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

/**
 * The k parties of `candidates` nearest to the anchor ("which mug is closest
 * to the robot"): distance is MinDistance between the party's geometry of
 * `kind` and the anchor point (position3d, or position2d for a 2D kind:
 * then only x and y count). When the anchor is a frame of an instance, that
 * instance is not a candidate. Ties at the k-th distance are broken by name.
 *
 * @param kind the geometry kind measured; candidates.geometry when absent.
 * @returns at most k neighbours, by distance, ties by party name.
 * @throws Error kUnknownClass, kUnknownInstance (selector),
 *   kUnknownFrame (stale frame id), kNotANumber (non-finite point).
 */
std::vector<Neighbor> Nearest(const World& world, const Selector& candidates,
                              const Anchor& anchor, size_t k,
                              std::optional<GeometryKind> kind = std::nullopt);

/**
 * Every party of `candidates` whose geometry of `kind` lies within `radius`
 * of the anchor (MinDistance <= radius), as Nearest measures it.
 *
 * @returns the neighbours by distance, ties by party name.
 * @throws Error as Nearest, and kBadValue for a radius that is negative or
 *   not finite.
 */
std::vector<Neighbor> WithinRangeOf(
    const World& world, const Selector& candidates, const Anchor& anchor,
    double radius, std::optional<GeometryKind> kind = std::nullopt);

/** `s` as a JSON string literal (quotes and escapes added). */
std::string JsonQuote(const std::string& s);

/** The shortest decimal text that reads back to the same double. */
std::string FormatNumber(double v);

/**
 * One query result as the JSON line `semap query --json` prints (no
 * newline): test, subject, object, and value and label when present.
 */
std::string FormatQueryLine(const std::string& test,
                            const std::string& subject,
                            const std::string& object,
                            std::optional<double> value,
                            const std::string& label);

}  // namespace semap

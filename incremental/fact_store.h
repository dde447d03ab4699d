// SPDX-License-Identifier: Apache-2.0
// FactStore: the facts of one maintained spec between party handles, indexed
// by subject and by object, each with its current value (or label) and the
// value last reported in the change stream. Also the fact rule shared by the
// engine and the brute-force oracle: one pair's test with hysteresis given
// whether the fact held before (docs/incremental.md, "Facts, values and
// hysteresis").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/spatial/relation_test.h"
#include "core/world/world.h"

namespace semap::incremental {

/** What the store keeps per fact. */
struct FactData {
  std::optional<double> value;     // current measured value
  std::optional<double> reported;  // value last emitted (+ or ~)
  std::string label;               // calculi
};

/**
 * Facts between uint32 party handles (the engine's party slots).
 * Copyable and movable value type.
 */
class FactStore {
 public:
  FactStore() = default;
  FactStore(const FactStore&) = default;
  FactStore& operator=(const FactStore&) = default;
  FactStore(FactStore&&) = default;
  FactStore& operator=(FactStore&&) = default;

  /** The fact (s, o), or nullptr. The pointer is valid until the next
   * Insert or Erase. */
  const FactData* Find(uint32_t s, uint32_t o) const;
  FactData* Find(uint32_t s, uint32_t o);
  /** Adds (s, o); @pre it is absent. @returns the stored data. */
  FactData& Insert(uint32_t s, uint32_t o, FactData data);
  /** Removes (s, o) if present; @returns whether it was. */
  bool Erase(uint32_t s, uint32_t o);

  /** Objects o with a fact (s, o), in no fixed order. */
  const std::vector<uint32_t>& objects_of(uint32_t s) const;
  /** Subjects s with a fact (s, o), in no fixed order. */
  const std::vector<uint32_t>& subjects_of(uint32_t o) const;

  size_t size() const { return facts_.size(); }
  void Clear();

  /** Calls f(s, o, data) for every fact, in no fixed order. */
  template <class F>
  void ForEach(F&& f) const {
    for (const auto& [key, data] : facts_) {
      f(static_cast<uint32_t>(key >> 32), static_cast<uint32_t>(key), data);
    }
  }

 private:
  static uint64_t Key(uint32_t s, uint32_t o) {
    return (uint64_t{s} << 32) | o;
  }
  static void Unlink(std::vector<uint32_t>& list, uint32_t x);

  std::unordered_map<uint64_t, FactData> facts_;
  std::vector<std::vector<uint32_t>> objects_of_;   // by subject handle
  std::vector<std::vector<uint32_t>> subjects_of_;  // by object handle
};

/** Whether the spec's test has a bound that hysteresis widens or narrows:
 * within_range, fully_within_range, min/max_distance and shortest_line with
 * a range, and on (the gap). */
bool HasHysteresisBound(const RelationSpec& spec);

/**
 * The largest bound a fact of the spec can hold with: range or gap plus the
 * exit margin (the broad phase grows its boxes by it). @pre
 * HasHysteresisBound(spec)
 */
double WidestBound(const RelationSpec& spec);

/**
 * The fact rule: Evaluate() on one pair, with hysteresis. A fact that held
 * (`held`) keeps holding until the value passes the bound by the exit
 * margin; one that did not starts only inside the bound by the enter margin.
 * Implemented by evaluating with the bound moved by the margin (a bound
 * that becomes negative holds nothing).
 * @throws Error as Evaluate().
 */
TestOutcome EvaluateFact(const RelationSpec& spec, const Operand& subject,
                         const Operand& object, bool held);

/**
 * The brute-force oracle with hysteresis: every ordered pair of parties of
 * distinct instances, with `held` taken from `previous` (facts of the same
 * spec after the last batch, matched by party). Sorted by (subject name,
 * object name), as GroundBruteForce.
 */
std::vector<PairFact> GroundBruteForce(const World& world,
                                       const RelationSpec& spec,
                                       const std::vector<PairFact>& previous);

}  // namespace semap::incremental

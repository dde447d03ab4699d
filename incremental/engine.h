// SPDX-License-Identifier: Apache-2.0
// Engine: the incremental grounding of docs/incremental.md. It owns the
// World and the maintained relation specs; Apply() validates a batch against
// a shadow overlay of the world, applies it, re-grounds only the parties the
// batch can have changed (frame subtrees -> instances -> parties whose
// geometry version moved), culls candidate pairs with one dynamic BVH per
// spec side, diffs against the fact store, applies `bind` reparents and emits
// the sorted change set with the next `seq`.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"
#include "incremental/update_batch.h"

namespace semap::incremental {

/** What one Apply (or the initial grounding) did; counters for benches. */
struct BatchCounters {
  int updates = 0;
  int frames_touched = 0;      // frames walked below moved frames
  int instances_touched = 0;   // instances owning a walked frame, or added
  int parties_refreshed = 0;   // dirty parties (all specs, both sides)
  int bvh_queries = 0;
  int candidate_pairs = 0;     // pairs the broad phase let through
  int narrow_phase_tests = 0;  // EvaluateFact calls
  int parallel_tests = 0;      // of those, run on the worker pool
  int facts_added = 0;
  int facts_removed = 0;
  int facts_changed = 0;  // `~` lines
  int rebinds = 0;        // frames reparented by `bind` specs
};

/**
 * The changes of one batch, sorted (op, rel, subject, object), at most one
 * line per (rel, subject, object): a fact removed and re-added under the
 * same names in one batch (instance or spec removed and re-added) is one `~`
 * line or none. `+` and `~` lines carry the value and label; `~` is emitted
 * when the label changed or the value moved by at least the spec's threshold
 * since it was last reported; `-` lines carry neither.
 */
struct ChangeSet {
  uint64_t seq = 0;
  std::vector<ChangeLine> changes;
  /** For specs under WatchValues: the exact current value of every fact
   * that held before and after the batch and whose value moved, whether or
   * not the move passed the spec's threshold (`~` lines, sorted). Readers
   * that compute with values (rules) keep them current from these. */
  std::vector<ChangeLine> values;
  BatchCounters counters;
};

/** A change of one instance's derived class (from rules/: `Office(room_4)`).
 * The class must be in the world's taxonomy. */
struct ClassChange {
  std::string instance;
  std::string class_name;
  bool member = true;  // false: no longer derived
};

/**
 * Called after each grounding round of a batch (and of the initial
 * grounding) with the change lines that round emitted, in emission order
 * and not netted (a fact may go `-` and come back `+`), and the current
 * values of watched facts that moved. Returns the derived-class changes to
 * apply before the next round; none ends the batch. Each round re-grounds
 * only the parties whose membership changed. Rounds share the batch's seq
 * and the returned change set nets their lines (one line per fact).
 */
using RoundHook = std::function<std::vector<ClassChange>(
    const std::vector<ChangeLine>& lines,
    const std::vector<ChangeLine>& values)>;

/**
 * Called before every narrow-phase evaluation of a pair (the spec, subject
 * and object parties); a hook that throws stands for a geometry kernel that
 * fails on that pair. A test seam: Engine::SetEvaluationHookForTesting.
 */
using EvaluationHook =
    std::function<void(const RelationSpec&, const Party&, const Party&)>;

/**
 * Where a resumed engine starts (a store's snapshot): the seq of the last
 * batch applied, and every fact that held then (rel, subject, object, the
 * label, and as `value` the value last reported in the change stream).
 * Copyable value type.
 */
struct ResumePoint {
  uint64_t seq = 0;
  std::vector<ChangeLine> facts;
};

/**
 * The incremental engine. Move-only (it owns the World).
 *
 * Invariant: after construction and after every Apply, Facts(spec) equals
 * GroundBruteForce(world(), spec, facts before the batch) for every spec.
 */
class Engine {
 public:
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;
  ~Engine();

  /**
   * Takes the world and grounds the specs (in order).
   * @throws Error kDuplicateName (two specs with one name), the errors of
   *   CompileSpec, and kBadValue for a spec whose test is not defined on
   *   its geometry kinds.
   */
  Engine(World world, const std::vector<RelationSpecDesc>& specs);
  /**
   * The same, then rounds of `hook` until derived classes settle (the
   * initial grounding is then the fixpoint of specs and rules).
   * @throws as above, whatever `hook` throws, and kInvalidState when the
   *   rounds do not settle.
   */
  Engine(World world, const std::vector<RelationSpecDesc>& specs,
         const RoundHook& hook);

  /**
   * Resumes an engine that stopped at `resume` on the same world (the
   * world as it was then, poses bit for bit): the grounding tests the
   * resume point's facts as held (hysteresis) and keeps their reported
   * values, and seq() starts at resume.seq. The facts then equal those the
   * stopped engine had, and later batches give the changes they would
   * have given there. The caller checks the facts against its record.
   * @throws as above, and kUnknownRelation for a fact of no spec.
   */
  Engine(World world, const std::vector<RelationSpecDesc>& specs,
         const RoundHook& hook, const ResumePoint& resume);
  /** The current seq and facts with their reported values, to resume
   * from. @pre no batch is open. */
  ResumePoint Checkpoint() const;
  /** The live specs as described, in the order they were added. */
  std::vector<RelationSpecDesc> spec_descs() const;

  /**
   * The current facts as a change set: seq 0, every fact `+` (the first
   * part of `semap replay`'s output before any Apply).
   */
  ChangeSet InitialGrounding() const;

  /**
   * Validates and applies a batch, re-grounds, and returns its changes with
   * the next seq (also for a batch that changes nothing).
   * @returns every validation error (kNotANumber, kBadQuaternion,
   *   kUnknownFrame, kUnknownInstance, kUnknownModel, kUnknownJoint,
   *   kBadValue (limits, fixed joint, link frame), kInvalidState (moving
   *   the root or a link frame), kDuplicateName, kCycle, kUnknownClass,
   *   kUnknownRelation (removing a relation that does not exist) and the
   *   spec errors), each located `update line N, <element>` (or
   *   `update K` for API batches, 1-based). On error the world, the facts
   *   and seq are exactly as before.
   * With a `hook`, rounds of derived-class changes follow the batch's own
   * grounding (see RoundHook) until they settle; kInvalidState (rolled
   * back as below) when they do not within a bound (a cycle the rules
   * layer should have refused).
   *   And kUnsupported (located `update line N` / `update lines N-M` /
   *   `updates 1-K`) when re-grounding a valid batch throws (a geometry
   *   kernel failing on the pair the message names, with its kinds and
   *   poses, or the hook): the batch is rolled back, and the world (frames,
   *   poses, joints, instances by name, derived classes), the facts, seq
   *   and the pending state are as before; later batches give the changes
   *   they would have given had the failed batch never been applied. Ids
   *   of instances the batch had removed are new ones, and frame world
   *   versions move on.
   * Invalidates: FactData/geometry pointers obtained before (also on a
   *   rolled-back batch).
   */
  Expected<ChangeSet> Apply(const UpdateBatch& batch,
                            const RoundHook& hook = RoundHook());
  /**
   * Apply in two steps, for a caller that must make the batch durable
   * before it counts (the store): Prepare validates, applies and re-grounds
   * as Apply does and returns the same changes (or the same errors, with
   * nothing changed), but keeps the batch open: then exactly one of
   * Commit() (the batch counts: seq moves to the returned one) or Abort()
   * (the world, facts, seq and counters are as before Prepare, as after a
   * rolled-back batch) must follow before the next Prepare or Apply. While
   * a batch is open, world() and Facts() show it applied.
   * @pre no batch is open (Prepare, Apply); Commit and Abort: one is.
   */
  Expected<ChangeSet> Prepare(const UpdateBatch& batch,
                              const RoundHook& hook = RoundHook());
  void Commit();
  void Abort();
  /** Whether a prepared batch is open. */
  bool prepared() const;

  /**
   * Installs (or, with an empty function, removes) the hook called before
   * every pair evaluation; for fault-injection tests only.
   */
  void SetEvaluationHookForTesting(EvaluationHook hook);

  /**
   * The facts of a spec, sorted (subject name, object name).
   * @returns kUnknownRelation (located `Engine::Facts`) when no live spec
   *   has that name; the message lists the live ones.
   */
  Expected<std::vector<PairFact>> Facts(const std::string& spec) const;
  /**
   * Reports every value change of the spec's facts in ChangeSet::values
   * from the next Apply on. @returns false for an unknown spec.
   */
  bool WatchValues(const std::string& spec);
  /** The compiled spec, or nullptr. */
  const RelationSpec* FindSpec(const std::string& name) const;
  /** Names of the live specs, in the order they were added. */
  std::vector<std::string> spec_names() const;
  size_t num_facts() const;

  const World& world() const;
  /** seq of the last applied batch (0 before any). */
  uint64_t seq() const;
  /** Counters of the last Apply (or of the initial grounding). */
  const BatchCounters& last_counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semap::incremental

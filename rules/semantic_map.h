// SPDX-License-Identifier: Apache-2.0
// SemanticMap: the maintained map as its users see it — the incremental
// spatial engine and the rules over its facts (rules/evaluator.h), kept
// current together batch by batch. Apply() returns one change set holding
// the spatial changes and the derived ones under the same seq, sorted
// (op, rel, subject, object). Also the glue that other grounders share:
// compiling a scene's rules against its taxonomy and specs, feeding an
// evaluator from change lines, and explaining a fact down to the spatial
// facts with their tests, geometry kinds and values.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/world/world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "rules/rules.h"

namespace semap::rules {

/**
 * The scene's rules compiled against its taxonomy (including the model
 * classes) and relation spec names; nothing when the scene has no rules.
 * Locations read `file:line rules[i]`.
 * @throws Error as Compile().
 */
std::optional<Program> CompileSceneRules(const SceneDescription& scene);

/** Every instance of the world with its model's class. */
void AddInstances(const World& world, Evaluator& evaluator);

/** The relations (spec names) the program's rules read. */
std::set<std::string> RelationsRead(const Program& program);

/** A spec's fact change as the evaluator's base change (value or label). */
BaseChange ToBaseChange(const ChangeLine& line);

/** A derived change as a change-stream line of batch `seq`. */
ChangeLine ToChangeLine(const DerivedChange& change, uint64_t seq);

/** A fact as `semap why` names it: `Office(room_4)`, `near(a, b)`. */
struct FactName {
  std::string pred;
  std::string subject;
  std::string object;  // empty for a unary fact
};
/** @throws Error kParse for text that is not `pred(a)` or `pred(a, b)`. */
FactName ParseFactName(const std::string& text);

/**
 * The spatial engine and the rules, maintained together. Move-only.
 *
 * Invariant: after construction and after every Apply, the engine's facts
 * equal a from-scratch grounding and the derived facts equal the stratified
 * least model of the rules over those facts and the instances' classes.
 */
class SemanticMap {
 public:
  /** Builds the world, grounds the specs, compiles and evaluates the rules.
   * @throws Error (scene, spec and rule errors). */
  explicit SemanticMap(const SceneDescription& scene);
  /** The same on a world already built from `scene` (whose instances may
   * have been released); the specs, rules and taxonomy are the scene's. */
  SemanticMap(World world, const SceneDescription& scene);

  SemanticMap(const SemanticMap&) = delete;
  SemanticMap& operator=(const SemanticMap&) = delete;
  SemanticMap(SemanticMap&&) noexcept;
  SemanticMap& operator=(SemanticMap&&) noexcept;
  ~SemanticMap();

  /** Spatial and derived facts, seq 0, all `+`. */
  incremental::ChangeSet InitialGrounding() const;

  /** Engine::Apply, then the rules; derived changes join the change set
   * under the same seq. On error nothing changed. */
  Expected<incremental::ChangeSet> Apply(const incremental::UpdateBatch& batch);

  const incremental::Engine& engine() const;
  /** Whether the scene has rules. */
  bool has_rules() const;
  /** The evaluator; @pre has_rules(). */
  const Evaluator& evaluator() const;

  /** Derived facts as change lines (`+`, seq 0), sorted. */
  std::vector<ChangeLine> DerivedFacts() const;

  /**
   * Why `fact` holds (or that it does not): the rule derivation down to the
   * spatial facts, each with its test, geometry kinds and value.
   * @throws Error kUnknownRelation (a predicate that is neither a spec, a
   *   derived predicate nor a class).
   */
  Explanation Why(const FactName& fact) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semap::rules

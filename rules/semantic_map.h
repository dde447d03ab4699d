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
#include "core/query/query_options.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/world/world.h"
#include "incremental/checkpoint.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "rules/rules.h"

namespace semap::rules {

/**
 * The scene's rules compiled against its taxonomy (including the model
 * classes) and relation spec names; nothing when the scene has no rules.
 * Locations read `file:line rules[i]`.
 * @throws Error as Compile(), and as CheckSpecCycles() on the scene's
 *   specs (located `file relations[i]`).
 */
std::optional<Program> CompileSceneRules(const SceneDescription& scene);

/** A spec as the rules see it: its name and the classes its sides select. */
struct SpecClasses {
  std::string name;
  std::string subject_class;  // empty when by names
  std::string object_class;
  std::string location;  // for errors
};
SpecClasses ToSpecClasses(const RelationSpecDesc& desc, std::string location);

/**
 * Refuses specs whose parties depend on their own facts: a spec selecting
 * a class whose members the rules derive (directly or through other specs
 * selecting derived classes) from the spec's facts.
 * @throws Error kCycle located at the first spec of the cycle, naming each
 *   spec, the class it selects and the rules that derive it.
 */
void CheckSpecCycles(const Program& program,
                     const std::vector<SpecClasses>& specs);

/** Whether the rules can change which instances are a `cls`. */
bool HasDerivedMembers(const Program& program, const std::string& cls);

/**
 * Whether a side of the query selects a class the scene's rules give
 * members to (`Office`): such a query runs on a SemanticMap's world, where
 * the rules have been evaluated over the grounded specs.
 * @throws Error as CompileSceneRules.
 */
bool SelectsDerivedClass(const SceneDescription& scene,
                         const ParsedQuery& query);
/** The same with the scene's rules already compiled (CompileSceneRules;
 * nothing when the scene has none), for callers that ask many queries. */
bool SelectsDerivedClass(const std::optional<Program>& program,
                         const ParsedQuery& query);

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
  /** Resumes a map from a checkpoint of a map over the same scene
   * (incremental::TakeCheckpoint of its engine): the same world, spatial
   * and derived facts, and seq, as Engine's resuming constructor. */
  explicit SemanticMap(const incremental::Checkpoint& checkpoint);

  SemanticMap(const SemanticMap&) = delete;
  SemanticMap& operator=(const SemanticMap&) = delete;
  SemanticMap(SemanticMap&&) noexcept;
  SemanticMap& operator=(SemanticMap&&) noexcept;
  ~SemanticMap();

  /** Spatial and derived facts, seq 0, all `+`. Specs selecting derived
   * classes (`class: Office`) have the parties the rules give them. */
  incremental::ChangeSet InitialGrounding() const;

  /** Engine::Apply, then the rules; derived changes join the change set
   * under the same seq. When derived classes change, the parties of the
   * specs selecting them change in further rounds of the same batch until
   * they settle; the change set nets every round. On error (including a
   * new spec refused by CheckSpecCycles) nothing changed. */
  Expected<incremental::ChangeSet> Apply(const incremental::UpdateBatch& batch);
  /** Apply in two steps (Engine::Prepare): the same change set, the batch
   * kept open until Commit() or Abort() (the spatial and derived facts as
   * before Prepare). */
  Expected<incremental::ChangeSet> Prepare(
      const incremental::UpdateBatch& batch);
  void Commit();
  void Abort();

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

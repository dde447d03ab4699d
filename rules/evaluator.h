// SPDX-License-Identifier: Apache-2.0
// Evaluator: keeps the stratified least model of a compiled rule Program
// current while base facts and instances change. Input comes in batches
// (AddInstance, RemoveInstance, Apply), and Commit() brings every derived
// predicate up to date incrementally, stratum by stratum (DRed with a
// goal-directed rederivation check; aggregates per touched group), and
// returns the derived facts that started or stopped holding. Also the
// Explanation of a fact and its text and JSON renderings.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "rules/program.h"

namespace semap::rules {

/** A base fact's value: none, a measured quantity, or a label (e.g. "EC"). */
using Value = std::variant<std::monostate, double, std::string>;

/** One change of a base relation's facts. */
struct BaseChange {
  enum Op { kAdd, kRemove, kChange } op = kAdd;
  std::string rel;
  std::string subject;
  std::string object;
  Value value;
};

/** A derived fact that started ('+') or stopped ('-') holding. */
struct DerivedChange {
  char op = '+';
  std::string rel;
  std::string subject;
  std::string object;  // empty for a unary (class) fact

  friend bool operator==(const DerivedChange&, const DerivedChange&) = default;
};

/**
 * Why a fact holds or does not. For a derived fact that holds: the rule, the
 * variable bindings and one child per body literal. For one that does not:
 * one child per rule with that head, naming the first body literal (left to
 * right, under the head's bindings) for which no binding survives.
 */
struct Explanation {
  enum class Kind {
    kDerived,     // a rule derived the fact (children: the body literals)
    kNotDerived,  // no rule derives it (children: one per rule)
    kRuleFails,   // one rule's first failing literal
    kBase,        // a base relation fact (value)
    kClass,       // class membership through the taxonomy
    kNegation,    // a negated atom with no match
    kComparison,  // a comparison and its values
    kAggregate,   // an aggregate's result and group members
  };
  Kind kind = Kind::kBase;
  bool holds = false;
  std::string pred;
  std::string subject;
  std::string object;
  Value value;
  std::string text;  // one line saying what this node is
  int rule_index = -1;
  std::string rule_text;
  std::string rule_location;
  std::vector<std::pair<std::string, std::string>> bindings;
  std::vector<std::string> members;  // aggregates: the group's members
  std::vector<Explanation> children;

  /** An indented tree, one node a line. */
  std::string ToText() const;
  /** A JSON object with the same content. */
  std::string ToJson() const;
};

/**
 * Maintains the derived facts of a Program. Move-only.
 *
 * A batch is any number of AddInstance/RemoveInstance/Apply calls followed by
 * Commit(). Queries (Holds, IsA, Facts, Members, Explain) answer for the base
 * input applied so far and the derived facts as of the last Commit().
 */
class Evaluator {
 public:
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;
  ~Evaluator();

  explicit Evaluator(Program program);

  /**
   * Adds an instance with its model's class.
   * @throws semap::Error kDuplicateName if the instance exists,
   *   kUnknownClass if `base_class` is not in the schema's taxonomy. Nothing
   *   changes then.
   */
  void AddInstance(const std::string& name, const std::string& base_class);

  /**
   * Removes an instance's class membership; the caller removes its base facts
   * (as BaseChanges) in the same batch.
   * @throws semap::Error kUnknownInstance if it does not exist.
   */
  void RemoveInstance(const std::string& name);

  /**
   * Applies one base change. kAdd of a fact that exists replaces its value;
   * kRemove of a fact that does not exist does nothing; kChange of one that
   * does not exist adds it. Relations no rule reads are kept for Holds() and
   * Explain() only.
   * @throws semap::Error kBadValue for a relation not in the schema,
   *   kNotANumber for a value that is not finite. Nothing changes then.
   */
  void Apply(const BaseChange& change);

  /**
   * Brings the derived facts up to date with the batch.
   * @returns the derived facts that started or stopped holding since the
   *   last Commit, sorted by (op, rel, subject, object); a fact that was
   *   derived and underived within the batch does not appear.
   */
  std::vector<DerivedChange> Commit();

  /**
   * Whether `pred(s[, o])` holds: a class (taxonomy or derived) as IsA, a
   * derived relation, or a base relation fact.
   */
  bool Holds(const std::string& pred, const std::string& s,
             const std::string& o = "") const;

  /** The model class an instance was added with; nothing if unknown. */
  std::optional<std::string> BaseClass(const std::string& instance) const;

  /** Whether `instance` is-a `cls` by its model class or a derived class. */
  bool IsA(const std::string& instance, const std::string& cls) const;

  /**
   * The facts rules derived for head `derived_pred`, sorted; for a unary
   * head, the second of each pair is empty.
   */
  std::vector<std::pair<std::string, std::string>> Facts(
      const std::string& derived_pred) const;

  /** Instances and names that are-a `cls` (taxonomy and derived), sorted. */
  std::vector<std::string> Members(const std::string& cls) const;

  /** Why `pred(s[, o])` holds or not. */
  Explanation Explain(const std::string& pred, const std::string& s,
                      const std::string& o = "") const;

  /** The program being evaluated. */
  const Program& program() const;

  /** Number of base facts held (all relations). */
  size_t num_base_facts() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semap::rules

// SPDX-License-Identifier: Apache-2.0
// The rule language's compiled form: `Compile()` parses rule strings against a
// `Schema` (taxonomy and base relations), checks safety, arity and names,
// stratifies the rules (negation and aggregates only over lower strata) and
// produces an immutable `Program` that an `Evaluator` runs. The language is
// described in docs/rules.md.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace semap::rules {

namespace internal {
struct CompiledProgram;
}  // namespace internal

/** What rules may reference besides their own heads. */
struct Schema {
  /** class -> parent class ("" for a root). */
  std::map<std::string, std::string> taxonomy;
  /** Base binary relations (spec names); their facts carry values. */
  std::vector<std::string> relations;
};

/** A rule that can make instances members of a class, and what it reads. */
struct MemberSource {
  int rule = -1;
  /** The predicates its body reads, transitively (base relations, classes,
   * derived predicates), each mapped to whether some path to it passes a
   * negated atom or an aggregate. */
  std::map<std::string, bool> reads;
};

/** One rule string and where it came from (e.g. `office.yaml:120 rules[3]`). */
struct RuleText {
  std::string text;
  std::string location;
};

/**
 * A compiled, stratified rule set. Immutable value type: copies share the
 * compiled tables. Copyable and movable.
 */
class Program {
 public:
  Program(const Program&) = default;
  Program& operator=(const Program&) = default;
  Program(Program&&) = default;
  Program& operator=(Program&&) = default;
  ~Program();

  /** Number of rules, in the order given to Compile(). */
  int num_rules() const;
  /** The text of rule `i` as given. @pre 0 <= i < num_rules(). */
  const std::string& rule_text(int i) const;
  /** The location of rule `i` as given. @pre 0 <= i < num_rules(). */
  const std::string& rule_location(int i) const;
  /** The head predicate of rule `i`. @pre 0 <= i < num_rules(). */
  const std::string& rule_head(int i) const;

  /**
   * Strata in evaluation order; each holds the indices of the rules that are
   * evaluated together (one strongly connected component of the dependency
   * graph, so recursive rules share a stratum).
   */
  std::vector<std::vector<int>> strata() const;
  /** Whether a stratum's rules depend on each other (recursion). */
  bool stratum_is_recursive(int stratum) const;

  /** Unary rule heads, sorted. */
  std::vector<std::string> derived_classes() const;
  /** Binary rule heads, sorted. */
  std::vector<std::string> derived_relations() const;
  /** Base relations that some rule body references, sorted. */
  std::vector<std::string> relations_used() const;
  /** Taxonomy classes that some rule body references, sorted. */
  std::vector<std::string> classes_used() const;
  /** Whether `pred` is the head of some rule. */
  bool IsDerived(const std::string& pred) const;

  /**
   * Whether predicate `pred` depends, transitively, on `on` (a base relation,
   * a class or a derived predicate). A class atom `C(x)` depends on the class
   * `C` itself (model classes through the taxonomy) and on the rule heads that
   * are subclasses of C.
   * @param through_negation if not null, set to true when some dependency
   *   path passes a negated atom or an aggregate (so adding facts of `on` can
   *   remove facts of `pred`), false otherwise.
   * @returns false when `pred` or `on` is unknown.
   */
  bool DependsOn(const std::string& pred, const std::string& on,
                 bool* through_negation = nullptr) const;

  /**
   * Every predicate `pred` depends on, transitively (base relations,
   * classes, derived predicates), each mapped to whether some dependency
   * path to it passes a negated atom or an aggregate. Empty for a predicate
   * that no rule derives.
   */
  std::map<std::string, bool> Dependencies(const std::string& pred) const;

  /**
   * The rules that can change which instances are a `cls`: those whose head
   * is `cls` or a subclass of it, unless the body already requires the
   * head's variable to be a `cls` (a positive class atom at or below `cls`
   * on it, as `Office(r) :- Room(r), ...` for `cls` Room). In rule order.
   */
  std::vector<MemberSource> MemberSources(const std::string& cls) const;

  /** The schema the program was compiled against. */
  const Schema& schema() const;

  /** Internal: the compiled tables, for the evaluator. */
  const internal::CompiledProgram& compiled() const { return *compiled_; }

 private:
  friend Program Compile(const std::vector<RuleText>&, const Schema&);
  explicit Program(std::shared_ptr<const internal::CompiledProgram> compiled);

  std::shared_ptr<const internal::CompiledProgram> compiled_;
};

/**
 * Parses, checks and stratifies `rules` against `schema`.
 * @throws semap::Error with `location` set to the offending rule's location
 *   and a message saying what is wrong and at which column:
 *   - kParse: syntax error;
 *   - kBadValue: unsafe variable, head that is a base relation, head arity
 *     other than 1 or 2, arity mismatch between uses of a predicate, value
 *     argument on a derived predicate, unknown binary predicate;
 *   - kUnknownClass: unknown unary predicate (neither a taxonomy class nor a
 *     rule head), or a taxonomy parent that is not a class;
 *   - kCycle: a cycle through negation or an aggregate (the message names
 *     every rule in the cycle by location), or a cycle in the taxonomy;
 *   - kUnsupported: a construct beyond the limits (negation inside an
 *     aggregate, more than 32 variables in a rule, more than 4 columns in an
 *     aggregate's group, members and value).
 */
Program Compile(const std::vector<RuleText>& rules, const Schema& schema);

}  // namespace semap::rules

// SPDX-License-Identifier: Apache-2.0
// Taxonomy: the class hierarchy (the T-box's subclass tree). Each class has at
// most one parent; IsA answers "is `cls` the class `ancestor` or below it" in
// constant time from pre-order intervals that are rebuilt lazily after the
// hierarchy changes. Classes are never removed, so their indices are stable.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/error.h"

namespace semap {

/**
 * A forest of named classes.
 *
 * A class is either declared (AddClass) or implicit: named as a parent, or
 * introduced by EnsureClass (the World calls it for the class of every model
 * it adds). An implicit class is a root until a later AddClass declares it
 * and may give it a parent then; a declared class keeps its parent for good.
 *
 * Thread safety: none. IsA() is const but may rebuild the lazy interval
 * table after a change, so concurrent readers must be serialised.
 */
class Taxonomy {
 public:
  // Copyable and movable value type.
  Taxonomy() = default;
  Taxonomy(const Taxonomy&) = default;
  Taxonomy& operator=(const Taxonomy&) = default;
  Taxonomy(Taxonomy&&) = default;
  Taxonomy& operator=(Taxonomy&&) = default;

  /**
   * Declares `name` as a subclass of `parent` (a root when `parent` is
   * empty). An unknown parent is added as an implicit root. Declaring a
   * class again with the same parent is a no-op.
   * @returns kBadValue (empty name), kDuplicateName (already declared with a
   *   different parent), kCycle (`parent` is `name` or one of its
   *   subclasses); the taxonomy unchanged on error.
   * Invalidates: the IsA table (rebuilt on the next query).
   */
  Expected<void> AddClass(const std::string& name,
                          const std::string& parent = "");

  /**
   * Adds `name` as an implicit root if it is not known; no-op otherwise.
   * @returns the class index. @pre !name.empty()
   */
  int EnsureClass(const std::string& name);

  bool Contains(const std::string& name) const {
    return index_of_.count(name) != 0;
  }
  /** The index of `name`, if known. */
  std::optional<int> Find(const std::string& name) const;

  /**
   * True when `cls` is `ancestor` or one of its (transitive) subclasses.
   * False when either is unknown. O(1) after the first query that follows a
   * change.
   */
  bool IsA(const std::string& cls, const std::string& ancestor) const;
  /** IsA on indices. @pre both are valid indices */
  bool IsA(int cls, int ancestor) const;

  /** All proper subclasses of `cls`, transitive, in pre-order (declaration
   * order among siblings). Empty when `cls` is unknown. */
  std::vector<std::string> Subclasses(const std::string& cls) const;

  /** The parent of `cls`; nullopt for roots and unknown classes. */
  std::optional<std::string> parent(const std::string& cls) const;
  /** True when `cls` was declared by AddClass (not only implied). */
  bool is_declared(const std::string& cls) const;

  /** All class names in the order they became known. */
  const std::vector<std::string>& classes() const { return names_; }
  size_t num_classes() const { return names_.size(); }
  const std::string& name(int cls) const { return names_.at(cls); }

 private:
  int Insert(const std::string& name);
  void Rebuild() const;

  std::vector<std::string> names_;
  std::vector<int> parent_;  // -1 for roots
  std::vector<bool> declared_;
  std::unordered_map<std::string, int> index_of_;
  // Lazy pre-order intervals: cls IsA a <=> enter[a] <= enter[cls] < leave[a].
  mutable std::vector<int> enter_;
  mutable std::vector<int> leave_;
  mutable std::vector<int> order_;  // class indices in pre-order
  mutable bool stale_ = true;
};

}  // namespace semap

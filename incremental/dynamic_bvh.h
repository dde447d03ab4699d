// SPDX-License-Identifier: Apache-2.0
// DynamicBvh, the broad phase of incremental grounding: a dynamic AABB tree in
// the manner of Box2D's b2DynamicTree and Bullet's btDbvt. Nodes live in one
// flat vector addressed by integer index, with a free list and no pointers.
// Each leaf keeps the caller's tight box and a fat box (tight plus a margin);
// a move that stays inside the fat box touches no node, and one that leaves
// it removes and reinserts the leaf (sibling by surface-area heuristic, then
// rotations on the way up). Queries report every leaf whose fat box meets a
// box or a segment, through a template visitor that never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/id.h"
#include "core/geometry/mesh.h"

namespace semap::incremental {

struct BvhLeafTag;
/** Handle of one leaf of a DynamicBvh; stable until the leaf is removed. */
using BvhLeafId = Id<BvhLeafTag>;

/** Default fat-box margin in metres, added on every side of a tight box. */
inline constexpr double kDefaultBvhMargin = 0.05;
/**
 * A fat box that has grown beyond the tight box plus this many margins (the
 * object shrank, or was refitted with a smaller margin) is re-fattened on the
 * next Move, so that stale slack does not pile up.
 */
inline constexpr double kBvhMaxSlackMargins = 4.0;

/** How the tree restores its shape after an insertion or removal. */
enum class BvhRotation {
  kNone,         // no rotations: insertion order decides the shape
  kHeight,       // AVL-style rotations on height (Box2D 2.4's Balance)
  kSurfaceArea,  // grandchild/uncle swaps that reduce surface area (Box2D 3)
};

struct DynamicBvhOptions {
  /** Fat-box margin in metres (>= 0). 0 reinserts on every real move. */
  double margin = kDefaultBvhMargin;
  /** kSurfaceArea measured best (bench/README.md): AVL keeps height but
   * doubles the SAH cost on scattered boxes; kNone is O(n) deep on sorted
   * input. */
  BvhRotation rotation = BvhRotation::kSurfaceArea;
};

/** What one query did. */
struct BvhQueryStats {
  int nodes_visited = 0;    // nodes whose box was tested
  int leaves_reported = 0;  // visitor calls
};

/** Cumulative counts of the mutators since construction or Clear(). */
struct DynamicBvhCounters {
  uint64_t insertions = 0;
  uint64_t removals = 0;
  uint64_t moves = 0;
  uint64_t reinsertions = 0;  // moves that changed the tree
  uint64_t rotations = 0;
};

namespace internal {

// Closed-box overlap (touching counts), the test every query uses.
inline bool Overlaps(const Aabb3& a, const Aabb3& b) {
  return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() &&
         a.min.y() <= b.max.y() && b.min.y() <= a.max.y() &&
         a.min.z() <= b.max.z() && b.min.z() <= a.max.z();
}

// True when `inner` lies inside `outer` (boundaries included).
inline bool Contains(const Aabb3& outer, const Aabb3& inner) {
  return outer.min.x() <= inner.min.x() && outer.min.y() <= inner.min.y() &&
         outer.min.z() <= inner.min.z() && inner.max.x() <= outer.max.x() &&
         inner.max.y() <= outer.max.y() && inner.max.z() <= outer.max.z();
}

// A segment prepared for slab tests against many boxes.
struct Segment {
  Vec3 origin;
  Vec3 direction;
  Vec3 inv_direction;  // 1/d per axis; unused where d is 0
  double max_t;
};

// True when origin + t * direction, t in [0, max_t], meets the closed box.
inline bool SegmentHitsBox(const Segment& s, const Aabb3& b) {
  double t0 = 0.0;
  double t1 = s.max_t;
  for (int k = 0; k < 3; ++k) {
    if (s.direction[k] == 0.0) {
      if (s.origin[k] < b.min[k] || s.origin[k] > b.max[k]) return false;
      continue;
    }
    double ta = (b.min[k] - s.origin[k]) * s.inv_direction[k];
    double tb = (b.max[k] - s.origin[k]) * s.inv_direction[k];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta;
    if (tb < t1) t1 = tb;
    if (t0 > t1) return false;
  }
  return true;
}

// Depth-first stack for queries: lives on the C++ stack and spills to the
// heap only when a tree is deeper than kInline (possible with kNone).
class NodeStack {
 public:
  NodeStack() = default;
  NodeStack(const NodeStack&) = delete;
  NodeStack& operator=(const NodeStack&) = delete;

  bool empty() const { return size_ == 0; }
  void push(int32_t i) {
    if (size_ < kInline) {
      inline_[size_++] = i;
    } else {
      spill_.push_back(i);
      ++size_;
    }
  }
  int32_t pop() {
    --size_;
    if (size_ < kInline) return inline_[size_];
    const int32_t i = spill_.back();
    spill_.pop_back();
    return i;
  }

 private:
  static constexpr size_t kInline = 128;
  std::array<int32_t, kInline> inline_;
  std::vector<int32_t> spill_;
  size_t size_ = 0;
};

// Calls visit(user_id); true when the query should go on.
template <class Visitor>
inline bool Report(Visitor& visit, uint32_t user_id) {
  if constexpr (std::is_convertible_v<std::invoke_result_t<Visitor&, uint32_t>,
                                      bool>) {
    return static_cast<bool>(visit(user_id));
  } else {
    visit(user_id);
    return true;
  }
}

}  // namespace internal

/**
 * A dynamic bounding-volume hierarchy of axis-aligned boxes, each leaf
 * carrying a uint32_t user id. Not thread-safe for concurrent mutation;
 * const queries may run concurrently with each other.
 */
class DynamicBvh {
 public:
  // A value type: copies are independent trees; leaf ids stay valid in both.
  DynamicBvh(const DynamicBvh&) = default;
  DynamicBvh& operator=(const DynamicBvh&) = default;
  DynamicBvh(DynamicBvh&&) = default;
  DynamicBvh& operator=(DynamicBvh&&) = default;
  ~DynamicBvh() = default;

  /** @pre options.margin is finite and >= 0 (SEMAP_DEMAND). */
  explicit DynamicBvh(DynamicBvhOptions options = {});

  /**
   * Adds a leaf whose fat box is `box` grown by the margin.
   * @param box tight box, finite and not empty (SEMAP_DEMAND).
   * @param user_id payload reported by queries; need not be unique.
   * @returns the leaf's handle. Invalidates no other handle.
   */
  BvhLeafId Insert(const Aabb3& box, uint32_t user_id);

  /**
   * Removes a leaf. @pre `leaf` is live (SEMAP_DEMAND). Invalidates `leaf`.
   */
  void Remove(BvhLeafId leaf);

  /**
   * Sets a leaf's tight box. When the box stays inside the fat box (and the
   * fat box is not more than kBvhMaxSlackMargins margins too large) nothing
   * but the stored tight box changes; otherwise the leaf is reinserted with
   * a new fat box.
   * @pre `leaf` is live; `box` is finite and not empty (SEMAP_DEMAND).
   * @returns true when the tree changed (the leaf was reinserted).
   */
  bool Move(BvhLeafId leaf, const Aabb3& box);

  /**
   * Re-fattens every leaf to its tight box plus the margin and recomputes
   * every internal box. Keeps the topology and every handle.
   */
  void Refit();

  /**
   * Rebuilds the tree top-down from its leaves (median split of the centres
   * along the widest axis), the better shape for a bulk load. Keeps every
   * leaf handle and fat box.
   */
  void Rebuild();

  /** Removes every leaf; invalidates every handle. Resets the counters. */
  void Clear();

  /**
   * Calls `visit(user_id)` for every leaf whose fat box overlaps `box`
   * (closed boxes: touching counts), in no fixed order. A visitor that
   * returns bool stops the query by returning false. Allocates nothing for
   * trees up to 128 levels deep.
   */
  template <class Visitor>
  BvhQueryStats Query(const Aabb3& box, Visitor&& visit) const;

  /**
   * Calls `visit(user_id)` for every leaf whose fat box the segment
   * origin + t * direction, t in [0, max_t], meets. `direction` need not be
   * unit; max_t scales with it. Same visitor rules as Query.
   * @pre origin, direction finite; max_t >= 0 (SEMAP_DEMAND).
   */
  template <class Visitor>
  BvhQueryStats RayCast(const Vec3& origin, const Vec3& direction, double max_t,
                        Visitor&& visit) const;

  /** True when `leaf` is a live leaf of this tree. */
  bool is_live(BvhLeafId leaf) const;
  /** @pre is_live(leaf) (SEMAP_DEMAND) for these three accessors. */
  const Aabb3& fat_box(BvhLeafId leaf) const;
  const Aabb3& tight_box(BvhLeafId leaf) const;
  uint32_t user_id(BvhLeafId leaf) const;

  int num_leaves() const { return num_leaves_; }
  /** Live nodes, leaves and internal. */
  int num_nodes() const { return num_leaves_ == 0 ? 0 : 2 * num_leaves_ - 1; }
  /** Slots in the node pool, live or free. */
  int capacity() const { return static_cast<int>(nodes_.size()); }
  /** Levels below the root; 0 for a single leaf, -1 when empty. */
  int height() const;
  double margin() const { return options_.margin; }
  const DynamicBvhOptions& options() const { return options_; }
  const DynamicBvhCounters& counters() const { return counters_; }
  /** Root's fat box; empty when the tree is. */
  Aabb3 bounds() const;
  /**
   * Sum of the internal nodes' surface areas over the root's: the SAH cost
   * of a query, lower is better (0 with fewer than two leaves).
   */
  double AreaRatio() const;
  /** Largest height difference between two siblings. */
  int MaxImbalance() const;

  /**
   * Checks every invariant: parent and child links agree, leaves have height
   * 0 and internal nodes 1 + the higher child, every internal box is exactly
   * the union of its children, every fat box contains its tight box, and the
   * live and free nodes account for the whole pool.
   * @returns empty when all hold, else a sentence naming the node and the
   * broken invariant. For tests; O(nodes).
   */
  std::string Validate() const;

 private:
  static constexpr int32_t kNull = -1;

  struct Node {
    Aabb3 box;               // fat box for a leaf, union of children otherwise
    int32_t parent = kNull;  // next free slot while on the free list
    int32_t child1 = kNull;
    int32_t child2 = kNull;
    int32_t height = -1;  // 0 leaf, > 0 internal, -1 free
    uint32_t user_id = 0;
    uint32_t generation = 0;  // bumped when the slot is freed
    bool is_leaf() const { return child1 == kNull; }
  };

  int32_t AllocateNode();
  void FreeNode(int32_t i);
  Aabb3 Fatten(const Aabb3& tight) const;
  void InsertLeaf(int32_t leaf);
  void RemoveLeaf(int32_t leaf);
  // Refits boxes and heights from `i` to the root, rotating on the way.
  void RefitUpwards(int32_t i);
  void ReplaceChild(int32_t parent, int32_t old_child, int32_t new_child);
  int32_t BalanceHeight(int32_t a);
  void RotateSurfaceArea(int32_t a);
  void RefitNode(int32_t i);
  int32_t BuildTopDown(std::vector<int32_t>& leaves, size_t begin, size_t end);
  int32_t CheckedIndex(BvhLeafId leaf) const;

  DynamicBvhOptions options_;
  std::vector<Node> nodes_;
  std::vector<Aabb3> tight_;  // per slot; meaningful for leaves only
  int32_t root_ = kNull;
  int32_t free_list_ = kNull;
  int num_leaves_ = 0;
  DynamicBvhCounters counters_;
};

template <class Visitor>
BvhQueryStats DynamicBvh::Query(const Aabb3& box, Visitor&& visit) const {
  BvhQueryStats stats;
  if (root_ == kNull) return stats;
  internal::NodeStack stack;
  stack.push(root_);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.pop()];
    ++stats.nodes_visited;
    if (!internal::Overlaps(node.box, box)) continue;
    if (node.is_leaf()) {
      ++stats.leaves_reported;
      if (!internal::Report(visit, node.user_id)) return stats;
    } else {
      stack.push(node.child2);
      stack.push(node.child1);
    }
  }
  return stats;
}

template <class Visitor>
BvhQueryStats DynamicBvh::RayCast(const Vec3& origin, const Vec3& direction,
                                  double max_t, Visitor&& visit) const {
  SEMAP_DEMAND(origin.allFinite() && direction.allFinite() && max_t >= 0.0);
  BvhQueryStats stats;
  if (root_ == kNull) return stats;
  internal::Segment segment{origin, direction, direction.cwiseInverse(), max_t};
  internal::NodeStack stack;
  stack.push(root_);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.pop()];
    ++stats.nodes_visited;
    if (!internal::SegmentHitsBox(segment, node.box)) continue;
    if (node.is_leaf()) {
      ++stats.leaves_reported;
      if (!internal::Report(visit, node.user_id)) return stats;
    } else {
      stack.push(node.child2);
      stack.push(node.child1);
    }
  }
  return stats;
}

}  // namespace semap::incremental

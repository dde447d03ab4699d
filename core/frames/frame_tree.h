// SPDX-License-Identifier: Apache-2.0
// FrameTree: the persistent tree of named frames that replaces tf2's buffer.
// Each frame has one parent and a relative pose X_PF; the root "map" exists
// from construction. World poses X_WF are cached and computed lazily; a change
// marks the frame and its descendants dirty and bumps their world versions, so
// caches elsewhere can test their validity by comparing a stored version.
// Storage is flat (one slot per frame, index + generation ids, intrusive child
// lists, a string -> index map) so that a million frames stay cheap.
#pragma once

#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/error.h"
#include "core/common/id.h"
#include "core/common/pose.h"

namespace semap {

/** What Reparent keeps fixed. */
enum class KeepPose {
  kWorld,     // the frame stays where it is in the world; X_PF is recomputed
  kRelative,  // X_PF is kept; the frame moves with its new parent
};

/**
 * A tree of named frames with relative poses and cached world poses.
 *
 * Ids: a FrameId is a slot index plus a generation. Removing a frame bumps
 * its slot's generation, so an id kept from before the removal is detected as
 * stale (contains() is false, mutators fail with kUnknownFrame) even after
 * the slot is reused by a new frame.
 *
 * Versions: world_version(f) changes whenever the world pose of f may have
 * changed. Versions come from one counter for the whole tree, so a new value
 * is larger than every value handed out before; the maximum of several
 * frames' versions therefore changes whenever any of them does. A cache
 * keeps the version it read together with data computed from world_pose(f)
 * (with no mutation in between) and is valid while the version is equal.
 *
 * Accessors taking a FrameId require a live id (@pre contains(id)); they
 * abort through SEMAP_DEMAND on a stale or invalid id. Mutators validate
 * everything first and, on error, return it and leave the tree unchanged.
 *
 * Thread safety: none. world_pose() is const but fills the lazy cache, so
 * even concurrent readers must be serialised.
 */
class FrameTree {
 public:
  // Copyable and movable value type.
  FrameTree(const FrameTree&) = default;
  FrameTree& operator=(const FrameTree&) = default;
  FrameTree(FrameTree&&) = default;
  FrameTree& operator=(FrameTree&&) = default;

  /** The name of the root frame. */
  static constexpr const char* kRootName = "map";

  /** A tree holding only the root frame "map" at the identity. */
  FrameTree();

  /** Reserves room for `num_frames` frames (slots and name table). */
  void Reserve(size_t num_frames);

  /**
   * Adds a frame named `name` below `parent` at X_PF.
   * @returns the new id, or an error and the tree unchanged:
   *   kBadValue (empty name, or X_PF finite but not a rigid transform),
   *   kDuplicateName (a live frame already has the name), kUnknownFrame
   *   (parent invalid or stale), kNotANumber (X_PF not finite).
   * Invalidates: nothing that exists (no world version changes).
   */
  Expected<FrameId> AddFrame(const std::string& name, FrameId parent,
                             const Transform& X_PF);

  /** The live frame named `name`, if any. */
  std::optional<FrameId> Find(const std::string& name) const;

  /** True when `id` names a live frame (valid index, current generation). */
  bool contains(FrameId id) const;

  FrameId root() const { return FrameId::FromIndex(0, 0); }
  bool is_root(FrameId id) const { return id.index() == 0; }
  size_t num_frames() const { return num_frames_; }

  /** @pre contains(f) */
  const std::string& name(FrameId f) const;
  /** The parent, or an invalid id for the root. @pre contains(f) */
  FrameId parent(FrameId f) const;
  /** Children in insertion order (a reparented frame goes last). */
  std::vector<FrameId> children(FrameId f) const;
  /** X_PF. The reference is valid until the tree is next mutated. */
  const Transform& relative_pose(FrameId f) const;
  /**
   * X_WF, computed on demand from the relative poses of f and its ancestors
   * and cached. The reference is valid until the tree is next mutated.
   * @pre contains(f)
   */
  const Transform& world_pose(FrameId f) const;
  /**
   * Changes whenever world_pose(f) may have changed: two reads return the
   * same value only if the world pose is the same. Reading computes the
   * world pose if it is dirty (so that any later change bumps the version
   * again). @pre contains(f)
   */
  uint64_t world_version(FrameId f) const;

  /** True when `ancestor` is a proper ancestor of `f` (false for f itself).
   * O(depth of f). @pre both live. */
  bool IsAncestor(FrameId ancestor, FrameId f) const;

  /** f and all its descendants, parents before children (pre-order). */
  std::vector<FrameId> Subtree(FrameId f) const;

  /**
   * Sets X_PF.
   * @returns kUnknownFrame (stale/invalid f), kInvalidState (f is the
   *   root), kNotANumber, kBadValue (non-rigid); the tree unchanged on
   *   error.
   * Invalidates: world poses and world versions of f and its descendants.
   */
  Expected<void> SetRelativePose(FrameId f, const Transform& X_PF);

  /**
   * Sets X_PF so that the world pose becomes X_WF.
   * @returns as SetRelativePose.
   * Invalidates: as SetRelativePose.
   */
  Expected<void> SetWorldPose(FrameId f, const Transform& X_WF);

  /**
   * Puts back the world pose f had before a change that is being undone,
   * keeping X_PF: after a KeepPose::kWorld reparent the cached X_WF is the
   * one the frame had, which can differ from X_WP * X_PF in the last bits,
   * so recomputing it would not give the same bits back. Computes the
   * ancestors' world poses first.
   * @pre contains(f), f is not the root; X_WF is the world pose f had with
   *   its current X_PF and ancestors (what undoing makes true).
   * Invalidates: world versions of f and its descendants, and the world
   *   poses of its descendants (restore parents before children).
   */
  void RestoreWorldPose(FrameId f, const Transform& X_WF);

  /**
   * Moves f (with its subtree) below `new_parent`. With KeepPose::kWorld the
   * relative pose is recomputed so that f does not move in the world (world
   * versions are not changed); with kRelative X_PF is kept and f's subtree
   * moves with the new parent. Reparenting to the current parent is a no-op.
   * @returns kUnknownFrame (f or new_parent stale/invalid), kInvalidState
   *   (f is the root), kCycle (new_parent is f or one of its descendants); the tree unchanged
   *   on error.
   * Invalidates: kRelative: world poses and versions of f's subtree.
   *   kWorld: nothing.
   */
  Expected<void> Reparent(FrameId f, FrameId new_parent, KeepPose keep);

  /**
   * Removes f and all its descendants; their ids become stale and their
   * names free.
   * @returns the removed ids (pre-order, f first), or kUnknownFrame (stale
   *   or invalid) / kInvalidState (the root) with the tree unchanged.
   */
  Expected<std::vector<FrameId>> RemoveSubtree(FrameId f);

  /**
   * Checks that X is finite (kNotANumber) and rigid (kBadValue); `location`
   * goes into the error.
   */
  static Expected<void> CheckTransform(const Transform& X,
                                       const std::string& location);

  /** Forward range over the live frames in slot order. */
  class FrameRange {
   public:
    class iterator {
     public:
      using iterator_category = std::forward_iterator_tag;
      using value_type = FrameId;
      using difference_type = std::ptrdiff_t;
      using pointer = const FrameId*;
      using reference = FrameId;

      iterator() = default;
      FrameId operator*() const {
        return FrameId::FromIndex(index_, (*tree_).generation_[index_]);
      }
      iterator& operator++() {
        ++index_;
        Skip();
        return *this;
      }
      iterator operator++(int) {
        iterator old = *this;
        ++*this;
        return old;
      }
      friend bool operator==(const iterator& a, const iterator& b) {
        return a.index_ == b.index_;
      }

     private:
      friend class FrameRange;
      iterator(const FrameTree* tree, uint32_t index)
          : tree_(tree), index_(index) {
        Skip();
      }
      void Skip() {
        while (index_ < tree_->alive_.size() && !tree_->alive_[index_]) {
          ++index_;
        }
      }
      const FrameTree* tree_ = nullptr;
      uint32_t index_ = 0;
    };

    iterator begin() const { return iterator(tree_, 0); }
    iterator end() const {
      return iterator(tree_, static_cast<uint32_t>(tree_->alive_.size()));
    }

   private:
    friend class FrameTree;
    explicit FrameRange(const FrameTree* tree) : tree_(tree) {}
    const FrameTree* tree_;
  };

  /** The live frames (root first, then by slot index). The range is
   * invalidated by AddFrame and RemoveSubtree. */
  FrameRange frames() const { return FrameRange(this); }

 private:
  static constexpr uint32_t kNone = 0xffffffffu;

  // kUnknownFrame naming `what` when id is not live.
  Expected<void> CheckLive(FrameId id, const char* what,
                           const std::string& location) const;
  std::string Describe(FrameId id) const;
  void Link(uint32_t child, uint32_t parent);
  void Unlink(uint32_t child);
  // Marks i and its descendants dirty with a new version; stops below frames
  // that are already dirty (their descendants are dirty too).
  void Invalidate(uint32_t i);
  void Demand(FrameId f) const;

  // Slot tables, indexed by FrameId::index().
  std::vector<std::string> names_;
  std::vector<uint32_t> parent_;
  std::vector<uint32_t> first_child_;
  std::vector<uint32_t> last_child_;
  std::vector<uint32_t> next_sibling_;
  std::vector<uint32_t> prev_sibling_;
  std::vector<uint32_t> generation_;
  std::vector<uint8_t> alive_;
  std::vector<Transform> X_PF_;
  std::vector<uint64_t> world_version_;
  // Lazy cache. Invariant: a dirty frame's descendants are all dirty.
  mutable std::vector<Transform> X_WF_;
  mutable std::vector<uint8_t> dirty_;
  mutable std::vector<uint32_t> scratch_;

  std::unordered_map<std::string, uint32_t> index_of_;
  std::vector<uint32_t> free_slots_;
  size_t num_frames_ = 0;
  uint64_t next_version_ = 1;
};

}  // namespace semap

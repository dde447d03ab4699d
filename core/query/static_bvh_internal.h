// SPDX-License-Identifier: Apache-2.0
// A static bounding-volume hierarchy over a fixed list of axis-aligned boxes,
// built once (Morton order, median splits) and then only traversed: the broad phase of
// one-shot queries (query.cpp). A node's box is the union of the boxes below
// it, so any test that is monotone in the box (overlap, "contains this
// box") prunes whole subtrees. Boxes may be flat or unbounded (infinite
// coordinates); empty boxes are kept but never reported by overlap tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "core/geometry/mesh.h"

namespace semap::internal {

class StaticBvh {
 public:
  // Copyable and movable value type.
  StaticBvh() = default;
  StaticBvh(const StaticBvh&) = default;
  StaticBvh& operator=(const StaticBvh&) = default;
  StaticBvh(StaticBvh&&) = default;
  StaticBvh& operator=(StaticBvh&&) = default;

  static constexpr uint32_t kLeafSize = 4;

  struct Node {
    Aabb3 box;
    // Leaf: items_[first, first + count). Inner: children left, left + 1.
    uint32_t first = 0;
    uint32_t count = 0;
    uint32_t left = 0;
    bool is_leaf() const { return count > 0; }
  };

  /**
   * Builds over boxes[i] for item i: items sorted along a Morton curve of
   * their box centres, then split at the median, node boxes bottom-up, so
   * the build is one sort plus linear work.
   */
  explicit StaticBvh(std::vector<Aabb3> boxes) : boxes_(std::move(boxes)) {
    const uint32_t n = static_cast<uint32_t>(boxes_.size());
    items_.resize(n);
    if (n == 0) return;
    std::vector<Vec3> centres(n);
    Aabb3 bounds;
    for (uint32_t i = 0; i < n; ++i) {
      Vec3 c = 0.5 * (boxes_[i].min + boxes_[i].max);
      // Unbounded or empty boxes sort as if centred at the origin.
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(c[a])) c[a] = 0.0;
      }
      centres[i] = c;
      bounds.Extend(c);
    }
    const Vec3 extent = bounds.max - bounds.min;
    std::vector<std::pair<uint32_t, uint32_t>> keyed(n);
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t key = 0;
      for (int a = 0; a < 3; ++a) {
        const double t =
            extent[a] > 0 ? (centres[i][a] - bounds.min[a]) / extent[a] : 0.0;
        key |= Spread(static_cast<uint32_t>(std::clamp(t, 0.0, 1.0) * 1023.0))
               << a;
      }
      keyed[i] = {key, i};
    }
    std::sort(keyed.begin(), keyed.end());
    for (uint32_t i = 0; i < n; ++i) items_[i] = keyed[i].second;
    nodes_.reserve(2 * (n / kLeafSize + 1));
    nodes_.push_back(Node{});
    Build(0, 0, n);
  }

  size_t size() const { return boxes_.size(); }
  const Aabb3& box(uint32_t item) const { return boxes_[item]; }
  const std::vector<Node>& nodes() const { return nodes_; }
  uint32_t item(uint32_t slot) const { return items_[slot]; }

  /**
   * Depth-first visit: `node_test(box)` says whether a subtree with that
   * bounding box may hold a hit; `leaf(item)` is called for every item of
   * every accepted leaf (the caller tests the item's own box).
   */
  template <class NodeTest, class Leaf>
  void Visit(NodeTest&& node_test, Leaf&& leaf) const {
    if (nodes_.empty()) return;
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!node_test(n.box)) continue;
      if (n.is_leaf()) {
        for (uint32_t s = n.first; s < n.first + n.count; ++s) leaf(items_[s]);
      } else {
        stack[top++] = n.left + 1;
        stack[top++] = n.left;
      }
    }
  }

 private:
  // Spreads the low 10 bits of v to every third bit.
  static uint32_t Spread(uint32_t v) {
    v &= 0x3ffu;
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
  }

  // Depth is log2(n / kLeafSize) + 1 (median splits), well within the
  // traversal stack for any n that fits in memory.
  void Build(uint32_t node, uint32_t first, uint32_t count) {
    if (count <= kLeafSize) {
      Aabb3 box;
      for (uint32_t s = first; s < first + count; ++s) {
        box.Extend(boxes_[items_[s]]);
      }
      nodes_[node].box = box;
      nodes_[node].first = first;
      nodes_[node].count = count;
      return;
    }
    const uint32_t half = count / 2;
    const uint32_t left = static_cast<uint32_t>(nodes_.size());
    nodes_[node].left = left;
    nodes_.push_back(Node{});
    nodes_.push_back(Node{});
    Build(left, first, half);
    Build(left + 1, first + half, count - half);
    Aabb3 box = nodes_[left].box;
    box.Extend(nodes_[left + 1].box);
    nodes_[node].box = box;
  }

  std::vector<Aabb3> boxes_;
  std::vector<uint32_t> items_;
  std::vector<Node> nodes_;
};

}  // namespace semap::internal

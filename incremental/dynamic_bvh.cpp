// SPDX-License-Identifier: Apache-2.0
// DynamicBvh's mutators, its top-down rebuild and its invariant check. The
// insertion descent and the height rotations follow the published design of
// Box2D's b2DynamicTree (2.4), with surface area in place of perimeter; the
// surface-area rotations are the grandchild/uncle swaps of Box2D 3.
#include "incremental/dynamic_bvh.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace semap::incremental {
namespace {

double SurfaceArea(const Aabb3& b) {
  const Vec3 d = b.max - b.min;
  return 2.0 * (d.x() * d.y() + d.y() * d.z() + d.z() * d.x());
}

Aabb3 Union(const Aabb3& a, const Aabb3& b) {
  Aabb3 u;
  u.min = a.min.cwiseMin(b.min);
  u.max = a.max.cwiseMax(b.max);
  return u;
}

bool IsUsableBox(const Aabb3& b) {
  return b.min.allFinite() && b.max.allFinite() && !b.is_empty();
}

Aabb3 Grown(const Aabb3& b, double by) {
  Aabb3 g;
  g.min = b.min - Vec3::Constant(by);
  g.max = b.max + Vec3::Constant(by);
  return g;
}

}  // namespace

DynamicBvh::DynamicBvh(DynamicBvhOptions options) : options_(options) {
  SEMAP_DEMAND(std::isfinite(options_.margin) && options_.margin >= 0.0);
}

int32_t DynamicBvh::AllocateNode() {
  if (free_list_ == kNull) {
    nodes_.emplace_back().height = 0;
    tight_.emplace_back();
    return static_cast<int32_t>(nodes_.size() - 1);
  }
  const int32_t i = free_list_;
  Node& n = nodes_[i];
  free_list_ = n.parent;
  n.parent = kNull;
  n.child1 = kNull;
  n.child2 = kNull;
  n.height = 0;
  return i;
}

void DynamicBvh::FreeNode(int32_t i) {
  Node& n = nodes_[i];
  n.parent = free_list_;
  n.child1 = kNull;
  n.child2 = kNull;
  n.height = -1;
  ++n.generation;
  free_list_ = i;
}

Aabb3 DynamicBvh::Fatten(const Aabb3& tight) const {
  return Grown(tight, options_.margin);
}

int32_t DynamicBvh::CheckedIndex(BvhLeafId leaf) const {
  SEMAP_DEMAND(is_live(leaf));
  return static_cast<int32_t>(leaf.index());
}

bool DynamicBvh::is_live(BvhLeafId leaf) const {
  if (!leaf.is_valid() || leaf.index() >= nodes_.size()) return false;
  const Node& n = nodes_[leaf.index()];
  return n.height == 0 && n.generation == leaf.generation();
}

const Aabb3& DynamicBvh::fat_box(BvhLeafId leaf) const {
  return nodes_[CheckedIndex(leaf)].box;
}

const Aabb3& DynamicBvh::tight_box(BvhLeafId leaf) const {
  return tight_[CheckedIndex(leaf)];
}

uint32_t DynamicBvh::user_id(BvhLeafId leaf) const {
  return nodes_[CheckedIndex(leaf)].user_id;
}

int DynamicBvh::height() const {
  return root_ == kNull ? -1 : nodes_[root_].height;
}

Aabb3 DynamicBvh::bounds() const {
  return root_ == kNull ? Aabb3{} : nodes_[root_].box;
}

BvhLeafId DynamicBvh::Insert(const Aabb3& box, uint32_t user_id) {
  SEMAP_DEMAND(IsUsableBox(box));
  const int32_t i = AllocateNode();
  Node& n = nodes_[i];
  n.box = Fatten(box);
  n.user_id = user_id;
  tight_[i] = box;
  InsertLeaf(i);
  ++num_leaves_;
  ++counters_.insertions;
  return BvhLeafId::FromIndex(static_cast<uint32_t>(i), nodes_[i].generation);
}

void DynamicBvh::Remove(BvhLeafId leaf) {
  const int32_t i = CheckedIndex(leaf);
  RemoveLeaf(i);
  FreeNode(i);
  --num_leaves_;
  ++counters_.removals;
}

bool DynamicBvh::Move(BvhLeafId leaf, const Aabb3& box) {
  const int32_t i = CheckedIndex(leaf);
  SEMAP_DEMAND(IsUsableBox(box));
  ++counters_.moves;
  tight_[i] = box;
  const Aabb3& fat = nodes_[i].box;
  if (internal::Contains(fat, box) &&
      internal::Contains(Grown(box, kBvhMaxSlackMargins * options_.margin),
                         fat)) {
    return false;
  }
  RemoveLeaf(i);
  nodes_[i].box = Fatten(box);
  InsertLeaf(i);
  ++counters_.reinsertions;
  return true;
}

void DynamicBvh::Clear() {
  nodes_.clear();
  tight_.clear();
  root_ = kNull;
  free_list_ = kNull;
  num_leaves_ = 0;
  counters_ = {};
}

void DynamicBvh::ReplaceChild(int32_t parent, int32_t old_child,
                              int32_t new_child) {
  if (parent == kNull) {
    root_ = new_child;
    return;
  }
  Node& p = nodes_[parent];
  if (p.child1 == old_child) {
    p.child1 = new_child;
  } else {
    SEMAP_ASSERT(p.child2 == old_child);
    p.child2 = new_child;
  }
}

void DynamicBvh::RefitNode(int32_t i) {
  Node& n = nodes_[i];
  const Node& c1 = nodes_[n.child1];
  const Node& c2 = nodes_[n.child2];
  n.box = Union(c1.box, c2.box);
  n.height = 1 + std::max(c1.height, c2.height);
}

void DynamicBvh::InsertLeaf(int32_t leaf) {
  if (root_ == kNull) {
    root_ = leaf;
    nodes_[leaf].parent = kNull;
    return;
  }
  // Descend to the sibling that adds the least surface area, counting the
  // area every ancestor inherits (Box2D 2.4's cost, in 3D).
  const Aabb3 leaf_box = nodes_[leaf].box;
  int32_t index = root_;
  while (!nodes_[index].is_leaf()) {
    const Node& n = nodes_[index];
    const double area = SurfaceArea(n.box);
    const double combined_area = SurfaceArea(Union(n.box, leaf_box));
    const double cost = 2.0 * combined_area;
    const double inheritance = 2.0 * (combined_area - area);
    auto child_cost = [&](int32_t c) {
      const Node& cn = nodes_[c];
      const double u = SurfaceArea(Union(cn.box, leaf_box));
      return cn.is_leaf() ? u + inheritance
                          : u - SurfaceArea(cn.box) + inheritance;
    };
    const double cost1 = child_cost(n.child1);
    const double cost2 = child_cost(n.child2);
    if (cost < cost1 && cost < cost2) break;
    index = cost1 < cost2 ? n.child1 : n.child2;
  }
  const int32_t sibling = index;

  // AllocateNode may grow the pool: take no references across it.
  const int32_t old_parent = nodes_[sibling].parent;
  const int32_t new_parent = AllocateNode();
  Node& p = nodes_[new_parent];
  p.parent = old_parent;
  p.child1 = sibling;
  p.child2 = leaf;
  p.user_id = 0;
  ReplaceChild(old_parent, sibling, new_parent);
  nodes_[sibling].parent = new_parent;
  nodes_[leaf].parent = new_parent;
  RefitUpwards(new_parent);
}

void DynamicBvh::RemoveLeaf(int32_t leaf) {
  if (leaf == root_) {
    root_ = kNull;
    return;
  }
  const int32_t parent = nodes_[leaf].parent;
  const int32_t grand = nodes_[parent].parent;
  const int32_t sibling = nodes_[parent].child1 == leaf ? nodes_[parent].child2
                                                        : nodes_[parent].child1;
  ReplaceChild(grand, parent, sibling);
  nodes_[sibling].parent = grand;
  FreeNode(parent);
  nodes_[leaf].parent = kNull;
  if (grand != kNull) RefitUpwards(grand);
}

void DynamicBvh::RefitUpwards(int32_t i) {
  while (i != kNull) {
    RefitNode(i);
    switch (options_.rotation) {
      case BvhRotation::kNone:
        break;
      case BvhRotation::kHeight:
        i = BalanceHeight(i);
        break;
      case BvhRotation::kSurfaceArea:
        RotateSurfaceArea(i);
        break;
    }
    i = nodes_[i].parent;
  }
}

// AVL-style: when one child of `a` is two or more levels taller than the
// other, the taller child becomes the subtree root and `a` takes the shorter
// of its grandchildren. Returns the subtree's new root, refitted.
int32_t DynamicBvh::BalanceHeight(int32_t a) {
  Node& A = nodes_[a];
  if (A.is_leaf() || A.height < 2) return a;
  const int32_t b = A.child1;
  const int32_t c = A.child2;
  Node& B = nodes_[b];
  Node& C = nodes_[c];
  const int balance = C.height - B.height;

  if (balance > 1) {  // raise C
    const int32_t f = C.child1;
    const int32_t g = C.child2;
    Node& F = nodes_[f];
    Node& G = nodes_[g];
    C.child1 = a;
    C.parent = A.parent;
    A.parent = c;
    ReplaceChild(C.parent, a, c);
    if (F.height > G.height) {
      C.child2 = f;
      A.child2 = g;
      G.parent = a;
      A.box = Union(B.box, G.box);
      C.box = Union(A.box, F.box);
      A.height = 1 + std::max(B.height, G.height);
      C.height = 1 + std::max(A.height, F.height);
    } else {
      C.child2 = g;
      A.child2 = f;
      F.parent = a;
      A.box = Union(B.box, F.box);
      C.box = Union(A.box, G.box);
      A.height = 1 + std::max(B.height, F.height);
      C.height = 1 + std::max(A.height, G.height);
    }
    ++counters_.rotations;
    return c;
  }
  if (balance < -1) {  // raise B
    const int32_t d = B.child1;
    const int32_t e = B.child2;
    Node& D = nodes_[d];
    Node& E = nodes_[e];
    B.child1 = a;
    B.parent = A.parent;
    A.parent = b;
    ReplaceChild(B.parent, a, b);
    if (D.height > E.height) {
      B.child2 = d;
      A.child1 = e;
      E.parent = a;
      A.box = Union(C.box, E.box);
      B.box = Union(A.box, D.box);
      A.height = 1 + std::max(C.height, E.height);
      B.height = 1 + std::max(A.height, D.height);
    } else {
      B.child2 = e;
      A.child1 = d;
      D.parent = a;
      A.box = Union(C.box, D.box);
      B.box = Union(A.box, E.box);
      A.height = 1 + std::max(C.height, D.height);
      B.height = 1 + std::max(A.height, E.height);
    }
    ++counters_.rotations;
    return b;
  }
  return a;
}

// Swaps one child of `a` with a grandchild under the other child when that
// shrinks the other child's box; `a`'s own box is unchanged by any swap.
void DynamicBvh::RotateSurfaceArea(int32_t a) {
  Node& A = nodes_[a];
  const int32_t b = A.child1;
  const int32_t c = A.child2;
  Node& B = nodes_[b];
  Node& C = nodes_[c];
  if (B.is_leaf() && C.is_leaf()) return;

  enum class Swap { kNone, kBF, kBG, kCD, kCE };
  Swap best = Swap::kNone;
  double best_delta = 0.0;
  auto consider = [&](Swap s, double delta) {
    if (delta < best_delta) {
      best_delta = delta;
      best = s;
    }
  };
  if (!C.is_leaf()) {
    const double area_c = SurfaceArea(C.box);
    const Node& F = nodes_[C.child1];
    const Node& G = nodes_[C.child2];
    consider(Swap::kBF, SurfaceArea(Union(B.box, G.box)) - area_c);
    consider(Swap::kBG, SurfaceArea(Union(B.box, F.box)) - area_c);
  }
  if (!B.is_leaf()) {
    const double area_b = SurfaceArea(B.box);
    const Node& D = nodes_[B.child1];
    const Node& E = nodes_[B.child2];
    consider(Swap::kCD, SurfaceArea(Union(C.box, E.box)) - area_b);
    consider(Swap::kCE, SurfaceArea(Union(C.box, D.box)) - area_b);
  }

  switch (best) {
    case Swap::kNone:
      return;
    case Swap::kBF: {
      const int32_t f = C.child1;
      A.child1 = f;
      nodes_[f].parent = a;
      C.child1 = b;
      B.parent = c;
      RefitNode(c);
      break;
    }
    case Swap::kBG: {
      const int32_t g = C.child2;
      A.child1 = g;
      nodes_[g].parent = a;
      C.child2 = b;
      B.parent = c;
      RefitNode(c);
      break;
    }
    case Swap::kCD: {
      const int32_t d = B.child1;
      A.child2 = d;
      nodes_[d].parent = a;
      B.child1 = c;
      C.parent = b;
      RefitNode(b);
      break;
    }
    case Swap::kCE: {
      const int32_t e = B.child2;
      A.child2 = e;
      nodes_[e].parent = a;
      B.child2 = c;
      C.parent = b;
      RefitNode(b);
      break;
    }
  }
  A.height = 1 + std::max(nodes_[A.child1].height, nodes_[A.child2].height);
  ++counters_.rotations;
}

void DynamicBvh::Refit() {
  if (root_ == kNull) return;
  // Pre-order list; walked backwards, every child comes before its parent.
  std::vector<int32_t> order;
  order.reserve(static_cast<size_t>(num_nodes()));
  order.push_back(root_);
  for (size_t k = 0; k < order.size(); ++k) {
    const Node& n = nodes_[order[k]];
    if (n.is_leaf()) continue;
    order.push_back(n.child1);
    order.push_back(n.child2);
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (nodes_[*it].is_leaf()) {
      nodes_[*it].box = Fatten(tight_[*it]);
    } else {
      RefitNode(*it);
    }
  }
}

void DynamicBvh::Rebuild() {
  if (num_leaves_ < 2) return;
  std::vector<int32_t> leaves;
  leaves.reserve(static_cast<size_t>(num_leaves_));
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].height == 0) {
      leaves.push_back(static_cast<int32_t>(i));
    } else if (nodes_[i].height > 0) {
      FreeNode(static_cast<int32_t>(i));
    }
  }
  root_ = BuildTopDown(leaves, 0, leaves.size());
  nodes_[root_].parent = kNull;
}

int32_t DynamicBvh::BuildTopDown(std::vector<int32_t>& leaves, size_t begin,
                                 size_t end) {
  if (end - begin == 1) return leaves[begin];
  Aabb3 centres;
  for (size_t k = begin; k < end; ++k) {
    centres.Extend(nodes_[leaves[k]].box.center());
  }
  int axis = 0;
  centres.size().maxCoeff(&axis);
  const size_t mid = begin + (end - begin) / 2;
  std::nth_element(leaves.begin() + static_cast<ptrdiff_t>(begin),
                   leaves.begin() + static_cast<ptrdiff_t>(mid),
                   leaves.begin() + static_cast<ptrdiff_t>(end),
                   [&](int32_t x, int32_t y) {
                     const Node& nx = nodes_[x];
                     const Node& ny = nodes_[y];
                     return nx.box.min[axis] + nx.box.max[axis] <
                            ny.box.min[axis] + ny.box.max[axis];
                   });
  const int32_t left = BuildTopDown(leaves, begin, mid);
  const int32_t right = BuildTopDown(leaves, mid, end);
  // The pool holds the internal nodes just freed: this does not grow it.
  const int32_t p = AllocateNode();
  Node& n = nodes_[p];
  n.child1 = left;
  n.child2 = right;
  n.user_id = 0;
  nodes_[left].parent = p;
  nodes_[right].parent = p;
  RefitNode(p);
  return p;
}

double DynamicBvh::AreaRatio() const {
  if (root_ == kNull || nodes_[root_].is_leaf()) return 0.0;
  const double root_area = SurfaceArea(nodes_[root_].box);
  if (root_area <= 0.0) return 0.0;
  double sum = 0.0;
  for (const Node& n : nodes_) {
    if (n.height > 0) sum += SurfaceArea(n.box);
  }
  return sum / root_area;
}

int DynamicBvh::MaxImbalance() const {
  int worst = 0;
  for (const Node& n : nodes_) {
    if (n.height <= 0) continue;
    worst = std::max(
        worst, std::abs(nodes_[n.child1].height - nodes_[n.child2].height));
  }
  return worst;
}

std::string DynamicBvh::Validate() const {
  std::ostringstream why;
  const size_t pool = nodes_.size();
  std::vector<char> seen(pool, 0);
  int leaves = 0;
  size_t live = 0;
  if (root_ != kNull) {
    if (root_ < 0 || static_cast<size_t>(root_) >= pool) {
      why << "root " << root_ << " is outside the pool of " << pool;
      return why.str();
    }
    if (nodes_[root_].parent != kNull) {
      why << "root " << root_ << " has parent " << nodes_[root_].parent;
      return why.str();
    }
    std::vector<int32_t> stack{root_};
    while (!stack.empty()) {
      const int32_t i = stack.back();
      stack.pop_back();
      if (seen[i]) {
        why << "node " << i << " is reachable twice";
        return why.str();
      }
      seen[i] = 1;
      ++live;
      const Node& n = nodes_[i];
      if (n.height < 0) {
        why << "node " << i << " is reachable but on the free list";
        return why.str();
      }
      if (n.is_leaf()) {
        ++leaves;
        if (n.child2 != kNull || n.height != 0) {
          why << "leaf " << i << " has child2 " << n.child2 << " and height "
              << n.height;
          return why.str();
        }
        const Aabb3& tight = tight_[i];
        if (!IsUsableBox(tight) || !internal::Contains(n.box, tight)) {
          why << "leaf " << i << ": fat box does not contain its tight box";
          return why.str();
        }
        if (!internal::Contains(
                Grown(tight, kBvhMaxSlackMargins * options_.margin), n.box)) {
          why << "leaf " << i << ": fat box exceeds tight box plus "
              << kBvhMaxSlackMargins << " margins";
          return why.str();
        }
        continue;
      }
      for (const int32_t c : {n.child1, n.child2}) {
        if (c < 0 || static_cast<size_t>(c) >= pool) {
          why << "node " << i << " has child " << c << " outside the pool";
          return why.str();
        }
        if (nodes_[c].parent != i) {
          why << "node " << c << " has parent " << nodes_[c].parent
              << " but is a child of " << i;
          return why.str();
        }
        stack.push_back(c);
      }
      const Node& c1 = nodes_[n.child1];
      const Node& c2 = nodes_[n.child2];
      if (c1.height < 0 || c2.height < 0) {
        why << "node " << i << " has a free child";
        return why.str();
      }
      if (n.height != 1 + std::max(c1.height, c2.height)) {
        why << "node " << i << " has height " << n.height << ", children "
            << c1.height << " and " << c2.height;
        return why.str();
      }
      const Aabb3 u = Union(c1.box, c2.box);
      if (u.min != n.box.min || u.max != n.box.max) {
        why << "node " << i << ": box is not the union of its children";
        return why.str();
      }
    }
  }
  if (leaves != num_leaves_) {
    why << "reachable leaves " << leaves << " but num_leaves " << num_leaves_;
    return why.str();
  }
  size_t free_count = 0;
  for (int32_t i = free_list_; i != kNull; i = nodes_[i].parent) {
    if (i < 0 || static_cast<size_t>(i) >= pool || seen[i]) {
      why << "free list reaches node " << i << " twice or out of the pool";
      return why.str();
    }
    seen[i] = 1;
    if (nodes_[i].height != -1) {
      why << "free node " << i << " has height " << nodes_[i].height;
      return why.str();
    }
    ++free_count;
  }
  if (live + free_count != pool) {
    why << "live " << live << " + free " << free_count << " != pool " << pool;
    return why.str();
  }
  return {};
}

}  // namespace semap::incremental

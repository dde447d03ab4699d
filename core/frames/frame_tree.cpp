// SPDX-License-Identifier: Apache-2.0
// FrameTree: slot tables, validation, lazy world poses and the dirty-marking
// walk that keeps "a dirty frame's descendants are all dirty".
#include "core/frames/frame_tree.h"

#include <sstream>
#include <utility>

namespace semap {

namespace {

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

FrameTree::FrameTree() {
  names_.push_back(kRootName);
  parent_.push_back(kNone);
  first_child_.push_back(kNone);
  last_child_.push_back(kNone);
  next_sibling_.push_back(kNone);
  prev_sibling_.push_back(kNone);
  generation_.push_back(0);
  alive_.push_back(1);
  X_PF_.push_back(Transform::Identity());
  world_version_.push_back(0);
  X_WF_.push_back(Transform::Identity());
  dirty_.push_back(0);
  index_of_.emplace(kRootName, 0);
  num_frames_ = 1;
}

void FrameTree::Reserve(size_t num_frames) {
  names_.reserve(num_frames);
  parent_.reserve(num_frames);
  first_child_.reserve(num_frames);
  last_child_.reserve(num_frames);
  next_sibling_.reserve(num_frames);
  prev_sibling_.reserve(num_frames);
  generation_.reserve(num_frames);
  alive_.reserve(num_frames);
  X_PF_.reserve(num_frames);
  world_version_.reserve(num_frames);
  X_WF_.reserve(num_frames);
  dirty_.reserve(num_frames);
  index_of_.reserve(num_frames);
}

bool FrameTree::contains(FrameId id) const {
  return id.is_valid() && id.index() < alive_.size() &&
         alive_[id.index()] && generation_[id.index()] == id.generation();
}

void FrameTree::Demand(FrameId f) const { SEMAP_DEMAND(contains(f)); }

std::string FrameTree::Describe(FrameId id) const {
  std::ostringstream os;
  if (contains(id)) {
    os << "frame " << Quoted(names_[id.index()]);
  } else if (!id.is_valid()) {
    os << "invalid frame id";
  } else if (id.index() < alive_.size()) {
    os << "frame id " << id << " (stale: slot " << id.index() << " is "
       << (alive_[id.index()] ? "now generation " : "free, generation ")
       << generation_[id.index()] << ")";
  } else {
    os << "frame id " << id << " (no such slot; " << alive_.size()
       << " slots)";
  }
  return os.str();
}

Expected<void> FrameTree::CheckLive(FrameId id, const char* what,
                                    const std::string& location) const {
  if (contains(id)) return {};
  return ErrorInfo{ErrorCode::kUnknownFrame, location,
                   std::string(what) + ": " + Describe(id) +
                       " does not exist"};
}

Expected<void> FrameTree::CheckTransform(const Transform& X,
                                         const std::string& location) {
  if (!X.matrix().allFinite()) {
    std::ostringstream os;
    os << "transform has a non-finite entry: [" << X.matrix().format(
        Eigen::IOFormat(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ",
                        "; "))
       << "]";
    return ErrorInfo{ErrorCode::kNotANumber, location, os.str()};
  }
  if (!WithinCoordinateLimit(X.translation())) {
    std::ostringstream os;
    os << "translation [" << X.translation().transpose()
       << "] is beyond the coordinate limit of +-" << kMaxCoordinate << " m";
    return ErrorInfo{ErrorCode::kTooLarge, location, os.str()};
  }
  const auto bottom = X.matrix().row(3);
  if (!IsValidTransform(X) || bottom(0) != 0.0 || bottom(1) != 0.0 ||
      bottom(2) != 0.0 || bottom(3) != 1.0) {
    const Mat3 R = X.linear();
    std::ostringstream os;
    os << "transform is not rigid: |R R^T - I| = "
       << (R * R.transpose() - Mat3::Identity()).norm()
       << ", det R = " << R.determinant();
    return ErrorInfo{ErrorCode::kBadValue, location, os.str()};
  }
  return {};
}

void FrameTree::Link(uint32_t child, uint32_t parent) {
  parent_[child] = parent;
  next_sibling_[child] = kNone;
  prev_sibling_[child] = last_child_[parent];
  if (last_child_[parent] == kNone) {
    first_child_[parent] = child;
  } else {
    next_sibling_[last_child_[parent]] = child;
  }
  last_child_[parent] = child;
}

void FrameTree::Unlink(uint32_t child) {
  const uint32_t parent = parent_[child];
  const uint32_t prev = prev_sibling_[child];
  const uint32_t next = next_sibling_[child];
  if (prev == kNone) {
    first_child_[parent] = next;
  } else {
    next_sibling_[prev] = next;
  }
  if (next == kNone) {
    last_child_[parent] = prev;
  } else {
    prev_sibling_[next] = prev;
  }
  parent_[child] = kNone;
  prev_sibling_[child] = kNone;
  next_sibling_[child] = kNone;
}

void FrameTree::Invalidate(uint32_t i) {
  if (dirty_[i]) return;
  scratch_.clear();
  scratch_.push_back(i);
  while (!scratch_.empty()) {
    const uint32_t f = scratch_.back();
    scratch_.pop_back();
    dirty_[f] = 1;
    world_version_[f] = next_version_++;
    for (uint32_t c = first_child_[f]; c != kNone; c = next_sibling_[c]) {
      // A dirty child has only dirty descendants: nothing to do below it.
      if (!dirty_[c]) scratch_.push_back(c);
    }
  }
}

Expected<FrameId> FrameTree::AddFrame(const std::string& name,
                                      FrameId parent,
                                      const Transform& X_PF) {
  const std::string location = "AddFrame(" + Quoted(name) + ")";
  std::vector<ErrorInfo> errors;
  if (name.empty()) {
    errors.push_back(
        {ErrorCode::kBadValue, location, "a frame name must not be empty"});
  } else if (auto it = index_of_.find(name); it != index_of_.end()) {
    errors.push_back({ErrorCode::kDuplicateName, location,
                      "a frame named " + Quoted(name) +
                          " already exists (id " +
                          [&] {
                            std::ostringstream os;
                            os << FrameId::FromIndex(
                                it->second, generation_[it->second]);
                            return os.str();
                          }() +
                          ")"});
  }
  if (auto live = CheckLive(parent, "parent", location); !live) {
    errors.push_back(live.errors().front());
  }
  if (auto ok = CheckTransform(X_PF, location); !ok) {
    errors.push_back(ok.errors().front());
  }
  if (!errors.empty()) return errors;

  uint32_t i;
  if (!free_slots_.empty()) {
    i = free_slots_.back();
    free_slots_.pop_back();
    names_[i] = name;
    X_PF_[i] = X_PF;
    alive_[i] = 1;
  } else {
    i = static_cast<uint32_t>(names_.size());
    SEMAP_DEMAND(i != kNone);
    names_.push_back(name);
    parent_.push_back(kNone);
    first_child_.push_back(kNone);
    last_child_.push_back(kNone);
    next_sibling_.push_back(kNone);
    prev_sibling_.push_back(kNone);
    generation_.push_back(0);
    alive_.push_back(1);
    X_PF_.push_back(X_PF);
    world_version_.push_back(0);
    X_WF_.push_back(Transform::Identity());
    dirty_.push_back(0);
  }
  first_child_[i] = kNone;
  last_child_[i] = kNone;
  Link(i, parent.index());
  dirty_[i] = 1;
  world_version_[i] = next_version_++;
  index_of_.emplace(name, i);
  ++num_frames_;
  return FrameId::FromIndex(i, generation_[i]);
}

std::optional<FrameId> FrameTree::Find(const std::string& name) const {
  auto it = index_of_.find(name);
  if (it == index_of_.end()) return std::nullopt;
  return FrameId::FromIndex(it->second, generation_[it->second]);
}

const std::string& FrameTree::name(FrameId f) const {
  Demand(f);
  return names_[f.index()];
}

FrameId FrameTree::parent(FrameId f) const {
  Demand(f);
  const uint32_t p = parent_[f.index()];
  if (p == kNone) return FrameId();
  return FrameId::FromIndex(p, generation_[p]);
}

std::vector<FrameId> FrameTree::children(FrameId f) const {
  Demand(f);
  std::vector<FrameId> out;
  for (uint32_t c = first_child_[f.index()]; c != kNone;
       c = next_sibling_[c]) {
    out.push_back(FrameId::FromIndex(c, generation_[c]));
  }
  return out;
}

const Transform& FrameTree::relative_pose(FrameId f) const {
  Demand(f);
  return X_PF_[f.index()];
}

const Transform& FrameTree::world_pose(FrameId f) const {
  Demand(f);
  const uint32_t i = f.index();
  if (!dirty_[i]) return X_WF_[i];
  // Dirty frames form a downward-closed set, so the dirty ancestors of f are
  // a contiguous chain up to the first clean one: collect it, then compute
  // top-down.
  scratch_.clear();
  uint32_t a = i;
  while (a != kNone && dirty_[a]) {
    scratch_.push_back(a);
    a = parent_[a];
  }
  for (auto it = scratch_.rbegin(); it != scratch_.rend(); ++it) {
    const uint32_t g = *it;
    const uint32_t p = parent_[g];
    if (p == kNone) {
      X_WF_[g] = X_PF_[g];
    } else {
      X_WF_[g] = X_WF_[p] * X_PF_[g];
    }
    dirty_[g] = 0;
  }
  return X_WF_[i];
}

uint64_t FrameTree::world_version(FrameId f) const {
  // Reading a version cleans the frame (and its ancestors), so the next
  // change reaching it is guaranteed to hand out a new version: two reads
  // return the same value only if its world pose did not change in between.
  (void)world_pose(f);
  return world_version_[f.index()];
}

bool FrameTree::IsAncestor(FrameId ancestor, FrameId f) const {
  Demand(ancestor);
  Demand(f);
  const uint32_t target = ancestor.index();
  for (uint32_t a = parent_[f.index()]; a != kNone; a = parent_[a]) {
    if (a == target) return true;
  }
  return false;
}

std::vector<FrameId> FrameTree::Subtree(FrameId f) const {
  Demand(f);
  std::vector<FrameId> out;
  std::vector<uint32_t> stack{f.index()};
  while (!stack.empty()) {
    const uint32_t g = stack.back();
    stack.pop_back();
    out.push_back(FrameId::FromIndex(g, generation_[g]));
    // Push children in reverse so that the first child is visited first.
    for (uint32_t c = last_child_[g]; c != kNone; c = prev_sibling_[c]) {
      stack.push_back(c);
    }
  }
  return out;
}

Expected<void> FrameTree::SetRelativePose(FrameId f, const Transform& X_PF) {
  const std::string location =
      contains(f) ? "SetRelativePose(" + Quoted(names_[f.index()]) + ")"
                  : std::string("SetRelativePose");
  if (auto live = CheckLive(f, "frame", location); !live) return live;
  if (is_root(f)) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "the root frame \"map\" cannot be moved"};
  }
  if (auto ok = CheckTransform(X_PF, location); !ok) return ok;
  X_PF_[f.index()] = X_PF;
  Invalidate(f.index());
  return {};
}

Expected<void> FrameTree::SetWorldPose(FrameId f, const Transform& X_WF) {
  const std::string location =
      contains(f) ? "SetWorldPose(" + Quoted(names_[f.index()]) + ")"
                  : std::string("SetWorldPose");
  if (auto live = CheckLive(f, "frame", location); !live) return live;
  if (is_root(f)) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "the root frame \"map\" cannot be moved"};
  }
  if (auto ok = CheckTransform(X_WF, location); !ok) return ok;
  const uint32_t p = parent_[f.index()];
  const Transform& X_WP = world_pose(FrameId::FromIndex(p, generation_[p]));
  Transform X_PF = X_WP.inverse(Eigen::Isometry) * X_WF;
  X_PF.makeAffine();
  X_PF_[f.index()] = X_PF;
  Invalidate(f.index());
  return {};
}

Expected<void> FrameTree::Reparent(FrameId f, FrameId new_parent,
                                   KeepPose keep) {
  const std::string location =
      contains(f) ? "Reparent(" + Quoted(names_[f.index()]) + ")"
                  : std::string("Reparent");
  std::vector<ErrorInfo> errors;
  if (auto live = CheckLive(f, "frame", location); !live) {
    errors.push_back(live.errors().front());
  }
  if (auto live = CheckLive(new_parent, "new parent", location); !live) {
    errors.push_back(live.errors().front());
  }
  if (!errors.empty()) return errors;
  if (is_root(f)) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "the root frame \"map\" cannot be reparented"};
  }
  if (new_parent == f || IsAncestor(f, new_parent)) {
    return ErrorInfo{ErrorCode::kCycle, location,
                     "new parent " + Describe(new_parent) +
                         (new_parent == f ? " is the frame itself"
                                          : " is a descendant of " +
                                                Describe(f)) +
                         "; the tree would contain a cycle"};
  }
  const uint32_t i = f.index();
  if (parent_[i] == new_parent.index()) return {};
  if (keep == KeepPose::kWorld) {
    // Both world poses are computed (cleaning f's and the new parent's
    // chains) before linking, so f stays clean below a clean parent and its
    // cached world pose remains exact: no version changes.
    const Transform X_WF = world_pose(f);
    const Transform& X_WP = world_pose(new_parent);
    Transform X_PF = X_WP.inverse(Eigen::Isometry) * X_WF;
    X_PF.makeAffine();
    Unlink(i);
    Link(i, new_parent.index());
    X_PF_[i] = X_PF;
    X_WF_[i] = X_WF;
    return {};
  }
  Unlink(i);
  Link(i, new_parent.index());
  Invalidate(i);
  return {};
}

void FrameTree::RestoreWorldPose(FrameId f, const Transform& X_WF) {
  (void)world_pose(f);  // cleans f and its ancestors
  const uint32_t i = f.index();
  SEMAP_DEMAND(parent_[i] != kNone);
  X_WF_[i] = X_WF;
  world_version_[i] = next_version_++;
  for (uint32_t c = first_child_[i]; c != kNone; c = next_sibling_[c]) {
    Invalidate(c);
  }
}

Expected<std::vector<FrameId>> FrameTree::RemoveSubtree(FrameId f) {
  const std::string location =
      contains(f) ? "RemoveSubtree(" + Quoted(names_[f.index()]) + ")"
                  : std::string("RemoveSubtree");
  if (auto live = CheckLive(f, "frame", location); !live) {
    return live.errors();
  }
  if (is_root(f)) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "the root frame \"map\" cannot be removed"};
  }
  std::vector<FrameId> removed = Subtree(f);
  Unlink(f.index());
  for (FrameId r : removed) {
    const uint32_t i = r.index();
    index_of_.erase(names_[i]);
    names_[i].clear();
    names_[i].shrink_to_fit();
    alive_[i] = 0;
    ++generation_[i];
    parent_[i] = kNone;
    first_child_[i] = kNone;
    last_child_[i] = kNone;
    next_sibling_[i] = kNone;
    prev_sibling_[i] = kNone;
    dirty_[i] = 1;
    // A generation that wrapped around could alias an old id: retire the
    // slot instead of reusing it.
    if (generation_[i] != 0) free_slots_.push_back(i);
  }
  num_frames_ -= removed.size();
  return removed;
}

}  // namespace semap

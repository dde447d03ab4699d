// SPDX-License-Identifier: Apache-2.0
// The frame-subtree inventory and its spatial counterpart of inventory.h.
#include "core/query/inventory.h"

#include <algorithm>
#include <set>

#include "core/common/error.h"

namespace semap {
namespace {

void Walk(const World& world, FrameId f, int depth, bool with_links,
          std::vector<InventoryEntry>* out) {
  const FrameTree& tree = world.frame_tree();
  InventoryEntry e;
  e.frame = f;
  e.depth = depth;
  e.instance = world.instance_of(f);
  e.is_link = e.instance && world.instance(*e.instance).frame() != f;
  // A link frame left out still carries what hangs below it, one level up.
  const bool listed = !e.is_link || with_links || depth == 0;
  if (listed) out->push_back(e);
  std::vector<FrameId> kids = tree.children(f);
  std::sort(kids.begin(), kids.end(), [&](FrameId a, FrameId b) {
    return tree.name(a) < tree.name(b);
  });
  for (FrameId k : kids) Walk(world, k, listed ? depth + 1 : depth, with_links, out);
}

bool ByName(const World& world, InstanceId a, InstanceId b) {
  return world.instance(a).name() < world.instance(b).name();
}

}  // namespace

std::vector<InventoryEntry> Inventory(const World& world, FrameId frame,
                                      bool with_links) {
  if (!world.frame_tree().contains(frame)) {
    throw Error(ErrorCode::kUnknownFrame, "inventory",
                "the frame is not in the frame tree");
  }
  std::vector<InventoryEntry> out;
  Walk(world, frame, 0, with_links, &out);
  return out;
}

std::vector<InstanceId> CarriedInstances(
    const World& world, const std::vector<InventoryEntry>& inv) {
  std::set<uint64_t> seen;
  std::optional<InstanceId> self = inv.empty() ? std::nullopt : inv[0].instance;
  std::vector<InstanceId> out;
  for (const InventoryEntry& e : inv) {
    if (!e.instance || (self && *e.instance == *self)) continue;
    if (std::find(out.begin(), out.end(), *e.instance) != out.end()) continue;
    out.push_back(*e.instance);
  }
  std::sort(out.begin(), out.end(),
            [&](InstanceId a, InstanceId b) { return ByName(world, a, b); });
  return out;
}

Query SpecQuery(const RelationSpec& spec) {
  Query q;
  q.test = spec.test;
  q.params = spec.params;
  q.subject = spec.subject;
  q.object = spec.object;
  return q;
}

std::vector<InstanceId> SupportedClosure(const World& world, InstanceId root,
                                         const std::vector<Query>& support) {
  std::vector<InstanceId> found;
  std::vector<InstanceId> frontier = {root};
  std::set<InstanceId> done = {root};
  while (!frontier.empty()) {
    std::vector<InstanceId> next;
    for (Query q : support) {
      // The frontier's members that the spec's object side admits.
      std::vector<std::string> names;
      for (InstanceId id : frontier) {
        if (q.object.Matches(world, id)) names.push_back(world.instance(id).name());
      }
      if (names.empty()) continue;
      q.object.class_name.clear();
      q.object.names = std::move(names);
      for (const PairFact& f : RunQuery(world, q)) {
        if (!done.insert(f.subject.instance).second) continue;
        found.push_back(f.subject.instance);
        next.push_back(f.subject.instance);
      }
    }
    frontier = std::move(next);
  }
  std::sort(found.begin(), found.end(),
            [&](InstanceId a, InstanceId b) { return ByName(world, a, b); });
  return found;
}

}  // namespace semap

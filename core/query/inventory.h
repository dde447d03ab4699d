// SPDX-License-Identifier: Apache-2.0
// What a frame carries (paper 4.2, Figs. 14-15): the frames of its subtree
// in the frame tree, depth-first, each with its depth below the frame and
// the instance it belongs to. With `bind` specs keeping objects under what
// they stand on, this walk answers "what is on the desk, transitively" that
// a spatial query answers by testing geometry (SupportedClosure).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/id.h"
#include "core/query/query.h"
#include "core/world/world.h"

namespace semap {

/** One frame of an inventory. */
struct InventoryEntry {
  FrameId frame;
  int depth = 0;  // 0 for the frame itself, 1 for its children, ...
  /** The instance whose frame or link frame this is, if any. */
  std::optional<InstanceId> instance;
  bool is_link = false;  // a link frame of `instance` (not its own frame)
};

/**
 * The subtree of `frame`, depth-first, children by name; the frame itself
 * first at depth 0. Link frames are listed only when `with_links`; without
 * it what hangs below a link frame (the trailer on a tractor's hitch) is
 * listed as if it hung from the link's parent, and depth counts listed
 * frames only.
 * @throws Error kUnknownFrame for a stale or invalid id.
 */
std::vector<InventoryEntry> Inventory(const World& world, FrameId frame,
                                      bool with_links = false);

/**
 * The instances an inventory lists other than the frame's own, sorted by
 * name: what the frame carries.
 */
std::vector<InstanceId> CarriedInstances(const World& world,
                                         const std::vector<InventoryEntry>& inv);

/** The one-shot query that grounds `spec` (no value range, sort or limit). */
Query SpecQuery(const RelationSpec& spec);

/**
 * The spatial equivalent of CarriedInstances: every instance that one of
 * `support` holds for with `root` as object, then with those as objects, to
 * a fixed point (what is on the desk, what is on that, ...). At each step a
 * query runs with its object side narrowed to the step's instances that its
 * object selector admits (class or names); its subject side is kept.
 * Sorted by name, `root` excluded.
 * @throws Error as RunQuery.
 */
std::vector<InstanceId> SupportedClosure(const World& world, InstanceId root,
                                         const std::vector<Query>& support);

}  // namespace semap

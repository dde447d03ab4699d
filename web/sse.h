// SPDX-License-Identifier: Apache-2.0
// The web view's wire formats: Server-Sent Events messages (one per feed
// event kind: `changes` carries a batch's change-stream lines, `footprints`
// the new footprints of what it moved), and the JSON of footprints, of the
// present state (/state.json) and of a navigation map (/navmap.json).
// docs/web.md describes them.
#pragma once

#include <string>
#include <vector>

#include "maps/occupancy_grid.h"
#include "web/floor_plan.h"
#include "web/map_feed.h"

namespace semap::web {

/**
 * One SSE message: `event: NAME`, `id: ID` (when not empty), one
 * `data: ` line per line of `data` (a line holding a newline is split
 * there, as SSE requires), then a blank line. An empty `data` gives one
 * empty data line, so the message is still dispatched.
 */
std::string FormatSseMessage(const std::string& event, const std::string& id,
                             const std::vector<std::string>& data);

/**
 * The messages of one accepted batch, both with `id: <seq>`: `changes`
 * (each change line exactly as the change stream prints it) when it
 * changed facts, and `footprints` (FootprintJson of each moved or added
 * instance, `{"name":N,"removed":true}` for each removed one) when it
 * moved, added or removed instances. Empty when it did neither.
 */
std::string FormatFeedEvent(const FeedEvent& event);

/** `{"name","class","group","room","colour","points":[[x,y],...]}`. */
std::string FootprintJson(const PlanItem& item);

/**
 * `{"seq","ready","navmap","facts":[change lines],"items":[footprints]}`;
 * `navmap` tells whether a navigation map provider is set.
 */
std::string StateJson(const FeedState& state, bool navmap);

/**
 * `{"frame_id","level","resolution","origin":[x,y,z],"width","height",
 * "rle":[value,count,...]}`: the cells row-major from row 0 (lowest y),
 * run-length encoded.
 * @throws Error kBadValue when data.size() != width * height.
 */
std::string NavmapJson(const maps::OccupancyGrid& grid);

}  // namespace semap::web

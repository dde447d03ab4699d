// SPDX-License-Identifier: Apache-2.0
// `semap inventory SCENE FRAME [UPDATES.jsonl] [--json] [--links]`: what a
// frame carries, its subtree in the frame tree (core/query/inventory.h),
// after the scene's grounding (and its `bind` reparents) and the update
// stream.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap inventory`. */
void AddInventoryCommand(CLI::App& app);

}  // namespace semap::apps

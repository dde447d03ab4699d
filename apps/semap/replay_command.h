// SPDX-License-Identifier: Apache-2.0
// `semap replay SCENE UPDATES.jsonl`: runs an update stream through the
// incremental engine and prints the change stream of DESIGN section 5.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap replay`. */
void AddReplayCommand(CLI::App& app);

}  // namespace semap::apps

// SPDX-License-Identifier: Apache-2.0
// `semap navmap SCENE [UPDATES.jsonl] --out DIR`: the scene's navigation
// maps (docs/navmap.md) after an optional update stream, written as nav2
// map_server files, one map.pgm + map.yaml pair per level.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap navmap`. */
void AddNavmapCommand(CLI::App& app);

}  // namespace semap::apps

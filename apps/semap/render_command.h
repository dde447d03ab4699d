// SPDX-License-Identifier: Apache-2.0
// `semap render SCENE [UPDATES.jsonl] --svg OUT.svg`: the floor plan of the
// map (web/floor_plan.h) after the optional update stream.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap render`. */
void AddRenderCommand(CLI::App& app);

}  // namespace semap::apps

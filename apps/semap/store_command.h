// SPDX-License-Identifier: Apache-2.0
// `semap history` and `semap facts`: reading a store (store/store.h).
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** Registers `semap history` and `semap facts`. */
void AddStoreCommands(CLI::App& app);

}  // namespace semap::apps

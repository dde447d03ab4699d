// SPDX-License-Identifier: Apache-2.0
// `semap query SCENE ...`: one-shot queries against a scene (core/query/
// query.h): a test between a subject and an object set, or the nearest
// parties to a point or frame, printed as a table or JSON lines.
#pragma once

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/**
 * Registers `semap query`. Bad input (unknown class or instance, bad kind,
 * missing range, unreadable scene) prints one line on stderr and exits with
 * status 2 (kExitBadInput).
 */
void AddQueryCommand(CLI::App& app);

}  // namespace semap::apps

// SPDX-License-Identifier: Apache-2.0
// `semap replay SCENE UPDATES.jsonl`: runs an update stream through the
// incremental engine and prints the change stream of DESIGN section 5.
#pragma once

#include <string>
#include <vector>

#include "core/common/error.h"
#include "incremental/update_batch.h"
#include "rules/semantic_map.h"

namespace CLI {
class App;
}  // namespace CLI

namespace semap::apps {

/** The batches of an update stream file (JSON Lines), or every error in
 * it. @throws Error kFileNotFound when it cannot be read. */
Expected<std::vector<incremental::UpdateBatch>> ReadUpdateStream(
    const std::string& path);

/** The first error of a rejected update stream or batch, located in the
 * stream file `path`, with how many errors followed it. */
Error FirstStreamError(const std::vector<ErrorInfo>& errors,
                       const std::string& path);

struct InputOptions;
class Progress;

/**
 * The semantic map of `scene` (grounded, rules evaluated) after every batch
 * of the update stream `updates` (none when empty). The stream is read
 * before the scene, so a bad stream fails fast.
 * @throws Error for a bad scene or stream, or the first rejected batch.
 */
rules::SemanticMap LoadMapAfter(const std::string& scene,
                                const std::string& updates,
                                const InputOptions& options,
                                Progress* progress);

/** Registers `semap replay`. */
void AddReplayCommand(CLI::App& app);

}  // namespace semap::apps

// SPDX-License-Identifier: Apache-2.0
// `semap replay SCENE UPDATES.jsonl`: runs an update stream through the
// incremental engine and prints the change stream of DESIGN section 5.
#pragma once

#include <string>
#include <vector>

#include "apps/semap/check_command.h"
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

/**
 * Loads SCENE (LoadInput), grounds it with its rules and applies the
 * update stream UPDATES when it is not empty, every batch of which must be
 * accepted. The stream is read first, so a bad one fails before the scene
 * is loaded.
 * @throws Error for a bad scene, stream or batch (FirstBatchError).
 */
rules::SemanticMap LoadAndApply(const std::string& scene,
                                const std::string& updates,
                                const InputOptions& input,
                                Progress& progress);

/** Registers `semap replay`. */
void AddReplayCommand(CLI::App& app);

}  // namespace semap::apps

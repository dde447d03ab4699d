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

/** The batches of the update stream file UPDATES (none when it is
 * empty). @throws Error for a bad stream (FirstBatchError). */
std::vector<incremental::UpdateBatch> ReadBatches(const std::string& updates);

/** Applies each batch to `map` (an Engine or a SemanticMap), counting them
 * on `progress`. @throws Error for the first refused batch, located in
 * UPDATES (FirstBatchError). */
template <typename Map>
void ApplyBatches(Map& map, const std::vector<incremental::UpdateBatch>& batches,
                  const std::string& updates, Progress& progress) {
  for (size_t i = 0; i < batches.size(); ++i) {
    progress.Phase("updates");
    progress.Count(i, batches.size());
    auto result = map.Apply(batches[i]);
    if (!result) throw FirstBatchError(result.errors(), updates);
  }
}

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

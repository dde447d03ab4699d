// SPDX-License-Identifier: Apache-2.0
// `semap replay SCENE UPDATES.jsonl`: runs an update stream through the
// incremental engine and prints the change stream of DESIGN section 5.
#pragma once

#include <string>
#include <vector>

#include "core/common/error.h"
#include "incremental/update_batch.h"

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

/** Registers `semap replay`. */
void AddReplayCommand(CLI::App& app);

}  // namespace semap::apps

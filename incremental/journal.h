// SPDX-License-Identifier: Apache-2.0
// Journal: where a maintained map makes its accepted batches durable before
// they count (the store, store/store.h, implements it; the engine and its
// tests need none). ApplyRecorded is the batch path with a journal:
// Prepare, Record, and only then Commit, so a batch that the journal could
// not record is refused with the journal's error and changes nothing; after
// the commit, a checkpoint when the journal wants one.
#pragma once

#include <optional>
#include <string>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "incremental/checkpoint.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"

namespace semap::incremental {

class Journal {
 public:
  virtual ~Journal() = default;
  /** Makes a prepared batch and its changes durable (all or nothing).
   * @returns the error that kept it from being recorded. */
  virtual Expected<void> Record(const UpdateBatch& batch,
                                const ChangeSet& changes) = 0;
  /** Whether a checkpoint is due after the batch just committed. */
  virtual bool CheckpointDue() const = 0;
  /** Records a checkpoint; `facts` is every current fact (spatial and
   * derived, as an initial grounding lists them). A failure leaves the
   * earlier checkpoints and every batch as they were. */
  virtual Expected<void> RecordCheckpoint(
      const Checkpoint& checkpoint, const std::vector<ChangeLine>& facts) = 0;
};

/** What ApplyRecorded did besides the batch. */
struct RecordedApply {
  /** A checkpoint was due and its recording failed (the batch counts). */
  std::optional<ErrorInfo> checkpoint_error;
  bool checkpointed = false;
};

inline const Engine& EngineOf(const Engine& engine) { return engine; }
template <class Map>
const Engine& EngineOf(const Map& map) {
  return map.engine();
}

/**
 * Applies `batch` to `map` (an Engine or a rules::SemanticMap) through
 * `journal`: the changes, or the batch's errors, or the journal's error
 * (the batch then changed nothing and seq did not move). `base` is the
 * scene the map was built from (for checkpoints).
 */
template <class Map>
Expected<ChangeSet> ApplyRecorded(Map& map, const UpdateBatch& batch,
                                  Journal& journal,
                                  const SceneDescription& base,
                                  RecordedApply* extra = nullptr) {
  Expected<ChangeSet> r = map.Prepare(batch);
  if (!r) return r;
  if (Expected<void> ok = journal.Record(batch, *r); !ok) {
    map.Abort();
    return ok.errors();
  }
  map.Commit();
  if (journal.CheckpointDue()) {
    Expected<void> ok = journal.RecordCheckpoint(
        TakeCheckpoint(base, EngineOf(map)), map.InitialGrounding().changes);
    if (extra != nullptr) {
      extra->checkpointed = ok.has_value();
      if (!ok) extra->checkpoint_error = ok.errors().front();
    }
  }
  return r;
}

}  // namespace semap::incremental

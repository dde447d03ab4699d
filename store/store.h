// SPDX-License-Identifier: Apache-2.0
// Store: semap's embedded store (DESIGN section 9), one SQLite database in
// WAL mode per map. It owns the durable side of a map: the scene as loaded,
// every accepted batch (written in one transaction before its changes
// count: incremental::Journal), periodic snapshots (incremental/
// checkpoint.h) that bound the replay on reopen, and the history of every
// fact as intervals. CreateStore and OpenStore give the store together with
// the map it holds: reopening yields the same world, facts and next seq as
// a process that never stopped, or a clear error (another schema version,
// not a semap store, a corrupt file, a scene or mesh that no longer
// reproduces what was recorded). History older than the retention is
// pruned by a thread of its own, off the batch path. docs/store.md.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "incremental/journal.h"
#include "rules/semantic_map.h"

namespace semap::store {

/** The schema this build reads and writes (PRAGMA user_version). */
inline constexpr int kSchemaVersion = 1;

enum class Sync {
  kFull,    // fsync at every commit: a committed batch survives power loss
  kNormal,  // WAL without fsync at commit: survives a crash of semap, may
            // lose the last batches on power loss or an OS crash
};

struct StoreOptions {
  Sync sync = Sync::kFull;
  /** A snapshot after this many batches since the last one (0: never by
   * count) ... */
  uint64_t snapshot_batches = 1000;
  /** ... or after this many seconds (0: never by time). */
  double snapshot_seconds = 60.0;
  /** History retention: closed intervals that ended more than this many
   * seconds before the latest batch's time are pruned (0: kept). */
  double keep_seconds = 0.0;
  /** At most this many closed intervals are kept, the oldest go first (0:
   * no limit). */
  uint64_t keep_intervals = 0;
  /** Cap on the database file in bytes (0: none): a batch that does not
   * fit is refused, as on a full disk. */
  uint64_t max_bytes = 0;
};

/** One interval during which a fact held: [from, to). */
struct Interval {
  std::string rel;
  std::string subject;
  std::string object;  // empty for a unary fact
  std::string label;
  std::optional<double> value;  // at its start
  uint64_t from_seq = 0;
  std::optional<uint64_t> to_seq;  // none: it still holds
  std::optional<double> t_from;    // none: since the scene (seq 0)
  std::optional<double> t_to;
};

struct HistoryQuery {
  std::string rel;      // empty: every relation
  std::string subject;  // empty: any
  std::string object;   // empty: any
  std::optional<double> at;  // intervals holding at this time
  std::optional<double> from, to;  // intervals overlapping [from, to]
  std::optional<uint64_t> at_seq;  // intervals holding after batch at_seq
  bool open_only = false;          // intervals that still hold
  bool last_only = false;          // per fact, only the latest interval
};

/** How long the interval lasted, in seconds; an open one until `now` (the
 * last batch's time). None without a start time (seq 0) or an end. */
std::optional<double> IntervalDuration(const Interval& i,
                                       std::optional<double> now);

/** One interval as the JSON object of `semap history --json` (and of the
 * DDS history reply): rel, subject, object and label when not empty, value,
 * from_seq, to_seq, t_from, t_to, duration (null when unknown). */
std::string IntervalToJson(const Interval& i, std::optional<double> now);

/**
 * A HistoryQuery from a JSON object with the options of `semap history`:
 * {"rel", "subject", "object": strings, "at": t, "between": [t1, t2],
 * "at_seq": n, "open": bool, "last": bool}, all optional.
 * @throws Error kParse (not a JSON object), kBadValue (an unknown key, a
 *   wrong type, more than one of at / between / at_seq), located `where`.
 */
HistoryQuery HistoryQueryFromJson(const std::string& text,
                                  const std::string& where);

struct StoreCounters {
  uint64_t batches = 0;       // recorded by this process
  uint64_t refused = 0;       // batches not recorded (full disk, I/O)
  uint64_t snapshots = 0;
  uint64_t snapshot_errors = 0;
  uint64_t pruned = 0;        // history intervals pruned
};

class Store final : public incremental::Journal {
 public:
  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store() override;

  /** The scene the store was created from, as reloaded from the store. */
  const SceneDescription& base() const;
  /** The file. */
  const std::string& path() const;
  /** seq of the last recorded batch. */
  uint64_t seq() const;
  /** Time of the last recorded batch (none before any). */
  std::optional<double> last_time() const;

  Expected<void> Record(const incremental::UpdateBatch& batch,
                        const incremental::ChangeSet& changes) override;
  bool CheckpointDue() const override;
  Expected<void> RecordCheckpoint(
      const incremental::Checkpoint& checkpoint,
      const std::vector<ChangeLine>& facts) override;

  /** Intervals matching `query`, sorted (rel, subject, object, from_seq).
   * @throws Error kInvalidState naming the SQLite failure. */
  std::vector<Interval> History(const HistoryQuery& query) const;

  /** Applies the retention once, now, on the calling thread (the pruning
   * thread does the same after batches); @returns intervals pruned. */
  uint64_t PruneNow();

  StoreCounters counters() const;

  class Impl;  // opaque (store.cpp)

 private:
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend struct StoreAccess;  // store.cpp
};

/** A store with the map it holds. */
struct Opened {
  Store store;
  rules::SemanticMap map;
  /** Batches replayed after the snapshot the map was resumed from. */
  uint64_t replayed = 0;
  /** seq of that snapshot (0: none, replayed from the scene). */
  uint64_t snapshot_seq = 0;
};

/**
 * Creates a store at `path` from the scene file (its text is stored; mesh
 * and URDF files are read where the scene names them, now and on every
 * reopen) and records the initial grounding as the history at seq 0.
 * @throws Error kDuplicateName when `path` exists, the scene's errors, and
 * kInvalidState naming the SQLite failure.
 */
Opened CreateStore(const std::string& path, const std::string& scene_path,
                   const StoreOptions& options = {});

/**
 * Reopens a store: the latest snapshot, then every later batch replayed,
 * each checked against what was recorded (seq and a hash of its changes).
 * @throws Error kFileNotFound (no such file), kUnsupported (another schema
 * version), kParse (not a semap store; a corrupt file), kInvalidState (the
 * recorded batches do not replay to the recorded changes, e.g. a mesh
 * file changed), and the scene's errors.
 */
Opened OpenStore(const std::string& path, const StoreOptions& options = {});

/** A store opened read-only for History (no map, no replay).
 * @throws as OpenStore's file checks. */
Store OpenForReading(const std::string& path);

}  // namespace semap::store

// SPDX-License-Identifier: Apache-2.0
// MapFeed: the hand-over between semapd's update thread and the web view's
// HTTP threads. The observer (Observe, on the update thread) only copies
// what a batch changed — its change lines and the footprints of the
// instances it moved, added or removed — into a queue; the HTTP threads
// fold the queue into the present state (facts and plan) when they read
// it, and stream the recent batches to their event clients.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/world/world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "web/floor_plan.h"

namespace semap::web {

/** One accepted batch (or the initial state) as the web view sends it.
 * Copyable value type. */
struct FeedEvent {
  uint64_t seq = 0;
  /** The initial fact set and plan: it replaces the state. */
  bool initial = false;
  /** The batch's change lines (DESIGN section 5), in their order. */
  std::vector<ChangeLine> changes;
  /** Instances the batch moved or added, with their new footprints
   * (every instance for the initial event), sorted by name. */
  std::vector<PlanItem> moved;
  /** Instances the batch removed, sorted. */
  std::vector<std::string> removed;
};

/** The present: the facts that hold and the plan. Copyable value type. */
struct FeedState {
  /** False until the first Observe (the initial fact set). */
  bool ready = false;
  uint64_t seq = 0;
  /** Every fact that holds, each as the line that last set it ('+' or
   * '~'), sorted by (rel, subject, object). */
  std::vector<ChangeLine> facts;
  /** The plan, sorted for drawing (SortForDrawing). */
  FloorPlan plan;
};

/** Recent events for one event stream. */
struct FeedEvents {
  /** Accepted batches with seq > the one asked for, oldest first. */
  std::vector<std::shared_ptr<const FeedEvent>> events;
  /** The batches after the one asked for are no longer all kept (or it is
   * not a seq of this map): the reader must reload the state. */
  bool gap = false;
  /** Close() was called. */
  bool closed = false;
};

/**
 * The queue and the folded state. Thread safety: Observe on one thread
 * (the update thread); Current, After and Close from any thread.
 */
class MapFeed {
 public:
  /** How many recent batches an event stream can catch up on. */
  static constexpr size_t kKeepEvents = 1024;

  // Not copyable or movable: threads wait on its members.
  explicit MapFeed(size_t keep_events = kKeepEvents);
  MapFeed(const MapFeed&) = delete;
  MapFeed& operator=(const MapFeed&) = delete;
  ~MapFeed();

  /**
   * The daemon's observer (dds::DaemonOptions::observe): `batch` null for
   * the initial fact set, whose `changes` are the whole grounding. Copies
   * the changes and the footprints of the instances the batch touched
   * (pose or reparent of a frame: every instance below it; joints, add,
   * remove: that instance) and queues them; O(changes + touched).
   */
  void Observe(const World& world, const incremental::UpdateBatch* batch,
               const incremental::ChangeSet& changes);

  /** The present state (folds the queue). */
  FeedState Current();

  /**
   * The kept batches with seq > `after`, waiting up to `wait` for the
   * first one when there is none yet. The initial event is never
   * returned (the state holds it).
   */
  FeedEvents After(uint64_t after, std::chrono::milliseconds wait);

  /** Wakes every waiting After, which then report `closed`. */
  void Close();

 private:
  using FactKey = std::tuple<std::string, std::string, std::string>;

  // Folds the queued events into the state. @pre state_mu_ held.
  void FoldLocked(std::vector<std::shared_ptr<const FeedEvent>> events);
  void Fold(const FeedEvent& event);

  const size_t keep_;

  std::mutex queue_mu_;
  std::condition_variable queue_cv_;
  bool started_ = false;
  bool closed_ = false;
  uint64_t first_seq_ = 0;  // the initial event's seq
  uint64_t last_seq_ = 0;
  std::deque<std::shared_ptr<const FeedEvent>> recent_;
  std::vector<std::shared_ptr<const FeedEvent>> pending_;  // not folded

  std::mutex state_mu_;
  bool ready_ = false;
  uint64_t seq_ = 0;
  std::map<FactKey, ChangeLine> facts_;
  std::map<std::string, PlanItem> items_;
};

}  // namespace semap::web

// SPDX-License-Identifier: Apache-2.0
// Daemon: the core of semapd. It owns an Engine over a scene, subscribes to
// the update topics (semap's PoseUpdate / JointUpdate / ObjectCommand and,
// natively, ROS 2's rt/tf, rt/tf_static and rt/joint_states), applies each
// sample (or the samples of one coalescing window) as a batch (recorded in
// the store first, with one), and publishes the change stream, the current
// fact set and its Status. A bad sample (or a
// batch whose re-grounding fails) is rejected, counted and reported (Status,
// log sink); it never stops the daemon. Pair and nearest queries are
// answered on a thread of their own from a replica of the world that
// follows the accepted batches, so a long query never holds up updates.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/world/world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "maps/nav_map_options.h"
#include "maps/occupancy_grid.h"
#include "store/store.h"
#include "dds/topics.h"

namespace semap::dds {

struct DaemonOptions {
  Endpoint endpoint;
  /** Samples arriving within this many microseconds of the first one of a
   * window are applied as one batch (0: every sample is its own batch). */
  int64_t coalesce_us = 0;
  /** Subscribe rt/tf, rt/tf_static, rt/joint_states and the NavSatFix
   * topic. */
  bool ros = true;
  /** The ROS name of the sensor_msgs/NavSatFix topic (DDS "rt/" + name):
   * a fix whose header.frame_id names a semap frame moves it as a `gnss`
   * update without heading. */
  std::string navsat_topic = kRosNavSatFixName;
  /** Before publishing the initial grounding (seq 0), wait up to this many
   * ms for `wait_subscribers` change-stream readers to match. */
  int wait_subscribers = 0;
  int wait_ms = 5000;
  /** A pair query whose subject and object sides have more than this many
   * pairs (parties x parties, before culling) is refused with kTooLarge;
   * 0: no limit. */
  uint64_t query_max_pairs = 4000000;
  /** Testing only (fault injection): the N-th pair evaluation after the
   * initial grounding throws, as a failing geometry kernel would; its
   * batch is rejected and rolled back. 0: never. */
  uint64_t fail_evaluation = 0;
  /** Where diagnostics go (rejected samples, write failures); stderr if
   * empty. Called from the update loop and from the query thread, never
   * from both at once. */
  std::function<void(const std::string&)> log;
  /** rviz2 markers on rt/semap/markers (visualization_msgs/MarkerArray):
   * a box per instance and, for each spec named in `marker_specs`, a line
   * per fact. At most one delta per `viz_period_ms`; the whole set every
   * `markers_full_period_ms` (0: only at start) for late subscribers. */
  bool markers = false;
  std::vector<std::string> marker_specs;
  int viz_period_ms = 100;
  int markers_full_period_ms = 2000;
  /** The navigation map as nav2's map_server offers it: OccupancyGrid on
   * rt/map (transient-local; republished at most every `map_period_ms`
   * while it changes) and the changed cells on rt/map_updates (at most
   * every `viz_period_ms`); more levels on rt/map_LEVEL. None: no map. */
  std::optional<maps::NavMapOptions> navmap;
  int map_period_ms = 1000;
  /** Watches the map from the update thread: called once after the
   * initial fact set is published (batch null; `changes` the initial
   * grounding, seq 0 or the reopened map's seq) and after each accepted
   * batch has been published, with the world as the batch left it. An
   * observer (the web view, the live maps) copies what it needs and
   * returns: updates wait while it runs. */
  std::function<void(const World& world,
                     const incremental::UpdateBatch* batch,
                     const incremental::ChangeSet& changes)>
      observe;
};

/** Counters since start. Copyable value type. */
struct DaemonCounters {
  uint64_t samples = 0;    // samples taken from the update topics
  uint64_t coalesced = 0;  // transforms superseded before they were applied
  uint64_t batches = 0;    // batches applied (each one seq)
  uint64_t applied = 0;    // samples applied
  uint64_t rejected = 0;   // samples rejected
  uint64_t ignored = 0;    // tf transforms / joint names not in the map
  uint64_t changes = 0;    // change lines published
  uint64_t write_errors = 0;
  uint64_t queries = 0;       // query requests answered
  uint64_t query_errors = 0;  // ... of which with ok=false (bad or too
                              // large)
  uint64_t seq = 0;        // engine seq
  uint64_t markers = 0;    // rviz2 markers written
  uint64_t map_cells = 0;  // map cells written (grids and updates)
};

/** Move-only: owns the DDS entities and the Engine. */
class Daemon {
 public:
  /**
   * Builds the Engine and all DDS entities, and publishes the initial fact
   * set and the initial grounding (seq 0).
   * @throws Error from the Engine (scene) or kInvalidState naming the DDS
   *   call that failed.
   */
  Daemon(const SceneDescription& scene, DaemonOptions options);
  /**
   * The same over a store's map (store::CreateStore or OpenStore): every
   * accepted batch is recorded in the store before its changes are
   * published, and a batch the store refuses (a full disk) is rejected and
   * reported like a bad sample. A reopened map (seq > 0) publishes its fact
   * set at startup and no seq-0 grounding: its change stream goes on with
   * the next seq.
   */
  Daemon(store::Opened opened, DaemonOptions options);
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  Daemon(Daemon&&) noexcept;
  Daemon& operator=(Daemon&&) noexcept;
  ~Daemon();

  /** Serves until `stop` becomes true (checked at least every 50 ms). The
   * query thread stops with the Daemon (after the query it is answering).
   */
  void Run(const std::atomic<bool>& stop);

  DaemonCounters counters() const;
  /** A copy of the live navigation map's grid of a level (0: the lowest),
   * safe from any thread; none without --navmap or past its levels. */
  std::optional<maps::OccupancyGrid> navmap_grid(size_t level = 0) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semap::dds

// SPDX-License-Identifier: Apache-2.0
// Internal to dds/: VizPublisher, what semapd shows ROS 2's tools.
// - rviz2 markers on rt/semap/markers (visualization_msgs/msg/MarkerArray,
//   from a MarkerBook): the whole set at start and every `full_period_ms`,
//   and between those what changed, at most once per `period_ms`. Reliable,
//   volatile, keep-last 100, as rviz2's Marker display subscribes by default.
// - the navigation map (a maps::LiveNavMap) as nav2's map_server offers it:
//   nav_msgs/msg/OccupancyGrid on rt/map, reliable, transient-local,
//   keep-last 1, republished at most once per `map_period_ms` while cells
//   change; and map_msgs/msg/OccupancyGridUpdate on rt/map_updates (what
//   nav2's static layer and rviz2's Map display apply), the rectangle of
//   the cells that changed, at most once per `period_ms`. Levels after the
//   lowest go on rt/map_LEVEL and rt/map_LEVEL_updates.
// Includes <dds/dds.h> (through dds_internal.h): never include this from
// outside dds/.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/world/world.h"
#include "dds/dds_internal.h"
#include "dds/markers.h"
#include "incremental/update_batch.h"
#include "maps/live_nav_map.h"

namespace semap::dds::internal {

struct VizOptions {
  bool markers = false;
  std::vector<std::string> marker_specs;
  std::optional<maps::NavMapOptions> navmap;  // none: no map topics
  int period_ms = 100;
  int full_period_ms = 2000;
  int map_period_ms = 1000;
  /** A write that fails is reported here (the loop goes on). */
  std::function<void(const std::string&)> log;
};

/** The update thread owns it; only CopyGrid may be called from others. */
class VizPublisher {
 public:
  VizPublisher(dds_entity_t participant, VizOptions options);

  /** The initial facts; publishes every marker and the whole map.
   * @throws Error from the map's options or rasterisation. */
  void Start(const World& world, const std::vector<ChangeLine>& facts);
  /** `batch` was just applied to `world` with these changes. */
  void Observe(const World& world, const incremental::UpdateBatch& batch,
               const std::vector<ChangeLine>& changes);
  /** Publishes what is due (called from the update loop at least every
   * 50 ms and after each round of batches). */
  void Tick(const World& world);

  uint64_t markers_written() const { return markers_written_; }
  uint64_t map_cells_written() const { return map_cells_written_; }
  /** A copy of a level's current grid, from any thread; none without a
   * map or past its levels. */
  std::optional<maps::OccupancyGrid> CopyGrid(size_t level) const;

 private:
  struct MapTopics {
    Entity grid_topic, update_topic;
    Entity grid_writer, update_writer;
    maps::CellRect pending;  // cells changed since the last update written
    bool grid_stale = false;  // cells changed since the last grid written
  };
  void TickMarkers(const World& world, int64_t now);
  void TickMap(int64_t now);
  void Write(const std::vector<MarkerValue>& markers);
  void WriteGrid(size_t level);
  void WriteUpdate(size_t level);
  void Log(const char* call, dds_return_t rc) const;

  dds_entity_t participant_;
  VizOptions opt_;
  MarkerBook book_;
  Entity topic_;
  Entity writer_;
  bool dirty_ = false;
  int64_t last_ns_ = 0;
  int64_t last_full_ns_ = 0;
  uint64_t markers_written_ = 0;
  std::unique_ptr<maps::LiveNavMap> nav_map_;
  mutable std::mutex map_mu_;  // nav_map_'s Update against CopyGrid
  std::vector<MapTopics> map_topics_;  // parallel to nav_map_->grids()
  int64_t last_update_ns_ = 0;
  int64_t last_grid_ns_ = 0;
  uint64_t map_cells_written_ = 0;
};

}  // namespace semap::dds::internal

// SPDX-License-Identifier: Apache-2.0
// Internal to dds/: VizPublisher, what semapd shows ROS 2's tools. rviz2
// markers on rt/semap/markers (visualization_msgs/msg/MarkerArray, from a
// MarkerBook): the whole set at start and every `full_period_ms`, and
// between those what changed, at most once per `period_ms`. Reliable,
// volatile, keep-last 100, as rviz2's Marker display subscribes by default.
// Includes <dds/dds.h> (through dds_internal.h): never include this from
// outside dds/.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/query/relation_spec.h"
#include "core/world/world.h"
#include "dds/dds_internal.h"
#include "dds/markers.h"

namespace semap::dds::internal {

struct VizOptions {
  std::vector<std::string> marker_specs;
  int period_ms = 100;
  int full_period_ms = 2000;
  /** A write that fails is reported here (the loop goes on). */
  std::function<void(const std::string&)> log;
};

/** Not thread-safe: the update thread owns it. */
class VizPublisher {
 public:
  VizPublisher(dds_entity_t participant, VizOptions options);

  /** The initial facts; publishes every marker. */
  void Start(const World& world, const std::vector<ChangeLine>& facts);
  /** A batch was applied with these changes. */
  void Observe(const std::vector<ChangeLine>& changes);
  /** Publishes what is due (called from the update loop at least every
   * 50 ms and after each round of batches). */
  void Tick(const World& world);

  uint64_t markers_written() const { return markers_written_; }

 private:
  void Write(const std::vector<MarkerValue>& markers);

  VizOptions opt_;
  MarkerBook book_;
  Entity topic_;
  Entity writer_;
  bool dirty_ = false;
  int64_t last_ns_ = 0;
  int64_t last_full_ns_ = 0;
  uint64_t markers_written_ = 0;
};

}  // namespace semap::dds::internal

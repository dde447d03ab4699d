// SPDX-License-Identifier: Apache-2.0
// MarkerBook: what rviz2 should show of the map, as visualization_msgs
// markers, and what changed since it was last told. One CUBE per instance
// with geometry (its box along its own axes, coloured by class; rooms
// translucent) in namespace "instances", and one LINE_LIST per selected
// relation spec (subject centre to object centre for each fact) in
// namespace "facts". Plain values, no DDS: dds/viz.cpp turns them into
// samples of rt/semap/markers.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/common/pose.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"

namespace semap::dds {

/** Marker types and actions, as visualization_msgs/msg/Marker numbers them. */
inline constexpr int32_t kMarkerCube = 1;
inline constexpr int32_t kMarkerLineList = 5;
inline constexpr int32_t kMarkerAdd = 0;  // add or modify
inline constexpr int32_t kMarkerDelete = 2;

inline constexpr char kInstanceNamespace[] = "instances";
inline constexpr char kFactNamespace[] = "facts";

/** One marker, the fields semap sets; the rest are ROS's defaults. */
struct MarkerValue {
  std::string ns;
  int32_t id = 0;
  int32_t type = kMarkerCube;
  int32_t action = kMarkerAdd;
  Vec3 position = Vec3::Zero();
  std::array<double, 4> orientation{0, 0, 0, 1};  // x, y, z, w
  Vec3 scale = Vec3::Ones();
  std::array<float, 4> rgba{1, 1, 1, 1};
  std::vector<Vec3> points;  // LINE_LIST: two per line
  std::string text;          // the instance's name or the spec's
};

/** A stable colour for a class name (a palette of 12, by name hash). */
std::array<float, 4> ClassColour(const std::string& class_name);

/**
 * Invariant: after Full() or Delta(), the markers rviz2 was sent describe
 * the world passed in: one "instances" marker per instance with geometry
 * (ids stable per instance name while it lives) and one "facts" marker per
 * selected spec holding exactly that spec's current facts.
 */
class MarkerBook {
 public:
  /** `fact_specs`: the specs whose facts are drawn; each must be a
   * maintained spec (the caller checks). */
  explicit MarkerBook(std::vector<std::string> fact_specs);

  /** The facts of the selected specs change by these lines. */
  void Note(const std::vector<ChangeLine>& changes);

  /** Every marker, for a subscriber that starts from nothing. */
  std::vector<MarkerValue> Full(const World& world);

  /** What changed since the last Full or Delta: instances that moved,
   * appeared or changed shape (add), that went away (delete), and the
   * fact lines of specs whose facts or endpoints changed. */
  std::vector<MarkerValue> Delta(const World& world);

  const std::vector<std::string>& fact_specs() const { return specs_; }

 private:
  struct Shown {
    int32_t id = 0;
    uint64_t version = 0;
    bool seen = false;
  };
  MarkerValue InstanceMarker(const World& world, InstanceId id,
                             int32_t marker_id) const;
  MarkerValue FactMarker(const World& world, size_t spec) const;

  std::vector<std::string> specs_;
  // Current facts of each selected spec: (subject, object).
  std::vector<std::set<std::pair<std::string, std::string>>> facts_;
  std::vector<bool> facts_dirty_;
  std::map<std::string, Shown> shown_;  // by instance name
  int32_t next_id_ = 0;
};

}  // namespace semap::dds

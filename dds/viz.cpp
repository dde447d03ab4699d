// SPDX-License-Identifier: Apache-2.0
// VizPublisher (viz.h): MarkerBook's markers as MarkerArray samples and the
// live navigation map as OccupancyGrid and OccupancyGridUpdate samples.
#include "dds/viz.h"

#include <algorithm>

#include "dds/convert_internal.h"
#include "ros2.h"

namespace semap::dds::internal {
namespace {

constexpr const char* kMarkersTopic = "rt/semap/markers";
constexpr const char* kMapTopic = "rt/map";
constexpr int kMarkersDepth = 100;
constexpr int kMapUpdatesDepth = 10;
constexpr int64_t kNsPerMs = 1000000;
// The map frame: every marker's pose is in world coordinates. Stamp 0 asks
// rviz2 for the latest transform.
const std::string kMapFrame = "map";
const std::string kEmpty;

char* Borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

// A Marker_ sample pointing into `m` and `points` (kept alive by the
// caller until the write).
visualization_msgs_msg_dds__Marker_ ToSample(
    const MarkerValue& m, std::vector<geometry_msgs_msg_dds__Point_>& points) {
  visualization_msgs_msg_dds__Marker_ s{};
  s.header_.frame_id_ = Borrow(kMapFrame);
  s.ns_ = Borrow(m.ns);
  s.id_ = m.id;
  s.type_ = m.type;
  s.action_ = m.action;
  s.pose_.position_ = {m.position.x(), m.position.y(), m.position.z()};
  s.pose_.orientation_ = {m.orientation[0], m.orientation[1],
                          m.orientation[2], m.orientation[3]};
  s.scale_ = {m.scale.x(), m.scale.y(), m.scale.z()};
  s.color_ = {m.rgba[0], m.rgba[1], m.rgba[2], m.rgba[3]};
  points.reserve(m.points.size());
  for (const Vec3& p : m.points) points.push_back({p.x(), p.y(), p.z()});
  s.points_._length = s.points_._maximum = static_cast<uint32_t>(points.size());
  s.points_._buffer = points.data();
  s.texture_resource_ = Borrow(kEmpty);
  s.texture_.header_.frame_id_ = Borrow(kEmpty);
  s.texture_.format_ = Borrow(kEmpty);
  s.text_ = Borrow(m.text);
  s.mesh_resource_ = Borrow(kEmpty);
  s.mesh_file_.filename_ = Borrow(kEmpty);
  return s;
}

maps::CellRect Union(const maps::CellRect& a, const maps::CellRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.col0, b.col0), std::min(a.row0, b.row0),
          std::max(a.col1, b.col1), std::max(a.row1, b.row1)};
}

std::string LevelTopic(const maps::OccupancyGrid& grid, size_t level) {
  if (level == 0) return kMapTopic;
  return std::string(kMapTopic) + "_" + grid.level;
}

}  // namespace

VizPublisher::VizPublisher(dds_entity_t participant, VizOptions options)
    : participant_(participant),
      opt_(std::move(options)),
      book_(opt_.marker_specs) {
  if (!opt_.markers) return;
  topic_ = MakeTopic(participant, &visualization_msgs_msg_dds__MarkerArray__desc,
                     kMarkersTopic);
  Qos q;
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kMarkersDepth);
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  writer_ = Entity(dds_create_writer(participant, topic_.get(), q.get(), nullptr),
                   "dds_create_writer");
}

void VizPublisher::Start(const World& world,
                         const std::vector<ChangeLine>& facts) {
  const int64_t now = MonotonicNs();
  if (opt_.markers) {
    book_.Note(facts);
    Write(book_.Full(world));
    last_ns_ = last_full_ns_ = now;
  }
  if (!opt_.navmap) return;
  {
    auto map = std::make_unique<maps::LiveNavMap>(world, *opt_.navmap);
    std::lock_guard<std::mutex> lock(map_mu_);
    nav_map_ = std::move(map);
  }
  // map_server's QoS: a late subscriber gets the map.
  Qos latched;
  SetTransientLocal(latched, 1);
  Qos updates;
  dds_qset_reliability(updates.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(updates.get(), DDS_HISTORY_KEEP_LAST, kMapUpdatesDepth);
  dds_qset_durability(updates.get(), DDS_DURABILITY_VOLATILE);
  const auto& grids = nav_map_->grids();
  map_topics_.resize(grids.size());
  for (size_t l = 0; l < grids.size(); ++l) {
    MapTopics& t = map_topics_[l];
    const std::string name = LevelTopic(grids[l], l);
    t.grid_topic = MakeTopic(participant_, &nav_msgs_msg_dds__OccupancyGrid__desc, name);
    t.update_topic = MakeTopic(
        participant_, &map_msgs_msg_dds__OccupancyGridUpdate__desc, name + "_updates");
    t.grid_writer = Entity(
        dds_create_writer(participant_, t.grid_topic.get(), latched.get(), nullptr),
        "dds_create_writer");
    t.update_writer = Entity(
        dds_create_writer(participant_, t.update_topic.get(), updates.get(), nullptr),
        "dds_create_writer");
    WriteGrid(l);
  }
  last_update_ns_ = last_grid_ns_ = now;
}

void VizPublisher::Observe(const World& world,
                           const incremental::UpdateBatch& batch,
                           const std::vector<ChangeLine>& changes) {
  if (opt_.markers) {
    book_.Note(changes);
    dirty_ = true;
  }
  if (!nav_map_) return;
  std::vector<maps::CellRect> changed;
  {
    std::lock_guard<std::mutex> lock(map_mu_);
    changed = nav_map_->Update(world, batch);
  }
  // A level that appeared has no topics: the map keeps the levels it
  // started with on the wire (docs: restart semapd for a new level).
  for (size_t l = 0; l < changed.size() && l < map_topics_.size(); ++l) {
    if (changed[l].empty()) continue;
    map_topics_[l].pending = Union(map_topics_[l].pending, changed[l]);
    map_topics_[l].grid_stale = true;
  }
}

std::optional<maps::OccupancyGrid> VizPublisher::CopyGrid(size_t level) const {
  std::lock_guard<std::mutex> lock(map_mu_);
  if (!nav_map_ || level >= nav_map_->grids().size()) return std::nullopt;
  return nav_map_->grids()[level];
}

void VizPublisher::Tick(const World& world) {
  const int64_t now = MonotonicNs();
  if (opt_.markers) TickMarkers(world, now);
  if (nav_map_) TickMap(now);
}

void VizPublisher::TickMarkers(const World& world, int64_t now) {
  if (opt_.full_period_ms > 0 &&
      now - last_full_ns_ >= opt_.full_period_ms * kNsPerMs) {
    Write(book_.Full(world));
    last_ns_ = last_full_ns_ = now;
    dirty_ = false;
    return;
  }
  if (!dirty_ || now - last_ns_ < opt_.period_ms * kNsPerMs) return;
  const std::vector<MarkerValue> delta = book_.Delta(world);
  if (!delta.empty()) Write(delta);
  last_ns_ = now;
  dirty_ = false;
}

void VizPublisher::TickMap(int64_t now) {
  if (now - last_update_ns_ >= opt_.period_ms * kNsPerMs) {
    for (size_t l = 0; l < map_topics_.size(); ++l) {
      if (!map_topics_[l].pending.empty()) WriteUpdate(l);
    }
    last_update_ns_ = now;
  }
  if (now - last_grid_ns_ >= opt_.map_period_ms * kNsPerMs) {
    for (size_t l = 0; l < map_topics_.size(); ++l) {
      if (map_topics_[l].grid_stale) WriteGrid(l);
    }
    last_grid_ns_ = now;
  }
}

void VizPublisher::Log(const char* call, dds_return_t rc) const {
  if (opt_.log) opt_.log(std::string(call) + " failed: " + dds_strretcode(-rc));
}

void VizPublisher::Write(const std::vector<MarkerValue>& markers) {
  std::vector<std::vector<geometry_msgs_msg_dds__Point_>> points(markers.size());
  std::vector<visualization_msgs_msg_dds__Marker_> samples;
  samples.reserve(markers.size());
  for (size_t i = 0; i < markers.size(); ++i) {
    samples.push_back(ToSample(markers[i], points[i]));
  }
  visualization_msgs_msg_dds__MarkerArray_ array{};
  array.markers_._length = array.markers_._maximum =
      static_cast<uint32_t>(samples.size());
  array.markers_._buffer = samples.data();
  const dds_return_t rc = dds_write(writer_.get(), &array);
  if (rc < 0) return Log("dds_write(MarkerArray)", rc);
  markers_written_ += samples.size();
}

void VizPublisher::WriteGrid(size_t level) {
  const maps::OccupancyGrid& g = nav_map_->grids()[level];
  nav_msgs_msg_dds__OccupancyGrid_ s{};
  s.header_.stamp_ = RosNow();
  s.header_.frame_id_ = Borrow(g.frame_id);
  s.info_.map_load_time_ = s.header_.stamp_;
  s.info_.resolution_ = static_cast<float>(g.resolution);
  s.info_.width_ = g.width;
  s.info_.height_ = g.height;
  s.info_.origin_.position_ = {g.origin_x, g.origin_y, g.origin_z};
  s.info_.origin_.orientation_ = {0, 0, 0, 1};
  s.data_._length = s.data_._maximum = static_cast<uint32_t>(g.data.size());
  s.data_._buffer = const_cast<int8_t*>(g.data.data());
  MapTopics& t = map_topics_[level];
  const dds_return_t rc = dds_write(t.grid_writer.get(), &s);
  if (rc < 0) return Log("dds_write(OccupancyGrid)", rc);
  t.grid_stale = false;
  map_cells_written_ += g.data.size();
}

void VizPublisher::WriteUpdate(size_t level) {
  const maps::OccupancyGrid& g = nav_map_->grids()[level];
  MapTopics& t = map_topics_[level];
  const maps::CellRect r = t.pending;
  std::vector<int8_t> cells;
  cells.reserve(static_cast<size_t>(r.col1 - r.col0) * (r.row1 - r.row0));
  for (uint32_t row = r.row0; row < r.row1; ++row) {
    for (uint32_t col = r.col0; col < r.col1; ++col) cells.push_back(g.at(col, row));
  }
  map_msgs_msg_dds__OccupancyGridUpdate_ s{};
  s.header_.stamp_ = RosNow();
  s.header_.frame_id_ = Borrow(g.frame_id);
  s.x_ = static_cast<int32_t>(r.col0);
  s.y_ = static_cast<int32_t>(r.row0);
  s.width_ = r.col1 - r.col0;
  s.height_ = r.row1 - r.row0;
  s.data_._length = s.data_._maximum = static_cast<uint32_t>(cells.size());
  s.data_._buffer = cells.data();
  const dds_return_t rc = dds_write(t.update_writer.get(), &s);
  if (rc < 0) return Log("dds_write(OccupancyGridUpdate)", rc);
  t.pending = maps::CellRect{};
  map_cells_written_ += cells.size();
}

}  // namespace semap::dds::internal

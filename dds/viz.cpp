// SPDX-License-Identifier: Apache-2.0
// VizPublisher (viz.h): MarkerBook's markers as MarkerArray samples.
#include "dds/viz.h"

#include "ros2.h"

namespace semap::dds::internal {
namespace {

constexpr const char* kMarkersTopic = "rt/semap/markers";
constexpr int kMarkersDepth = 100;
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

}  // namespace

VizPublisher::VizPublisher(dds_entity_t participant, VizOptions options)
    : opt_(std::move(options)), book_(opt_.marker_specs) {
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
  book_.Note(facts);
  Write(book_.Full(world));
  last_ns_ = last_full_ns_ = MonotonicNs();
  dirty_ = false;
}

void VizPublisher::Observe(const std::vector<ChangeLine>& changes) {
  book_.Note(changes);
  dirty_ = true;
}

void VizPublisher::Tick(const World& world) {
  const int64_t now = MonotonicNs();
  if (now - last_full_ns_ >= opt_.full_period_ms * kNsPerMs &&
      opt_.full_period_ms > 0) {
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
  if (rc < 0) {
    if (opt_.log) {
      opt_.log(std::string("dds_write(MarkerArray) failed: ") +
               dds_strretcode(-rc));
    }
    return;
  }
  markers_written_ += samples.size();
}

}  // namespace semap::dds::internal

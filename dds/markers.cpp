// SPDX-License-Identifier: Apache-2.0
// MarkerBook (markers.h): instance boxes and fact lines for rviz2.
#include "dds/markers.h"

#include <Eigen/Geometry>

#include "core/geometry/geometry_set.h"

namespace semap::dds {
namespace {

// Twelve colours that stay apart on rviz2's grey background.
constexpr std::array<std::array<float, 3>, 12> kPalette{{
    {0.90f, 0.30f, 0.24f}, {0.18f, 0.55f, 0.85f}, {0.20f, 0.70f, 0.33f},
    {0.95f, 0.61f, 0.07f}, {0.56f, 0.27f, 0.68f}, {0.10f, 0.74f, 0.61f},
    {0.83f, 0.33f, 0.64f}, {0.60f, 0.45f, 0.30f}, {0.45f, 0.55f, 0.60f},
    {0.75f, 0.80f, 0.20f}, {0.30f, 0.35f, 0.75f}, {0.95f, 0.45f, 0.50f},
}};
// Rooms are drawn see-through so that what they hold stays visible.
constexpr float kRoomAlpha = 0.15f;
constexpr float kObjectAlpha = 0.85f;
// The smallest box edge drawn (flat footprints get a visible slab).
constexpr double kMinScale = 0.01;
constexpr double kLineWidth = 0.02;

uint32_t Fnv1a(const std::string& s) {
  uint32_t h = 2166136261u;
  for (unsigned char c : s) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

Vec3 Centre(const GeometrySet& g) {
  return 0.5 * (g.aabb3.min + g.aabb3.max);
}

}  // namespace

std::array<float, 4> ClassColour(const std::string& class_name) {
  const auto& c = kPalette[Fnv1a(class_name) % kPalette.size()];
  return {c[0], c[1], c[2], kObjectAlpha};
}

MarkerBook::MarkerBook(std::vector<std::string> fact_specs)
    : specs_(std::move(fact_specs)),
      facts_(specs_.size()),
      facts_dirty_(specs_.size(), true) {}

void MarkerBook::Note(const std::vector<ChangeLine>& changes) {
  for (const ChangeLine& line : changes) {
    if (line.object.empty()) continue;
    for (size_t s = 0; s < specs_.size(); ++s) {
      if (specs_[s] != line.rel) continue;
      const auto key = std::make_pair(line.subject, line.object);
      if (line.op == '-') {
        facts_[s].erase(key);
      } else {
        facts_[s].insert(key);
      }
      facts_dirty_[s] = true;
    }
  }
}

MarkerValue MarkerBook::InstanceMarker(const World& world, InstanceId id,
                                       int32_t marker_id) const {
  const Instance& inst = world.instance(id);
  const GeometrySet& g = *world.geometry(id);
  MarkerValue m;
  m.ns = kInstanceNamespace;
  m.id = marker_id;
  m.type = kMarkerCube;
  m.action = kMarkerAdd;
  m.position = g.frame_box.center;
  const Eigen::Quaterniond q(g.frame_box.axes);
  m.orientation = {q.x(), q.y(), q.z(), q.w()};
  m.scale = (2.0 * g.frame_box.half_extents).cwiseMax(kMinScale);
  const std::string& cls = world.model(inst.model()).class_name;
  m.rgba = ClassColour(cls);
  if (world.IsA(id, "Room")) m.rgba[3] = kRoomAlpha;
  m.text = inst.name();
  return m;
}

MarkerValue MarkerBook::FactMarker(const World& world, size_t spec) const {
  MarkerValue m;
  m.ns = kFactNamespace;
  m.id = static_cast<int32_t>(spec);
  m.type = kMarkerLineList;
  m.action = kMarkerAdd;
  m.scale = Vec3(kLineWidth, 0, 0);  // LINE_LIST: x is the line width
  m.rgba = ClassColour(specs_[spec]);
  m.rgba[3] = 1.0f;
  m.text = specs_[spec];
  for (const auto& [subject, object] : facts_[spec]) {
    const auto s = world.FindInstance(subject);
    const auto o = world.FindInstance(object);
    if (!s || !o) continue;
    const GeometrySet* gs = world.geometry(*s);
    const GeometrySet* go = world.geometry(*o);
    if (gs == nullptr || go == nullptr) continue;
    m.points.push_back(Centre(*gs));
    m.points.push_back(Centre(*go));
  }
  return m;
}

std::vector<MarkerValue> MarkerBook::Full(const World& world) {
  std::vector<MarkerValue> out;
  std::map<std::string, Shown> shown;
  for (InstanceId id : world.instances()) {
    if (world.geometry(id) == nullptr) continue;
    const std::string& name = world.instance(id).name();
    auto old = shown_.find(name);
    Shown s;
    s.id = old != shown_.end() ? old->second.id : next_id_++;
    s.version = world.geometry_version(id);
    out.push_back(InstanceMarker(world, id, s.id));
    shown.emplace(name, s);
  }
  for (const auto& [name, s] : shown_) {
    if (shown.count(name) > 0) continue;
    MarkerValue gone;
    gone.ns = kInstanceNamespace;
    gone.id = s.id;
    gone.action = kMarkerDelete;
    out.push_back(gone);
  }
  shown_ = std::move(shown);
  for (size_t s = 0; s < specs_.size(); ++s) {
    out.push_back(FactMarker(world, s));
    facts_dirty_[s] = false;
  }
  return out;
}

std::vector<MarkerValue> MarkerBook::Delta(const World& world) {
  std::vector<MarkerValue> out;
  std::set<std::string> moved;
  for (auto& [name, s] : shown_) s.seen = false;
  for (InstanceId id : world.instances()) {
    const std::string& name = world.instance(id).name();
    const uint64_t version = world.geometry_version(id);
    auto it = shown_.find(name);
    if (it != shown_.end()) {
      it->second.seen = true;
      if (it->second.version == version) continue;
    }
    if (world.geometry(id) == nullptr) continue;
    if (it == shown_.end()) {
      it = shown_.emplace(name, Shown{next_id_++, version, true}).first;
    }
    it->second.version = version;
    out.push_back(InstanceMarker(world, id, it->second.id));
    moved.insert(name);
  }
  for (auto it = shown_.begin(); it != shown_.end();) {
    if (it->second.seen) {
      ++it;
      continue;
    }
    MarkerValue gone;
    gone.ns = kInstanceNamespace;
    gone.id = it->second.id;
    gone.action = kMarkerDelete;
    out.push_back(gone);
    moved.insert(it->first);
    it = shown_.erase(it);
  }
  for (size_t s = 0; s < specs_.size(); ++s) {
    bool dirty = facts_dirty_[s];
    for (const auto& [subject, object] : facts_[s]) {
      if (dirty) break;
      dirty = moved.count(subject) > 0 || moved.count(object) > 0;
    }
    if (!dirty) continue;
    out.push_back(FactMarker(world, s));
    facts_dirty_[s] = false;
  }
  return out;
}

}  // namespace semap::dds

// SPDX-License-Identifier: Apache-2.0
// LiveNavMap: levels and their extents, the per-instance cell covers
// (obstacle footprints in the band, padded by class; room walls; doors),
// the per-cell counters and the incremental update.
#include "maps/live_nav_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <variant>

#include "core/common/error.h"
#include "maps/footprint.h"

namespace semap::maps {
namespace {

constexpr const char* kLevelClass = "Level";
constexpr const char* kDoorClass = "Door";
constexpr const char* kRoomClass = "Room";
// |R(2,2) - 1| below this: a rotation about z alone.
constexpr double kYawOnlyTolerance = 1e-12;

// True when X only turns about z (and translates): the band's footprint
// then maps rigidly in the plane.
bool TurnsAboutZOnly(const Transform& X) {
  return std::abs(X.linear()(2, 2) - 1.0) < kYawOnlyTolerance;
}

std::vector<Vec2> MapInPlane(const std::vector<Vec2>& local,
                             const Transform& X) {
  const Eigen::Matrix2d R = X.linear().topLeftCorner<2, 2>();
  const Vec2 t = X.translation().head<2>();
  std::vector<Vec2> out;
  out.reserve(local.size());
  for (const Vec2& p : local) out.push_back(R * p + t);
  return out;
}

MapRole RoleOf(const World& world, InstanceId id) {
  if (world.IsA(id, kLevelClass)) return MapRole::kLevel;
  if (world.IsA(id, kDoorClass)) return MapRole::kDoor;
  if (world.IsA(id, kRoomClass)) return MapRole::kRoom;
  return MapRole::kObstacle;
}

GridFrame FrameOf(const LevelInfo& level, double resolution) {
  return {level.origin_x, level.origin_y, resolution, level.width,
          level.height};
}

int ClassDepth(const Taxonomy& taxonomy, const std::string& cls) {
  int depth = 0;
  std::optional<std::string> p = taxonomy.parent(cls);
  while (p && !p->empty() && depth < 1000) {
    ++depth;
    p = taxonomy.parent(*p);
  }
  return depth;
}

// The padding of an obstacle: the entry of its most specific class.
double PaddingOf(const World& world, InstanceId id,
                 const NavMapOptions& options) {
  double pad = 0.0;
  int best = -1;
  for (const ClassPadding& p : options.padding) {
    if (!world.IsA(id, p.class_name)) continue;
    const int depth = ClassDepth(world.taxonomy(), p.class_name);
    if (depth >= best) {
      best = depth;
      pad = p.metres;
    }
  }
  return pad;
}

// The outlines of a room link in world xy: its polygon shapes, or its
// footprint hull when it has none.
std::vector<std::vector<Vec2>> RoomOutlines(const Link& link,
                                            const Transform& X_WL,
                                            const GeometrySet& geometry) {
  std::vector<std::vector<Vec2>> outlines;
  for (const Shape& shape : link.shapes) {
    if (shape.kind != ShapeKind::kPolygon) continue;
    const Transform X_WS = X_WL * shape.origin;
    std::vector<Vec2> outline;
    for (const Vec2& p : shape.polygon) {
      const Vec3 w = X_WS * Vec3(p.x(), p.y(), 0.0);
      outline.emplace_back(w.x(), w.y());
    }
    outlines.push_back(std::move(outline));
  }
  if (outlines.empty()) outlines.push_back(geometry.hull2.points);
  return outlines;
}

bool MeetsBand(const Aabb3& box, double z0, double z1) {
  return !box.is_empty() && box.min.z() < z1 && box.max.z() > z0;
}

double MaxPadding(const NavMapOptions& options) {
  double pad = 0.0;
  for (const ClassPadding& p : options.padding) pad = std::max(pad, p.metres);
  return pad;
}

// Places a level's grid on [lo, hi] (xy), honouring fixed origin and size.
void PlaceGrid(const NavMapOptions& o, Vec2 lo, Vec2 hi, LevelInfo* level) {
  const double res = o.resolution;
  Vec2 origin(std::floor(lo.x() / res) * res, std::floor(lo.y() / res) * res);
  if (o.origin) origin = *o.origin;
  Vec2 size = hi - origin;
  if (o.size) size = *o.size;
  const double w = std::ceil(size.x() / res - kCellEpsilon);
  const double h = std::ceil(size.y() / res - kCellEpsilon);
  const std::string where =
      level->name.empty() ? std::string("map") : "level " + level->name;
  if (!(w >= 1.0 && h >= 1.0)) {
    throw Error(ErrorCode::kBadValue, where,
                "the map's extent is empty (the origin lies beyond the "
                "objects; give --size)");
  }
  if (w * h > kMaxCells) {
    throw Error(ErrorCode::kBadValue, where,
                "the grid would have " + std::to_string(w * h) +
                    " cells, more than " + std::to_string(kMaxCells) +
                    " (a coarser --resolution or a --size)");
  }
  level->origin_x = origin.x();
  level->origin_y = origin.y();
  level->width = static_cast<uint32_t>(w);
  level->height = static_cast<uint32_t>(h);
}

// The levels of the world, without their grids placed.
std::vector<std::pair<LevelInfo, std::optional<InstanceId>>> FindLevels(
    const World& world) {
  std::vector<std::pair<LevelInfo, std::optional<InstanceId>>> levels;
  for (InstanceId id : world.instances()) {
    if (RoleOf(world, id) != MapRole::kLevel) continue;
    LevelInfo level;
    level.name = world.instance(id).name();
    level.floor_z = world.world_pose(id).translation().z();
    levels.emplace_back(level, id);
  }
  std::sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) {
    return std::pair(a.first.floor_z, a.first.name) <
           std::pair(b.first.floor_z, b.first.name);
  });
  if (levels.empty()) levels.emplace_back(LevelInfo{}, std::nullopt);
  return levels;
}

}  // namespace

LiveNavMap::LiveNavMap(const World& world, NavMapOptions options)
    : LiveNavMap(world, std::move(options), {}) {}

LiveNavMap::LiveNavMap(const World& world, NavMapOptions options,
                       std::vector<LevelInfo> placement)
    : options_(std::move(options)), placement_(std::move(placement)) {
  ValidateOptions(options_);
  for (const ClassPadding& p : options_.padding) {
    if (!world.taxonomy().Contains(p.class_name)) {
      throw Error(ErrorCode::kUnknownClass, "--pad " + p.class_name,
                  "the scene has no class \"" + p.class_name + "\"");
    }
  }
  Build(world);
}

bool LiveNavMap::WallsOn() const {
  switch (options_.walls) {
    case WallMode::kOn: return true;
    case WallMode::kOff: return false;
    case WallMode::kAuto: return num_doors_ > 0;
  }
  return false;
}

void LiveNavMap::Build(const World& world) {
  levels_.clear();
  grids_.clear();
  layers_.clear();
  tracked_.clear();
  live_.clear();
  by_name_.clear();
  num_tracked_ = 0;
  num_doors_ = 0;
  for (InstanceId id : world.instances()) {
    if (RoleOf(world, id) == MapRole::kDoor) ++num_doors_;
  }
  walls_on_ = WallsOn();
  const double margin =
      MaxPadding(options_) + (walls_on_ ? options_.wall_thickness : 0.0);
  for (auto& [level, level_id] : FindLevels(world)) {
    const double z0 = level.floor_z + options_.band_z0;
    const double z1 = level.floor_z + options_.band_z1;
    Aabb2 extent;
    const GeometrySet* level_geometry =
        level_id ? world.geometry(*level_id) : nullptr;
    if (level_geometry) {
      extent = level_geometry->aabb2;
    } else {
      for (InstanceId id : world.instances()) {
        const GeometrySet* g = world.geometry(id);
        if (!g || RoleOf(world, id) == MapRole::kLevel ||
            !MeetsBand(g->aabb3, z0, z1)) {
          continue;
        }
        extent.min = extent.min.cwiseMin(g->aabb2.min);
        extent.max = extent.max.cwiseMax(g->aabb2.max);
      }
      extent.min.array() -= margin;
      extent.max.array() += margin;
    }
    const std::string& level_name = level.name;  // clang 14: no capture
    const bool placed = std::any_of(
        placement_.begin(), placement_.end(),
        [&](const LevelInfo& p) { return p.name == level_name; });
    if (extent.is_empty() && !placed && !(options_.origin && options_.size)) {
      throw Error(ErrorCode::kBadValue,
                  level.name.empty() ? "map" : "level " + level.name,
                  "nothing to map: no instance meets the band " +
                      std::to_string(options_.band_z0) + ".." +
                      std::to_string(options_.band_z1) +
                      " m above the floor (give --origin and --size)");
    }
    if (extent.is_empty()) extent.min = extent.max = Vec2::Zero();
    const auto fixed =
        std::find_if(placement_.begin(), placement_.end(),
                     [&](const LevelInfo& p) { return p.name == level_name; });
    if (fixed != placement_.end()) {
      level.origin_x = fixed->origin_x;
      level.origin_y = fixed->origin_y;
      level.width = fixed->width;
      level.height = fixed->height;
    } else {
      PlaceGrid(options_, extent.min, extent.max, &level);
    }
    const size_t n = static_cast<size_t>(level.width) * level.height;
    Layer layer;
    layer.obstacles.assign(n, 0);
    layer.walls.assign(n, 0);
    layer.doors.assign(n, 0);
    if (level_geometry) {
      // Cells outside the level's footprint are unknown.
      layer.known.assign(n, 0);
      std::vector<uint32_t> cells;
      CoverCells(level_geometry->hull2.points,
                 FrameOf(level, options_.resolution), &cells);
      for (uint32_t c : cells) layer.known[c] = 1;
    } else {
      layer.known.assign(n, 1);
    }
    OccupancyGrid grid;
    grid.level = level.name;
    grid.resolution = options_.resolution;
    grid.origin_x = level.origin_x;
    grid.origin_y = level.origin_y;
    grid.origin_z = level.floor_z;
    grid.width = level.width;
    grid.height = level.height;
    grid.data.assign(n, kFree);
    levels_.push_back(level);
    grids_.push_back(std::move(grid));
    layers_.push_back(std::move(layer));
  }
  placement_ = levels_;
  for (InstanceId id : world.instances()) Track(world, id);
  for (size_t l = 0; l < grids_.size(); ++l) {
    for (uint32_t c = 0; c < grids_[l].data.size(); ++c) {
      grids_[l].data[c] = CellValue(l, c);
    }
  }
}

const std::vector<Vec2>& LiveNavMap::LocalBandFootprint(
    const Model& model, ModelId id, int link, size_t level, double z0,
    double z1, double tz) const {
  const uint64_t key = (static_cast<uint64_t>(id.index()) << 32) |
                       (static_cast<uint64_t>(link) << 16) | level;
  LocalFootprint& f = local_footprints_[key];
  if (!f.computed || f.tz != tz) {
    f.computed = true;
    f.tz = tz;
    f.points = BandFootprint(*model.links[link].geometry, z0 - tz, z1 - tz);
  }
  return f.points;
}

std::vector<uint32_t> LiveNavMap::Cover(const World& world, InstanceId id,
                                        MapRole role, size_t level) const {
  std::vector<uint32_t> cells;
  if (role == MapRole::kLevel || (role == MapRole::kRoom && !walls_on_)) {
    return cells;
  }
  const LevelInfo& info = levels_[level];
  const GridFrame frame = FrameOf(info, options_.resolution);
  const double z0 = info.floor_z + options_.band_z0;
  const double z1 = info.floor_z + options_.band_z1;
  const Instance& inst = world.instance(id);
  const Model& model = world.model(inst.model());
  const double pad =
      role == MapRole::kObstacle ? PaddingOf(world, id, options_) : 0.0;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const GeometrySet* g = world.link_geometry(id, l);
    if (!g || !MeetsBand(g->aabb3, z0, z1)) continue;
    if (role == MapRole::kRoom) {
      const Transform& X_WL =
          world.frame_tree().world_pose(inst.link_frame(l));
      for (const auto& outline : RoomOutlines(model.links[l], X_WL, *g)) {
        for (const auto& strip : WallStrips(outline, options_.wall_thickness)) {
          CoverCells(strip, frame, &cells);
        }
      }
      continue;
    }
    const Transform& X_WL = world.frame_tree().world_pose(inst.link_frame(l));
    if (model.links[l].geometry && TurnsAboutZOnly(X_WL)) {
      const std::vector<Vec2>& local = LocalBandFootprint(
          model, inst.model(), l, level, z0, z1, X_WL.translation().z());
      CoverCells(PadFootprint(MapInPlane(local, X_WL), pad), frame, &cells);
      continue;
    }
    CoverCells(PadFootprint(BandFootprint(*g, z0, z1), pad), frame, &cells);
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

void LiveNavMap::Track(const World& world, InstanceId id) {
  Tracked t;
  t.id = id;
  t.name = world.instance(id).name();
  t.role = RoleOf(world, id);
  t.version = world.geometry_version(id);
  t.cells.resize(levels_.size());
  for (size_t l = 0; l < levels_.size(); ++l) {
    t.cells[l] = Cover(world, id, t.role, l);
  }
  Add(t, +1);
  const uint32_t index = id.index();
  if (tracked_.size() <= index) {
    tracked_.resize(index + 1);
    live_.resize(index + 1, 0);
  }
  by_name_[t.name] = index;
  tracked_[index] = std::move(t);
  live_[index] = 1;
  ++num_tracked_;
}

void LiveNavMap::Add(const Tracked& t, int sign) {
  for (size_t l = 0; l < t.cells.size(); ++l) {
    Layer& layer = layers_[l];
    std::vector<uint32_t>* counts = nullptr;
    switch (t.role) {
      case MapRole::kObstacle: counts = &layer.obstacles; break;
      case MapRole::kRoom: counts = &layer.walls; break;
      case MapRole::kDoor: counts = &layer.doors; break;
      case MapRole::kLevel: continue;
    }
    for (uint32_t c : t.cells[l]) (*counts)[c] += sign;
  }
}

int8_t LiveNavMap::CellValue(size_t level, uint32_t cell) const {
  const Layer& layer = layers_[level];
  if (!layer.known[cell]) return kUnknown;
  if (layer.obstacles[cell] > 0) return kOccupied;
  if (layer.walls[cell] > 0 && layer.doors[cell] == 0) return kOccupied;
  return kFree;
}

std::vector<CellRect> LiveNavMap::Update(
    const World& world, const std::vector<InstanceId>& touched) {
  std::vector<CellRect> rects(grids_.size());
  // Which of the touched ids need work, and whether the levels or the
  // walls' presence change (then everything is rasterised again).
  std::vector<InstanceId> work;
  bool rebuild = false;
  long doors = static_cast<long>(num_doors_);
  std::set<uint32_t> seen;
  const auto tracked_at = [&](uint32_t index) -> const Tracked* {
    return index < tracked_.size() && live_[index] ? &tracked_[index]
                                                   : nullptr;
  };
  for (InstanceId id : touched) {
    if (!seen.insert(id.index()).second) continue;
    const Tracked* old = tracked_at(id.index());
    const bool alive = world.contains(id);
    if (old && old->id != id && world.contains(old->id)) {
      continue;  // a stale id; its slot holds another live instance
    }
    if (old && old->id == id && alive &&
        old->version == world.geometry_version(id) &&
        old->role == RoleOf(world, id)) {
      continue;  // nothing about it changed
    }
    if (!old && !alive) continue;
    if (old) {
      if (old->role == MapRole::kLevel) rebuild = true;
      if (old->role == MapRole::kDoor) --doors;
    }
    if (alive) {
      const MapRole role = RoleOf(world, id);
      if (role == MapRole::kLevel) rebuild = true;
      if (role == MapRole::kDoor) ++doors;
    }
    work.push_back(id);
  }
  if (options_.walls == WallMode::kAuto &&
      ((doors > 0) != (num_doors_ > 0))) {
    rebuild = true;
  }
  if (rebuild) {
    const std::vector<OccupancyGrid> before = grids_;
    Build(world);
    for (size_t l = 0; l < grids_.size(); ++l) {
      if (l >= before.size() || before[l].width != grids_[l].width ||
          before[l].height != grids_[l].height) {
        rects[l] = {0, 0, grids_[l].width, grids_[l].height};
        continue;
      }
      for (uint32_t c = 0; c < grids_[l].data.size(); ++c) {
        if (before[l].data[c] == grids_[l].data[c]) continue;
        const uint32_t col = c % grids_[l].width, row = c / grids_[l].width;
        CellRect& r = rects[l];
        if (r.empty()) r = {col, row, col + 1, row + 1};
        r = {std::min(r.col0, col), std::min(r.row0, row),
             std::max(r.col1, col + 1), std::max(r.row1, row + 1)};
      }
    }
    return rects;
  }
  std::vector<std::vector<uint32_t>> dirty(grids_.size());
  for (InstanceId id : work) {
    const uint32_t index = id.index();
    if (const Tracked* old = tracked_at(index)) {
      // The instance before the batch (or the removed one in its slot).
      Add(*old, -1);
      for (size_t l = 0; l < old->cells.size(); ++l) {
        dirty[l].insert(dirty[l].end(), old->cells[l].begin(),
                        old->cells[l].end());
      }
      if (old->role == MapRole::kDoor) --num_doors_;
      by_name_.erase(old->name);
      live_[index] = 0;
      --num_tracked_;
    }
    if (!world.contains(id)) continue;
    Track(world, id);
    const Tracked& now = tracked_[index];
    if (now.role == MapRole::kDoor) ++num_doors_;
    for (size_t l = 0; l < now.cells.size(); ++l) {
      dirty[l].insert(dirty[l].end(), now.cells[l].begin(),
                      now.cells[l].end());
    }
  }
  for (size_t l = 0; l < grids_.size(); ++l) {
    OccupancyGrid& grid = grids_[l];
    CellRect& r = rects[l];
    for (uint32_t c : dirty[l]) {
      const int8_t v = CellValue(l, c);
      if (grid.data[c] == v) continue;
      grid.data[c] = v;
      const uint32_t col = c % grid.width, row = c / grid.width;
      if (r.empty()) {
        r = {col, row, col + 1, row + 1};
      } else {
        r = {std::min(r.col0, col), std::min(r.row0, row),
             std::max(r.col1, col + 1), std::max(r.row1, row + 1)};
      }
    }
  }
  return rects;
}

std::vector<CellRect> LiveNavMap::Update(
    const World& world, const incremental::UpdateBatch& batch) {
  std::vector<InstanceId> touched;
  const FrameTree& frames = world.frame_tree();
  const auto below = [&](const std::optional<FrameId>& frame) {
    if (!frame) return;
    for (FrameId f : frames.Subtree(*frame)) {
      if (auto id = world.instance_of(f)) touched.push_back(*id);
    }
  };
  const auto known = [&](const std::string& name) {
    auto it = by_name_.find(name);
    if (it != by_name_.end()) touched.push_back(tracked_[it->second].id);
  };
  for (const incremental::Update& u : batch.updates) {
    std::visit(
        [&](const auto& op) {
          using T = std::decay_t<decltype(op)>;
          if constexpr (std::is_same_v<T, incremental::PoseUpdate> ||
                        std::is_same_v<T, incremental::GnssUpdate> ||
                        std::is_same_v<T, incremental::ReparentUpdate>) {
            below(frames.Find(op.frame));
          } else if constexpr (std::is_same_v<T, incremental::JointsUpdate>) {
            below(frames.Find(op.instance));
          } else if constexpr (std::is_same_v<T, incremental::AddUpdate>) {
            known(op.name);
            below(frames.Find(op.name));
          } else if constexpr (std::is_same_v<T, incremental::RemoveUpdate>) {
            known(op.name);
          }
        },
        u.op);
  }
  return Update(world, touched);
}

std::vector<OccupancyGrid> RasteriseWorld(const World& world,
                                          const NavMapOptions& options) {
  return LiveNavMap(world, options).grids();
}

std::vector<OccupancyGrid> RasteriseWorld(const World& world,
                                          const NavMapOptions& options,
                                          std::vector<LevelInfo> placement) {
  return LiveNavMap(world, options, std::move(placement)).grids();
}

}  // namespace semap::maps

// SPDX-License-Identifier: Apache-2.0
// LiveNavMap: the navigation maps of a World (one OccupancyGrid per level,
// docs/navmap.md), kept current batch by batch. It holds, per level, how
// many obstacle footprints, walls and doors cover each cell and, per
// instance, the cells it covers, so an update re-rasterises only the
// instances that moved and recomputes only the cells they covered before
// and after; the grids then equal a full rasterisation of the world.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/id.h"
#include "core/world/world.h"
#include "incremental/update_batch.h"
#include "maps/nav_map_options.h"
#include "maps/occupancy_grid.h"

namespace semap::maps {

/** A level of the map: its name, floor height and grid placement. */
struct LevelInfo {
  std::string name;     // the Level instance's name, "" without levels
  double floor_z = 0.0;  // world z of the floor
  double origin_x = 0.0, origin_y = 0.0;
  uint32_t width = 0, height = 0;
};

/** What an instance is to the map (by class, through the taxonomy). */
enum class MapRole {
  kObstacle,  // anything else: its footprint in the band is occupied
  kRoom,      // Room or a subclass: walls on its footprint's boundary
  kDoor,      // Door or a subclass: clears walls under its footprint
  kLevel,     // Level or a subclass: defines a level, never drawn
};

/**
 * The navigation maps of a world, re-rasterised incrementally.
 *
 * Copyable and movable value type (it borrows no world: every call that
 * reads one takes it as an argument, and it must be the same world,
 * mutated only through the batches given to Update).
 *
 * Invariant: after construction and after every Update, grids() equals
 * LiveNavMap(world, options, levels()).grids() for the world as it then
 * is. Each level's grid keeps the place it got at construction (an object
 * that leaves it is clipped); a level added later is placed when it comes.
 */
class LiveNavMap {
 public:
  LiveNavMap(const LiveNavMap&) = default;
  LiveNavMap& operator=(const LiveNavMap&) = default;
  LiveNavMap(LiveNavMap&&) = default;
  LiveNavMap& operator=(LiveNavMap&&) = default;

  /**
   * Rasterises every level of `world`.
   * @throws Error kBadValue / kNotANumber for bad options (ValidateOptions),
   *   kBadValue when a level has nothing to map (no extent: no instance
   *   meets its band and no size is given) or its grid would exceed
   *   kMaxCells.
   */
  LiveNavMap(const World& world, NavMapOptions options);

  /**
   * The same with the grids placed as `placement` says (origin, width and
   * height of each level, by name; levels it does not name are placed as
   * above): the full rasterisation a live map equals after objects moved
   * beyond the extent it was built with (levels() of that map).
   * @throws as above.
   */
  LiveNavMap(const World& world, NavMapOptions options,
             std::vector<LevelInfo> placement);

  /** One grid per level, ordered by floor height, then name. */
  const std::vector<OccupancyGrid>& grids() const { return grids_; }
  const std::vector<LevelInfo>& levels() const { return levels_; }
  const NavMapOptions& options() const { return options_; }

  /**
   * Re-rasterises the given instances: moved, joints changed or added
   * (those in the world) and removed (ids the world no longer contains).
   * Ids not tracked and not in the world are ignored, so are duplicates.
   * When a Level instance is among them, or a room or door appears or
   * changes while walls are kAuto and the world's door count crosses zero,
   * everything is rasterised again.
   * @returns per level (parallel to grids()) the smallest rectangle holding
   *   every cell whose value changed; empty when none did.
   */
  std::vector<CellRect> Update(const World& world,
                               const std::vector<InstanceId>& touched);

  /**
   * Update for a batch the world has just applied (Engine::Apply): the
   * instances owning a frame below a posed, reparented or jointed frame,
   * the added ones and the removed ones (by name, as this map knew them).
   */
  std::vector<CellRect> Update(const World& world,
                               const incremental::UpdateBatch& batch);

  /** The instances the map tracks. */
  size_t num_tracked() const { return num_tracked_; }

 private:
  // One instance's contribution: its role and, per level, the cells it
  // covers (sorted, unique).
  struct Tracked {
    InstanceId id;
    std::string name;
    MapRole role = MapRole::kObstacle;
    uint64_t version = 0;
    std::vector<std::vector<uint32_t>> cells;  // per level
  };
  // Per-level cell counters.
  struct Layer {
    std::vector<uint32_t> obstacles;
    std::vector<uint32_t> walls;
    std::vector<uint32_t> doors;
    std::vector<uint8_t> known;
  };

  void Build(const World& world);
  void Track(const World& world, InstanceId id);
  void Add(const Tracked& t, int sign);
  int8_t CellValue(size_t level, uint32_t cell) const;
  bool WallsOn() const;
  std::vector<uint32_t> Cover(const World& world, InstanceId id, MapRole role,
                              size_t level) const;

  // A link's band footprint in its own frame, for the band's height in
  // that frame (`tz`: the link frame's world height): a link that only
  // turns about z and slides maps it instead of cutting its hull again.
  struct LocalFootprint {
    bool computed = false;
    double tz = 0.0;
    std::vector<Vec2> points;
  };
  const std::vector<Vec2>& LocalBandFootprint(const Model& model, ModelId id,
                                              int link, size_t level,
                                              double z0, double z1,
                                              double tz) const;

  NavMapOptions options_;
  // By (model, link, level); a cache: the same for every instance.
  mutable std::unordered_map<uint64_t, LocalFootprint> local_footprints_;
  std::vector<LevelInfo> placement_;  // fixed grid places, by level name
  std::vector<LevelInfo> levels_;
  std::vector<OccupancyGrid> grids_;
  std::vector<Layer> layers_;
  std::vector<Tracked> tracked_;  // by InstanceId::index()
  std::vector<uint8_t> live_;     // tracked_[i] holds an instance
  std::unordered_map<std::string, uint32_t> by_name_;
  size_t num_tracked_ = 0;
  size_t num_doors_ = 0;
  bool walls_on_ = false;
};

/** A full rasterisation: LiveNavMap(world, options).grids(). */
std::vector<OccupancyGrid> RasteriseWorld(const World& world,
                                          const NavMapOptions& options);
/** The same placed as `placement` (see LiveNavMap). */
std::vector<OccupancyGrid> RasteriseWorld(const World& world,
                                          const NavMapOptions& options,
                                          std::vector<LevelInfo> placement);

}  // namespace semap::maps

// SPDX-License-Identifier: Apache-2.0
// LiveNavMap against a full rasterisation: random batches of moves, joint
// changes, removals and additions on examples/navmap, applied through the
// engine; after every batch the live grids equal a from-scratch map placed
// the same way, and every changed cell lies in the returned rectangle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "maps/live_nav_map.h"

namespace semap::maps {
namespace {

const std::string kScene =
    std::string(SEMAP_SOURCE_DIR) + "/examples/navmap/navmap.yaml";

Transform Pose(double x, double y, double z, double yaw) {
  Transform X = Transform::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  X.translation() = Vec3(x, y, z);
  return X;
}

// Checks grids and rectangles; returns how many cells changed.
size_t CheckStep(const std::vector<OccupancyGrid>& before,
                 const LiveNavMap& live, const std::vector<CellRect>& rects,
                 const World& world) {
  const std::vector<OccupancyGrid> full =
      RasteriseWorld(world, live.options(), live.levels());
  EXPECT_EQ(full.size(), live.grids().size());
  EXPECT_EQ(rects.size(), live.grids().size());
  size_t changed = 0;
  for (size_t l = 0; l < full.size() && l < live.grids().size(); ++l) {
    const OccupancyGrid& g = live.grids()[l];
    EXPECT_EQ(g.data, full[l].data) << "level " << g.level;
    for (uint32_t r = 0; r < g.height; ++r) {
      for (uint32_t c = 0; c < g.width; ++c) {
        if (g.at(c, r) == before[l].at(c, r)) continue;
        ++changed;
        const CellRect& rect = rects[l];
        EXPECT_TRUE(c >= rect.col0 && c < rect.col1 && r >= rect.row0 &&
                    r < rect.row1)
            << "cell " << c << "," << r << " outside the changed rectangle";
      }
    }
  }
  return changed;
}

class LiveNavMapDifferential : public ::testing::TestWithParam<uint32_t> {};

TEST_P(LiveNavMapDifferential, EqualsFullRasterisationAfterEveryBatch) {
  const uint32_t seed = GetParam();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  const SceneDescription scene = LoadScene(kScene);
  incremental::Engine engine(BuildWorld(scene), {});
  NavMapOptions options;
  options.padding = {{"Person", 0.5}, {"Chair", 0.2}};
  LiveNavMap live(engine.world(), options);
  const std::vector<std::string> movers = {
      "chair_1", "chair_2", "chair_3", "table_1", "table_2",
      "person_1", "person_2", "door_office_lab", "shelf_1"};
  std::uniform_real_distribution<double> ux(-1.0, 11.0), uy(-1.0, 7.0),
      yaw(-3.2, 3.2);
  size_t changed = 0, nonempty_rects = 0;
  int added = 0;
  for (int step = 0; step < 120; ++step) {
    incremental::UpdateBatch batch;
    const int kind = static_cast<int>(rng() % 10);
    const std::string who = movers[rng() % movers.size()];
    const double floor =
        engine.world().world_pose(*engine.world().FindInstance(who))
            .translation().z();
    if (kind < 7) {
      batch.Pose(who, Pose(ux(rng), uy(rng), floor, yaw(rng)));
      if (kind == 0) {  // two at once
        batch.Pose(movers[rng() % movers.size()],
                   Pose(ux(rng), uy(rng), 0.0, yaw(rng)));
      }
    } else if (kind == 7) {
      const std::string name = "visitor_" + std::to_string(added++);
      batch.Add(name, "person", "map", Pose(ux(rng), uy(rng), 3.0, 0.0));
    } else if (kind == 8 && added > 0) {
      batch.Remove("visitor_" + std::to_string(rng() % added));
    } else {
      // A person moves and one sits down somewhere else in the same batch.
      batch.Pose("person_1", Pose(ux(rng), uy(rng), 0.0, yaw(rng)));
      batch.Pose("person_2", Pose(ux(rng), uy(rng), 3.0, yaw(rng)));
    }
    const std::vector<OccupancyGrid> before = live.grids();
    auto result = engine.Apply(batch);
    if (!result) continue;  // removing a visitor already removed
    const std::vector<CellRect> rects = live.Update(engine.world(), batch);
    const size_t n = CheckStep(before, live, rects, engine.world());
    changed += n;
    for (const CellRect& r : rects) nonempty_rects += !r.empty();
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(changed, 1000u);
  EXPECT_GT(nonempty_rects, 50u);
}

INSTANTIATE_TEST_SUITE_P(Seeds, LiveNavMapDifferential,
                         ::testing::Values(1u, 2u, 3u));

TEST(LiveNavMap, UpdateByIdsAndLevelMoves) {
  const SceneDescription scene = LoadScene(kScene);
  World world = BuildWorld(scene);
  LiveNavMap live(world, NavMapOptions{});
  const InstanceId chair = *world.FindInstance("chair_1");
  // Unchanged instances change nothing.
  for (const CellRect& r : live.Update(world, {chair})) EXPECT_TRUE(r.empty());
  std::vector<OccupancyGrid> before = live.grids();
  ASSERT_TRUE(world.SetPose(chair, Pose(4, 5, 0, 0.3)).has_value());
  std::vector<CellRect> rects = live.Update(world, {chair});
  EXPECT_FALSE(rects[0].empty());
  EXPECT_TRUE(rects[1].empty());
  EXPECT_GT(CheckStep(before, live, rects, world), 0u);
  // Removing a door closes its wall opening.
  before = live.grids();
  const InstanceId door = *world.FindInstance("door_office_lab");
  ASSERT_TRUE(world.RemoveInstance(door).has_value());
  rects = live.Update(world, {door});
  EXPECT_GT(CheckStep(before, live, rects, world), 10u);
  // Moving the first floor's level re-rasterises it where it now is.
  before = live.grids();
  const InstanceId first = *world.FindInstance("first");
  ASSERT_TRUE(world.SetPose(first, Pose(0, 0, 3.5, 0)).has_value());
  rects = live.Update(world, {first});
  EXPECT_DOUBLE_EQ(live.grids()[1].origin_z, 3.5);
  CheckStep(before, live, rects, world);
}

}  // namespace
}  // namespace semap::maps

// SPDX-License-Identifier: Apache-2.0
// Topological restructuring on the office (paper 4.2, Figs. 14-15):
// examples/office/office_bind.yaml's `bind` specs put what stands on a
// table or in a cabinet under it in the frame tree; moving the table moves
// the mug with its relations, and the frame-subtree inventory of every
// table and storage piece equals the spatial query's transitive answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/query/inventory.h"
#include "core/scene/scene.h"
#include "rules/semantic_map.h"

namespace semap {
namespace {

const std::string kScene =
    std::string(SEMAP_SOURCE_DIR) + "/examples/office/office_bind.yaml";

const SceneDescription& Scene() {
  static const SceneDescription kDesc = LoadScene(kScene);
  return kDesc;
}

std::vector<Query> BindQueries(const World& world) {
  std::vector<Query> out;
  for (const RelationSpecDesc& d : Scene().relations) {
    if (d.bind.value_or(false)) out.push_back(SpecQuery(CompileSpec(d, world)));
  }
  return out;
}

std::vector<std::string> Names(const World& world,
                               const std::vector<InstanceId>& ids) {
  std::vector<std::string> out;
  for (InstanceId id : ids) out.push_back(world.instance(id).name());
  return out;
}

std::vector<std::string> Carried(const World& world, const std::string& name) {
  const FrameId frame = *world.frame_tree().Find(name);
  return Names(world, CarriedInstances(world, Inventory(world, frame)));
}

std::vector<std::string> Supported(const World& world, const std::string& name) {
  return Names(world, SupportedClosure(world, *world.FindInstance(name),
                                       BindQueries(world)));
}

bool Holds(const rules::SemanticMap& map, const std::string& rel,
           const std::string& s, const std::string& o) {
  const World& world = map.engine().world();
  const std::vector<PairFact> facts = map.engine().Facts(rel).value();
  for (const PairFact& f : facts) {
    if (PartyName(world, f.subject) == s && PartyName(world, f.object) == o) {
      return true;
    }
  }
  return false;
}

TEST(Restructuring, TheMugIsBoundUnderItsDesk) {
  rules::SemanticMap map(Scene());
  const World& world = map.engine().world();
  const FrameTree& tree = world.frame_tree();
  const FrameId mug = world.instance(*world.FindInstance("mug_fig11")).frame();
  EXPECT_EQ(tree.name(tree.parent(mug)), "desk_fig11");
  const std::vector<std::string> carried = Carried(world, "desk_fig11");
  EXPECT_NE(std::find(carried.begin(), carried.end(), "mug_fig11"), carried.end());
}

TEST(Restructuring, MovingTheDeskCarriesTheMugAndItsRelations) {
  rules::SemanticMap map(Scene());
  const World& world = map.engine().world();
  const InstanceId desk = *world.FindInstance("desk_fig11");
  const InstanceId mug = *world.FindInstance("mug_fig11");
  const Transform X_WD = world.world_pose(desk);
  const Transform X_DM = X_WD.inverse() * world.world_pose(mug);
  // Slide the desk 0.4 m along x and turn it by 0.2 rad about its frame.
  Transform X_WD_new = X_WD;
  X_WD_new.translation() += Vec3(0.4, 0.0, 0.0);
  X_WD_new.linear() =
      Eigen::AngleAxisd(0.2, Vec3::UnitZ()).toRotationMatrix() * X_WD.linear();
  const FrameTree& tree = world.frame_tree();
  const Transform X_WP = tree.world_pose(tree.parent(world.instance(desk).frame()));
  incremental::UpdateBatch batch;
  batch.Pose("desk_fig11", X_WP.inverse() * X_WD_new);
  auto result = map.Apply(batch);
  ASSERT_TRUE(result.has_value()) << result.errors().front().ToString();
  // No mug_on_table line: the fact held before and holds after.
  for (const ChangeLine& l : result->changes) {
    EXPECT_FALSE(l.subject == "mug_fig11" && l.rel == "mug_on_table")
        << FormatChangeLine(l);
  }
  const Transform X_WM = world.world_pose(mug);
  EXPECT_TRUE(X_WM.isApprox(X_WD_new * X_DM, 1e-12));
  EXPECT_GT((X_WM.translation() - (X_WD * X_DM).translation()).norm(), 0.3);
  EXPECT_TRUE(Holds(map, "mug_on_table", "mug_fig11", "desk_fig11"));
  EXPECT_TRUE(Holds(map, "rides_on_table", "mug_fig11", "desk_fig11"));
  const std::vector<std::string> carried = Carried(world, "desk_fig11");
  EXPECT_NE(std::find(carried.begin(), carried.end(), "mug_fig11"), carried.end());
  EXPECT_EQ(carried, Supported(world, "desk_fig11"));
}

TEST(Restructuring, EveryInventoryEqualsTheSpatialQuery) {
  rules::SemanticMap map(Scene());
  const World& world = map.engine().world();
  size_t carriers = 0, carried = 0;
  for (InstanceId id : world.instances()) {
    if (!world.IsA(id, "Table") && !world.IsA(id, "Storage")) continue;
    const std::string& name = world.instance(id).name();
    const std::vector<std::string> inv = Carried(world, name);
    EXPECT_EQ(inv, Supported(world, name)) << name;
    carriers += inv.empty() ? 0 : 1;
    carried += inv.size();
  }
  // The office puts things on most tables and in every shelf.
  EXPECT_GT(carriers, 20u);
  EXPECT_GT(carried, 80u);
}

}  // namespace
}  // namespace semap

// SPDX-License-Identifier: Apache-2.0
// Tests for building a World from a scene description.
#include "core/scene/scene_world.h"

#include <gtest/gtest.h>

#include "tests/common/builders.h"

namespace semap {
namespace {

const std::string kScene = R"(
semap: 1
taxonomy:
  Furniture: null
  Table: Furniture
  Mug: null
models:
)" + test::BoxModelYaml("table", "Table", "base", "[1.0, 1.0, 0.1]", "0.7") +
                           test::kMugModelYaml + R"(instances:
  - name: mug1
    model: mug
    parent: table1
    pose: {xyz: [0.1, 0, 0.75]}
  - name: table1
    model: table
    pose: {xyz: [2, 0, 0], rpy: [0, 0, 1.5707963267948966]}
)";

TEST(SceneWorld, ChildBeforeParentInFileStillBuilds) {
  const SceneDescription scene = LoadSceneString(kScene, ".", "t.yaml");
  const World world = BuildWorld(scene);
  EXPECT_EQ(world.num_instances(), 2u);
  const auto mug = world.FindInstance("mug1");
  const auto table = world.FindInstance("table1");
  ASSERT_TRUE(mug && table);
  EXPECT_EQ(world.frame_tree().parent(world.instance(*mug).frame()),
            world.instance(*table).frame());
  // The mug's world position composes the table's yaw.
  const Vec3 p = world.world_pose(*mug).translation();
  EXPECT_NEAR(p.x(), 2.0, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  EXPECT_NEAR(p.z(), 0.75, 1e-12);
  EXPECT_TRUE(world.taxonomy().IsA("Table", "Furniture"));
}

TEST(SceneWorld, GeometryFollowsTheSceneShapes) {
  const World world = BuildWorld(LoadSceneString(kScene, ".", "t.yaml"));
  const GeometrySet* g = world.geometry(*world.FindInstance("table1"));
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->aabb3.min.z(), 0.65, 1e-9);
  EXPECT_NEAR(g->aabb3.max.z(), 0.75, 1e-9);
}

TEST(SceneWorld, OfficeExampleBuilds) {
  const SceneDescription scene =
      LoadScene(std::string(SEMAP_SOURCE_DIR) + "/examples/office/office.yaml");
  const World world = BuildWorld(scene);
  EXPECT_EQ(world.num_instances(), scene.instances.size());
  EXPECT_GE(world.num_instances(), 300u);
  for (InstanceId id : world.instances()) {
    EXPECT_NE(world.geometry(id), nullptr) << world.instance(id).name();
  }
}

}  // namespace
}  // namespace semap

// SPDX-License-Identifier: Apache-2.0
// The Panda over a desk (examples/arm, paper Fig. 20): only the links below
// a moved joint are re-computed (the engine's BatchCounters: moving joint 7
// walks and refreshes fewer frames and parties than joint 1, exactly the
// frames of the joint's subtree), and the recorded reach gives the per-link
// relations it was made for: the fingers near the mug over the desk, the
// hand in the shelf's top board, neither back at the ready pose.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "incremental/update_batch.h"
#include "rules/semantic_map.h"

namespace semap {
namespace {

const std::string kDir = std::string(SEMAP_SOURCE_DIR) + "/examples/arm/";

const SceneDescription& Arm() {
  static const SceneDescription kScene = LoadScene(kDir + "arm.yaml");
  return kScene;
}

// Links in the subtree below joint `name` (its child link and everything
// attached to it), from the model's joint table.
int LinksBelow(const Model& m, const std::string& name) {
  const Joint& joint = m.joints[*m.FindJoint(name)];
  std::function<int(int)> count = [&](int link) {
    int n = 1;
    for (const Joint& j : m.joints) {
      if (j.parent_link == link) n += count(j.child_link);
    }
    return n;
  };
  return count(joint.child_link);
}

incremental::BatchCounters MoveJoint(rules::SemanticMap& map,
                                     const std::string& joint, double q) {
  incremental::UpdateBatch batch;
  batch.Joints("panda", {{joint, q}});
  auto result = map.Apply(batch);
  EXPECT_TRUE(result.has_value()) << result.errors().front().ToString();
  return map.engine().last_counters();
}

TEST(Arm, OnlyTheLinksBelowAMovedJointAreRecomputed) {
  rules::SemanticMap map(Arm());
  const World& world = map.engine().world();
  const Model& panda =
      world.model(world.instance(*world.FindInstance("panda")).model());
  const incremental::BatchCounters c7 = MoveJoint(map, "panda_joint7", 1.2);
  const incremental::BatchCounters c1 = MoveJoint(map, "panda_joint1", 0.3);
  EXPECT_EQ(c7.frames_touched, LinksBelow(panda, "panda_joint7"));
  EXPECT_EQ(c1.frames_touched, LinksBelow(panda, "panda_joint1"));
  EXPECT_LT(c7.frames_touched, c1.frames_touched);
  EXPECT_LT(c7.parties_refreshed, c1.parties_refreshed);
  EXPECT_LE(c7.narrow_phase_tests, c1.narrow_phase_tests);
  EXPECT_EQ(c7.instances_touched, 1);
}

std::vector<incremental::UpdateBatch> Reach() {
  std::ifstream in(kDir + "reach.jsonl");
  std::stringstream text;
  text << in.rdbuf();
  auto batches = incremental::ParseUpdateStream(text.str());
  EXPECT_TRUE(batches.has_value());
  return batches.has_value() ? *batches : std::vector<incremental::UpdateBatch>{};
}

bool Holds(const rules::SemanticMap& map, const std::string& spec,
           const std::string& subject, const std::string& object) {
  const World& world = map.engine().world();
  const std::vector<PairFact> facts = map.engine().Facts(spec).value();
  for (const PairFact& f : facts) {
    if (PartyName(world, f.subject) == subject &&
        PartyName(world, f.object) == object) {
      return true;
    }
  }
  return false;
}

TEST(Arm, TheReachTouchesTheMugAndTheShelfAndComesBack) {
  rules::SemanticMap map(Arm());
  const std::vector<incremental::UpdateBatch> reach = Reach();
  ASSERT_EQ(reach.size(), 80u);  // four segments of 20 steps
  const auto apply_until = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) ASSERT_TRUE(map.Apply(reach[i]).has_value());
  };
  EXPECT_FALSE(Holds(map, "link_near_mug", "panda/panda_leftfinger", "mug"));
  apply_until(0, 20);  // over the mug
  EXPECT_TRUE(Holds(map, "link_near_mug", "panda/panda_leftfinger", "mug"));
  EXPECT_TRUE(Holds(map, "link_near_mug", "panda/panda_rightfinger", "mug"));
  EXPECT_TRUE(Holds(map, "link_above_desk", "panda/panda_hand", "desk"));
  EXPECT_FALSE(Holds(map, "link_intersects_shelf", "panda/panda_hand", "shelf/board_3"));
  apply_until(20, 60);  // back to ready, then into the shelf
  EXPECT_FALSE(Holds(map, "link_near_mug", "panda/panda_leftfinger", "mug"));
  EXPECT_TRUE(Holds(map, "link_intersects_shelf", "panda/panda_hand", "shelf/board_3"));
  EXPECT_TRUE(Holds(map, "link_intersects_shelf", "panda/panda_leftfinger", "shelf/board_3"));
  apply_until(60, 80);  // ready again
  EXPECT_EQ(map.engine().Facts("link_intersects_shelf")->size(), 0u);
  EXPECT_EQ(map.engine().Facts("link_near_mug")->size(), 0u);
}

}  // namespace
}  // namespace semap

// SPDX-License-Identifier: Apache-2.0
// The narrow phase on the worker pool gives what one thread gives: on the
// office scene, an engine with four threads and one with one thread have
// the same initial grounding and the same changes for batches that move
// every object at once (large passes, run on the pool) and one object (small
// ones, on the caller's thread). The counters show the pool was used.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"
#include "tests/common/builders.h"
#include "tests/common/office_moves.h"

namespace semap::incremental {
namespace {

// An engine on the office whose pool has `threads` threads (the pool reads
// SEMAP_THREADS when the engine is made).
Engine OfficeEngine(const SceneDescription& scene, int threads) {
  const char* old = std::getenv("SEMAP_THREADS");
  const std::string saved = old != nullptr ? old : "";
  setenv("SEMAP_THREADS", std::to_string(threads).c_str(), 1);
  Engine e(BuildWorld(scene), scene.relations);
  if (old != nullptr) {
    setenv("SEMAP_THREADS", saved.c_str(), 1);
  } else {
    unsetenv("SEMAP_THREADS");
  }
  return e;
}

// Every movable instance (not a room) nudged by up to `step` in x and y and
// turned a little: most of the office's pairs are re-tested.
UpdateBatch MoveAll(const World& w, std::mt19937& rng, double step) {
  std::uniform_real_distribution<double> d(-step, step);
  UpdateBatch b;
  for (InstanceId id : w.instances()) {
    const Instance& inst = w.instance(id);
    if (w.taxonomy().IsA(w.model(inst.model()).class_name, "Room")) continue;
    const Transform X = w.world_pose(id);
    Transform Y = X;
    Y.translation() += Vec3(d(rng), d(rng), 0.0);
    Y.linear() = Eigen::AngleAxisd(d(rng), Vec3::UnitZ()).toRotationMatrix() *
                 X.linear();
    b.Pose(inst.name(), Y);
  }
  return b;
}

TEST(ParallelNarrowPhase, FourThreadsGiveWhatOneThreadGives) {
  const SceneDescription scene =
      LoadScene(std::string(SEMAP_SOURCE_DIR) + "/examples/office/office.yaml");
  Engine one = OfficeEngine(scene, 1);
  Engine four = OfficeEngine(scene, 4);
  ASSERT_EQ(testing::ChangeText(four.InitialGrounding().changes),
            testing::ChangeText(one.InitialGrounding().changes));
  EXPECT_GT(four.last_counters().parallel_tests, 0);
  EXPECT_EQ(one.last_counters().parallel_tests, 0);

  std::mt19937 rng(11);
  testing::OfficeSpots spots(one.world());
  int changed = 0, parallel = 0;
  for (int round = 0; round < 6; ++round) {
    // A batch that moves everything, then one that moves one mug.
    const UpdateBatch all = MoveAll(one.world(), rng, 0.3);
    UpdateBatch mug;
    mug.Pose(spots.mugs[round % spots.mugs.size()],
             MakeTransform(spots.tops[round % spots.tops.size()],
                           Mat3::Identity()));
    for (const UpdateBatch* b : std::vector<const UpdateBatch*>{&all, &mug}) {
      auto a = one.Apply(*b);
      auto c = four.Apply(*b);
      ASSERT_TRUE(a.has_value()) << a.errors().front().ToString();
      ASSERT_TRUE(c.has_value()) << c.errors().front().ToString();
      EXPECT_EQ(testing::ChangeText(c->changes), testing::ChangeText(a->changes));
      EXPECT_EQ(c->counters.narrow_phase_tests, a->counters.narrow_phase_tests);
      changed += static_cast<int>(a->changes.size());
      parallel += c->counters.parallel_tests;
    }
    EXPECT_EQ(four.last_counters().parallel_tests, 0);  // the one mug
  }
  EXPECT_EQ(testing::ChangeText(four.InitialGrounding().changes),
            testing::ChangeText(one.InitialGrounding().changes));
  // Not vacuous: the batches changed facts and ran on the pool.
  EXPECT_GT(changed, 100);
  EXPECT_GT(parallel, 1000);
}

}  // namespace
}  // namespace semap::incremental

// SPDX-License-Identifier: Apache-2.0
// The broad phase really culls: in a world of 10,000 boxes on a grid, a
// small move of one box costs a bounded number of candidate pairs and
// narrow-phase tests (the engine's BatchCounters) for each culled kind of
// spec (range, overlap, directional, `on`), far below the 10,000 pairs the
// moved box forms and the 10^8 pairs of the world. The negative control is
// a spec the catalogue gives no cull condition (rcc8): there the same
// counter reaches every other box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "core/geometry/mesh.h"
#include "incremental/engine.h"
#include "tests/common/builders.h"

namespace semap::incremental {
namespace {

constexpr int kSide = 100;  // kSide x kSide boxes
constexpr int kBoxes = kSide * kSide;
constexpr double kSpacing = 1.0;
constexpr double kBoxSize = 0.4;
// Far below kBoxes: a moved box meets its few grid neighbours (and each
// side of a spec tests it once as subject and once as object).
constexpr int kMaxCandidates = 64;

std::string BoxName(int i) {
  return test::Named("box", i);
}

World BoxGrid() {
  World w;
  EXPECT_TRUE(w.taxonomy().AddClass("Box", "").has_value());
  auto model = w.AddModel(test::MakeModel(
      "box", "Box",
      {test::MakeLink("body", {test::BoxShape(Vec3::Constant(kBoxSize),
                                              Vec3(0, 0, kBoxSize / 2))})}));
  EXPECT_TRUE(model.has_value());
  const FrameId map = *w.frame_tree().Find("map");
  for (int i = 0; i < kBoxes; ++i) {
    const double x = kSpacing * (i % kSide), y = kSpacing * (i / kSide);
    // Every other row stands on a box of the row before (for `on`).
    const double z = (i / kSide) % 2 == 1 ? kBoxSize : 0.0;
    auto id =
        w.AddInstance(BoxName(i), *model, map,
                      test::Translation(x, y - (z > 0 ? kSpacing : 0), z));
    EXPECT_TRUE(id.has_value());
  }
  return w;
}

RelationSpecDesc Spec(const std::string& test, const std::string& subject) {
  RelationSpecDesc d;
  d.name = test;
  d.test = test;
  if (subject.empty()) {
    d.subject.class_name = "Box";
  } else {
    d.subject.names = {subject};
  }
  d.object.class_name = "Box";
  return d;
}

// Moves box `i` by (dx, dy) from its grid place and returns the counters.
BatchCounters Move(Engine& engine, int i, double dx, double dy) {
  const Transform X = engine.world().frame_tree().relative_pose(
      *engine.world().frame_tree().Find(BoxName(i)));
  UpdateBatch batch;
  batch.Pose(BoxName(i),
             test::Translation(X.translation().x() + dx,
                               X.translation().y() + dy, X.translation().z()));
  auto result = engine.Apply(batch);
  EXPECT_TRUE(result.has_value());
  return result.has_value() ? result->counters : BatchCounters{};
}

// A few boxes away from the grid's border, each moved a little and back.
const std::vector<int> kMovers = {5050, 2323, 7171, 4242, 6565};

TEST(EngineCulling, SmallMovesTestFewPairsAmongTenThousandBoxes) {
  RelationSpecDesc near = Spec("within_range", "");
  near.range = 0.3;
  RelationSpecDesc left = Spec("left_of", "");
  left.mode = Mode::kRelaxed;
  Engine engine(BoxGrid(),
                {near, Spec("intersects", ""), left, Spec("on", "")});
  ASSERT_GT(engine.num_facts(), 0u);
  int added = 0, removed = 0, most = 0;
  for (int i : kMovers) {
    SCOPED_TRACE(BoxName(i));
    // Towards the next box: within range of it, then back.
    for (double dx : {0.35, -0.35}) {
      const BatchCounters c = Move(engine, i, dx, 0.0);
      EXPECT_GT(c.candidate_pairs, 0);
      EXPECT_LE(c.candidate_pairs, kMaxCandidates);
      EXPECT_LE(c.narrow_phase_tests, kMaxCandidates);
      EXPECT_LE(c.bvh_queries, 16);
      most = std::max(most, c.candidate_pairs);
      added += c.facts_added;
      removed += c.facts_removed;
    }
  }
  std::printf("culling: at most %d candidate pairs per move among %d boxes\n",
              most, kBoxes);
  // The moves changed facts: the candidates were the right ones.
  EXPECT_GT(added, 0);
  EXPECT_EQ(added, removed);
}

TEST(EngineCulling, AnUnculledSpecTestsEveryPairOfTheMovedBox) {
  // rcc8 holds for every pair: nothing can be culled, and the counter the
  // test above bounds reaches every other box.
  Engine engine(BoxGrid(), {Spec("rcc8", BoxName(kMovers[0]))});
  const BatchCounters c = Move(engine, kMovers[0], 0.35, 0.0);
  EXPECT_EQ(c.candidate_pairs, kBoxes - 1);
  EXPECT_GT(c.candidate_pairs, 100 * kMaxCandidates);
}

}  // namespace
}  // namespace semap::incremental

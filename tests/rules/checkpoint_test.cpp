// SPDX-License-Identifier: Apache-2.0
// Checkpoints (incremental/checkpoint.h): a map resumed from a checkpoint,
// taken at random moments of a random stream on the office scene and passed
// through its JSON text, has the facts the running map has and then gives
// the same change sets batch by batch. The stream moves, adds, removes and
// reparents instances (keeping world poses, so that some are not the
// composition of relative poses) and drives specs with hysteresis, a `~`
// threshold and `bind`, whose state the checkpoint must carry; the test
// checks that each of those was exercised.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "core/common/pose.h"
#include "core/scene/scene.h"
#include "incremental/checkpoint.h"
#include "rules/semantic_map.h"
#include "tests/common/office_moves.h"
#include "tests/common/test_scale.h"

namespace semap::rules {
namespace {

using incremental::ChangeSet;
using incremental::Checkpoint;
using incremental::UpdateBatch;

const std::string kOffice =
    std::string(SEMAP_SOURCE_DIR) + "/examples/office/office.yaml";

// The current facts as seq-0 lines, values as reported by the engine now.
std::string Facts(const SemanticMap& map) {
  return testing::ChangeText(map.InitialGrounding().changes);
}

RelationSpecDesc Near() {
  RelationSpecDesc d;
  d.name = "mug_near_mug";
  d.test = "within_range";
  d.subject.class_name = "Mug";
  d.object.class_name = "Mug";
  d.range = 0.8;
  d.hysteresis_enter = 0.1;
  d.hysteresis_exit = 0.2;
  d.threshold = 0.05;
  return d;
}

RelationSpecDesc Carried() {
  RelationSpecDesc d;
  d.name = "mug_rides_table";
  d.test = "on";
  d.subject.class_name = "Mug";
  d.object.class_name = "Table";
  d.bind = true;
  return d;
}

struct Stream {
  std::mt19937 rng{11};
  testing::OfficeSpots spots;
  int added = 0;
  // Steps that follow a mug placed beside another: 0.12 (past the spec's
  // `~` threshold) and 0.02 (below it: the reported value lags).
  std::deque<UpdateBatch> nudges;

  size_t Pick(size_t n) {
    return std::uniform_int_distribution<size_t>(0, n - 1)(rng);
  }

  explicit Stream(const World& w) : spots(w) {}

  UpdateBatch Next(const World& w) {
    UpdateBatch b;
    if (!nudges.empty()) {
      b = std::move(nudges.front());
      nudges.pop_front();
      return b;
    }
    const size_t kind = Pick(10);
    if (kind < 5) {  // a mug onto a table top, or a small step
      const std::string& m = spots.mugs[Pick(spots.mugs.size())];
      const Vec3 p = spots.tops[Pick(spots.tops.size())] +
                     Vec3(0.07 * static_cast<double>(Pick(5)), 0.0, 0.0);
      b.Pose(m, MakeTransform(p, Eigen::AngleAxisd(0.37 * static_cast<double>(Pick(9)),
                                                   Vec3::UnitZ())
                                     .toRotationMatrix()));
      const std::string& other = spots.mugs[Pick(spots.mugs.size())];
      if (Pick(2) == 0 && other != m) {
        const Vec3 q = p + Vec3(0.3 + 0.04 * static_cast<double>(Pick(10)), 0, 0);
        b.Pose(other, MakeTransform(q, Mat3::Identity()));
        for (double step : {0.12, 0.14}) {
          nudges.emplace_back().Pose(
              other, MakeTransform(q + Vec3(step, 0, 0), Mat3::Identity()));
        }
      }
    } else if (kind < 7) {  // a table moves (carrying what rides on it)
      const size_t t = Pick(spots.tables.size());
      const auto id = w.FindInstance(spots.tables[t]);
      Transform X = w.frame_tree().relative_pose(w.instance(*id).frame());
      X.translation() += Vec3(0.013 * static_cast<double>(Pick(7)) - 0.04,
                              0.011 * static_cast<double>(Pick(5)), 0.0);
      X.rotate(Eigen::AngleAxisd(0.05, Vec3::UnitZ()));
      b.Pose(spots.tables[t], X);
    } else if (kind < 8) {  // reparent a mug, keeping its world pose
      b.Reparent(spots.mugs[Pick(spots.mugs.size())], spots.tables[Pick(spots.tables.size())]);
    } else if (kind < 9) {
      const std::string name = "mug_new_" + std::to_string(added++);
      b.Add(name, "mug", "map",
            MakeTransform(spots.tops[Pick(spots.tops.size())], Mat3::Identity()));
      spots.mugs.push_back(name);
    } else {
      const size_t k = Pick(spots.mugs.size());
      b.Remove(spots.mugs[k]);
      spots.mugs.erase(spots.mugs.begin() + static_cast<long>(k));
    }
    return b;
  }
};

TEST(Checkpoint, AResumedMapHasTheSameFactsAndGivesTheSameChanges) {
  const SceneDescription office = LoadScene(kOffice);
  SemanticMap map(office);
  {
    UpdateBatch specs;
    specs.AddRelation(Near()).AddRelation(Carried());
    ASSERT_TRUE(map.Apply(specs));
  }
  Stream stream(map.engine().world());
  std::mt19937 when(3);
  int resumes = 0, exact_poses = 0, stale_reported = 0, compared = 0;
  int plus = 0, minus = 0, tilde = 0;
  const int rounds = std::max(4, testing::Scaled(12));
  for (int round = 0; round < rounds; ++round) {
    const int run = std::uniform_int_distribution<int>(3, 25)(when);
    for (int i = 0; i < run; ++i) {
      auto r = map.Apply(stream.Next(map.engine().world()));
      ASSERT_TRUE(r) << r.errors().front().ToString();
    }
    const Checkpoint taken = incremental::TakeCheckpoint(office, map.engine());
    exact_poses += static_cast<int>(taken.world_poses.size());
    for (const ChangeLine& f : taken.resume.facts) {
      const auto facts = map.engine().Facts(f.rel);
      for (const PairFact& p : facts.value()) {
        const World& w = map.engine().world();
        if (w.instance(p.subject.instance).name() == f.subject &&
            w.instance(p.object.instance).name() == f.object &&
            p.value != f.value) {
          ++stale_reported;
        }
      }
    }
    const std::string json = incremental::CheckpointToJson(taken);
    SemanticMap resumed(incremental::CheckpointFromJson(json, office, "test"));
    ++resumes;
    SCOPED_TRACE("resume " + std::to_string(resumes) + " at seq " +
                 std::to_string(map.engine().seq()));
    ASSERT_EQ(resumed.engine().seq(), map.engine().seq());
    ASSERT_EQ(Facts(resumed), Facts(map));
    // Both go on with the same batches.
    Stream copy = stream;
    for (int i = 0; i < 15; ++i) {
      const UpdateBatch b = copy.Next(map.engine().world());
      auto want = map.Apply(b);
      auto got = resumed.Apply(b);
      ASSERT_TRUE(want) << want.errors().front().ToString();
      ASSERT_TRUE(got) << got.errors().front().ToString();
      ASSERT_EQ(got->seq, want->seq);
      {
        const World& a = map.engine().world();
        const World& c = resumed.engine().world();
        for (InstanceId id : a.instances()) {
          const auto other = c.FindInstance(a.instance(id).name());
          ASSERT_TRUE(other);
          const FrameTree& ta = a.frame_tree();
          const FrameTree& tc = c.frame_tree();
          ASSERT_EQ(ta.name(ta.parent(a.instance(id).frame())),
                    tc.name(tc.parent(c.instance(*other).frame())))
              << a.instance(id).name() << " batch " << i;
          ASSERT_TRUE(a.world_pose(id).matrix() == c.world_pose(*other).matrix())
              << a.instance(id).name() << " batch " << i << "\n"
              << a.world_pose(id).matrix() << "\n" << c.world_pose(*other).matrix();
        }
      }
      ASSERT_EQ(testing::ChangeText(got->changes), testing::ChangeText(want->changes)) << "batch " << i;
      for (const ChangeLine& l : want->changes) {
        plus += l.op == '+';
        minus += l.op == '-';
        tilde += l.op == '~';
      }
      ++compared;
    }
    stream = copy;
  }
  EXPECT_EQ(resumes, rounds);
  EXPECT_GT(exact_poses, 0) << "no reparent kept an exact world pose";
  EXPECT_GT(stale_reported, 0) << "no fact's reported value lagged its value";
  EXPECT_GT(plus, 10);
  EXPECT_GT(minus, 10);
  EXPECT_GT(tilde, 0);
  EXPECT_EQ(compared, rounds * 15);
}

TEST(Checkpoint, ABadDocumentIsRefused) {
  const SceneDescription office = LoadScene(kOffice);
  EXPECT_THROW(incremental::CheckpointFromJson("{\"checkpoint\": 2}", office, "x"),
               Error);
  EXPECT_THROW(incremental::CheckpointFromJson("not json", office, "x"), Error);
  SemanticMap map(office);
  std::string json = incremental::CheckpointToJson(
      incremental::TakeCheckpoint(office, map.engine()));
  const size_t at = json.find("\"pose\":[");
  ASSERT_NE(at, std::string::npos);
  json.replace(at, 8, "\"pose\":[\"x\",");
  EXPECT_THROW(incremental::CheckpointFromJson(json, office, "x"), Error);
}

}  // namespace
}  // namespace semap::rules

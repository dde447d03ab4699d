// SPDX-License-Identifier: Apache-2.0
// Engine behaviour on a small hand-made scene: the initial grounding, change
// sets and seq, rejected batches, bind, joint updates that refresh only the
// links below the joint, thresholds, hysteresis, specs added and removed at
// run time, netting of remove + re-add, determinism. The office latency run
// prints numbers only (SEMAP_OFFICE_LATENCY=1); timings are never asserted.
#include "core/scene/scene_world.h"
#include "incremental/engine.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/scene/scene.h"
#include "incremental/fact_store.h"
#include "tests/common/builders.h"
#include "tests/common/dump.h"
#include "tests/common/expect_error.h"

namespace semap::incremental {
namespace {

using test::DumpWorld;
using ::testing::HasSubstr;

const std::string kScene = test::kTableMugCabinetYaml + std::string(R"(
instances:
  - name: table1
    model: table
    pose: {xyz: [0, 0, 0]}
  - name: table2
    model: table
    pose: {xyz: [3, 0, 0]}
  - name: mug1
    model: mug
    pose: {xyz: [0.1, 0.1, 0.75]}
  - name: mug2
    model: mug
    pose: {xyz: [3.2, 0, 0.75]}
  - name: cab1
    model: cabinet
    pose: {xyz: [0, 2, 0]}
relations:
  - name: mug_on_table
    test: "on"
    subject: {class: Mug}
    object: {class: Table}
  - name: mug_near_table
    test: within_range
    subject: {class: Mug, geometry: position3d}
    object: {class: Table}
    range: 0.5
    threshold: 0.05
    hysteresis: 0.1
  - name: mug_near_cabinet_parts
    test: within_range
    subject: {class: Mug}
    object: {class: Cabinet}
    range: 0.3
    per_link: true
)");

SceneDescription Scene(const std::string& extra_relations = "") {
  return LoadSceneString(kScene + extra_relations, ".", "engine_test.yaml");
}

Engine FromScene(const SceneDescription& scene) {
  return Engine(BuildWorld(scene), scene.relations);
}

std::vector<std::string> Lines(const ChangeSet& cs) {
  std::vector<std::string> out;
  for (const ChangeLine& l : cs.changes) out.push_back(FormatChangeLine(l));
  return out;
}

void ExpectMatchesOracle(const Engine& engine) {
  for (const std::string& name : engine.spec_names()) {
    const auto got = engine.Facts(name);
    ASSERT_TRUE(got.has_value()) << got.errors().front().ToString();
    const auto want = GroundBruteForce(engine.world(), *engine.FindSpec(name));
    ASSERT_EQ(got->size(), want.size()) << name;
    for (size_t i = 0; i < got->size(); ++i) {
      EXPECT_EQ((*got)[i].subject, want[i].subject) << name;
      EXPECT_EQ((*got)[i].object, want[i].object) << name;
    }
  }
}

// Every fact of every spec, by name with value and label (DumpFacts).
std::string AllFacts(const Engine& engine) {
  std::string out;
  for (const std::string& name : engine.spec_names()) {
    out += name + ":\n" +
           test::DumpFacts(engine.world(), engine.Facts(name).value());
  }
  return out;
}

Transform At(double x, double y, double z) {
  return MakeTransform(Vec3(x, y, z), Mat3::Identity());
}

TEST(Engine, InitialGroundingMatchesBruteForce) {
  Engine engine = FromScene(Scene());
  ExpectMatchesOracle(engine);
  const ChangeSet cs = engine.InitialGrounding();
  EXPECT_EQ(cs.seq, 0u);
  EXPECT_THAT(Lines(cs),
              ::testing::Contains(HasSubstr(
                  R"("op":"+","rel":"mug_on_table","subject":"mug1","object":"table1")")));
  for (const ChangeLine& l : cs.changes) EXPECT_EQ(l.op, '+');
  EXPECT_TRUE(std::is_sorted(cs.changes.begin(), cs.changes.end(),
                             ChangeLineLess));
  EXPECT_EQ(engine.seq(), 0u);
}

TEST(Engine, MovingTheMugOffTheTableEmitsMinus) {
  Engine engine = FromScene(Scene());
  auto cs = engine.Apply(UpdateBatch().Pose("mug1", At(1.5, 1.5, 0)));
  ASSERT_TRUE(cs.has_value()) << cs.errors().front().ToString();
  EXPECT_EQ(cs->seq, 1u);
  EXPECT_THAT(Lines(*cs), ::testing::Contains(HasSubstr(
                              R"("seq":1,"op":"-","rel":"mug_on_table",)"
                              R"("subject":"mug1","object":"table1")")));
  ExpectMatchesOracle(engine);
  // An empty batch still advances seq.
  auto empty = engine.Apply(UpdateBatch());
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->seq, 2u);
  EXPECT_TRUE(empty->changes.empty());
}

TEST(Engine, PoseBeyondTheCoordinateLimitIsRejectedAndChangesNothing) {
  Engine engine = FromScene(Scene());
  const std::string world_before = DumpWorld(engine.world());
  const std::string facts_before = AllFacts(engine);
  UpdateBatch batch;
  batch.Pose("mug2", At(0.1, 0.0, 1.0));  // valid, and undone with the rest
  batch.Pose("mug1", At(1e200, 0.0, 0.0));
  const auto r = engine.Apply(batch);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.errors().front().code, ErrorCode::kTooLarge);
  EXPECT_THAT(r.errors().front().message, HasSubstr("coordinate limit"));
  EXPECT_EQ(DumpWorld(engine.world()), world_before);
  EXPECT_EQ(AllFacts(engine), facts_before);
  EXPECT_EQ(engine.seq(), 0u);
}

TEST(Engine, RejectedBatchLeavesWorldFactsAndSeqUnchanged) {
  Engine engine = FromScene(Scene());
  // mug2 off its table first, so that mug_near_table holds a fact with a
  // non-zero value.
  ASSERT_TRUE(engine.Apply(UpdateBatch().Pose("mug2", At(3.2, 0, 1.0))));
  const std::string world_before = DumpWorld(engine.world());
  const std::string facts_before = AllFacts(engine);
  ASSERT_THAT(facts_before, HasSubstr("mug2 -> table2 = 0.25"));
  const Transform X_before =
      engine.world().world_pose(*engine.world().FindInstance("mug1"));
  UpdateBatch batch;
  batch.Pose("mug1", At(5, 5, 0));
  PoseValue bad;
  bad.quat = std::array<double, 4>{0.42, 0, 0, 0};
  batch.Pose("mug2", bad);
  batch.Joints("cab1", {{"slide", 0.9}});
  batch.Reparent("table1", "mug1");  // fine alone: mug1 is not below table1
  batch.Reparent("mug1", "table1");  // ... but now a cycle
  auto result = engine.Apply(batch);
  ASSERT_FALSE(result.has_value());
  std::string all;
  for (const auto& e : result.errors()) all += e.ToString() + "\n";
  EXPECT_THAT(all, HasSubstr("update 2, frame \"mug2\": quaternion norm 0.42 "
                             "cannot be normalised"));
  EXPECT_THAT(all, HasSubstr("update 3, instance \"cab1\", joint \"slide\": "
                             "position 0.9 is outside the limits [0, 0.4]"));
  EXPECT_THAT(all, HasSubstr("update 5, frame \"mug1\", parent: new parent "
                             "\"table1\" is below \"mug1\""));
  EXPECT_EQ(result.errors()[0].code, ErrorCode::kBadQuaternion);
  EXPECT_EQ(engine.seq(), 1u);
  EXPECT_TRUE(engine.world()
                  .world_pose(*engine.world().FindInstance("mug1"))
                  .isApprox(X_before, 0));
  EXPECT_EQ(engine.world().frame_tree().name(engine.world().frame_tree().parent(
                engine.world().instance(*engine.world().FindInstance("table1"))
                    .frame())),
            "map");
  // Every fact of every spec: subject, object, value and label.
  EXPECT_EQ(AllFacts(engine), facts_before);
  EXPECT_EQ(DumpWorld(engine.world()), world_before);
}

TEST(Engine, ValidationFollowsEarlierUpdatesOfTheBatch) {
  Engine engine = FromScene(Scene());
  UpdateBatch batch;
  batch.Add("mug9", "mug", "table2", At(0, 0, 0.75));
  batch.Pose("mug9", At(0.1, 0, 0.75));
  batch.Remove("table2");  // mug9 moves to the map, keeping its pose
  batch.Reparent("mug9", "cab1/drawer", KeepPose::kRelative);
  batch.Remove("mug2");
  batch.Pose("mug2", At(0, 0, 0));  // gone by now
  auto r = engine.Apply(batch);
  ASSERT_FALSE(r.has_value());
  ASSERT_EQ(r.errors().size(), 1u) << r.errors()[0].ToString();
  EXPECT_EQ(r.errors()[0].code, ErrorCode::kUnknownFrame);
  EXPECT_THAT(r.errors()[0].location, HasSubstr("update 6"));
  batch.updates.pop_back();
  auto ok = engine.Apply(batch);
  ASSERT_TRUE(ok.has_value()) << ok.errors()[0].ToString();
  ExpectMatchesOracle(engine);
  EXPECT_FALSE(engine.world().FindInstance("table2").has_value());
}

TEST(Engine, BindCarriesTheMugWithTheTable) {
  Engine engine = FromScene(Scene(R"(
  - name: mug_bound
    test: "on"
    subject: {class: Mug}
    object: {class: Table}
    bind: true
)"));
  const World& w = engine.world();
  auto parent_of = [&](const std::string& n) {
    return w.frame_tree().name(
        w.frame_tree().parent(w.instance(*w.FindInstance(n)).frame()));
  };
  EXPECT_EQ(parent_of("mug1"), "table1");
  EXPECT_EQ(parent_of("mug2"), "table2");
  auto cs = engine.Apply(UpdateBatch().Pose("table1", At(0, -2, 0)));
  ASSERT_TRUE(cs.has_value());
  EXPECT_NEAR(w.world_pose(*w.FindInstance("mug1")).translation().y(), -1.9,
              1e-12);
  ExpectMatchesOracle(engine);
  // Lifting the mug off: back under the map, where it is.
  cs = engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 0.5)));
  ASSERT_TRUE(cs.has_value());
  EXPECT_EQ(parent_of("mug1"), "map");
  EXPECT_EQ(cs->counters.rebinds, 1);
  ExpectMatchesOracle(engine);
}

// ---- A throwing kernel rolls the batch back ----------------------------

// Everything observable about an engine, by name (ids of instances a
// rolled-back batch had removed are new ones; frame versions move on):
// seq, every frame's parent, X_PF and X_WF to the bit, every instance's
// model, link frames and joint positions, the spec names in order and every
// fact with its value and label.
std::string State(const Engine& engine) {
  const World& w = engine.world();
  const FrameTree& tree = w.frame_tree();
  std::map<std::string, std::string> frames;
  for (FrameId f : tree.frames()) {
    std::ostringstream os;
    os << std::hexfloat;
    const FrameId p = tree.parent(f);
    os << " parent " << (p.is_valid() ? tree.name(p) : "-") << " X_PF";
    for (int i = 0; i < 16; ++i) os << " " << tree.relative_pose(f).matrix()(i);
    os << " X_WF";
    for (int i = 0; i < 16; ++i) os << " " << tree.world_pose(f).matrix()(i);
    frames[tree.name(f)] = os.str();
  }
  std::map<std::string, std::string> instances;
  for (InstanceId id : w.instances()) {
    const Instance& inst = w.instance(id);
    std::ostringstream os;
    os << std::hexfloat << " model " << w.model(inst.model()).name
       << " links";
    for (FrameId f : inst.link_frames()) os << " " << tree.name(f);
    os << " q";
    for (double q : inst.joint_positions()) os << " " << q;
    instances[inst.name()] = os.str();
  }
  std::string out = "seq " + std::to_string(engine.seq()) + "\n";
  for (const auto& [n, f] : frames) out += "frame " + n + f + "\n";
  for (const auto& [n, i] : instances) out += "instance " + n + i + "\n";
  for (const std::string& s : engine.spec_names()) out += "spec " + s + "\n";
  return out + AllFacts(engine);
}

// The facts equal the brute-force grounding given the facts before the
// batch (hysteresis).
void ExpectMatchesOracleAfter(
    const Engine& engine,
    const std::map<std::string, std::vector<PairFact>>& before) {
  for (const std::string& name : engine.spec_names()) {
    const auto got = engine.Facts(name).value();
    const auto it = before.find(name);
    const auto want = GroundBruteForce(
        engine.world(), *engine.FindSpec(name),
        it == before.end() ? std::vector<PairFact>{} : it->second);
    ASSERT_EQ(test::DumpFacts(engine.world(), got),
              test::DumpFacts(engine.world(), want))
        << name;
  }
}

std::vector<std::string> AllLines(const ChangeSet& cs) {
  std::vector<std::string> out = Lines(cs);
  for (const ChangeLine& l : cs.values) out.push_back("value " + FormatChangeLine(l));
  return out;
}

// Random batches on the engine test scene: poses, joints, adds, removes
// (also of tables that carry bound mugs), reparents and a spec added and
// removed, mostly valid.
class RandomBatches {
 public:
  explicit RandomBatches(uint32_t seed) : rng_(seed) {}

  UpdateBatch Next(const Engine& engine) {
    const World& w = engine.world();
    std::vector<std::string> mugs, tables;
    for (InstanceId id : w.instances()) {
      const Instance& inst = w.instance(id);
      const std::string& model = w.model(inst.model()).name;
      if (model == "mug") mugs.push_back(inst.name());
      if (model == "table") tables.push_back(inst.name());
    }
    std::sort(mugs.begin(), mugs.end());
    std::sort(tables.begin(), tables.end());
    std::set<std::string> gone;
    auto pick = [&](const std::vector<std::string>& v) -> std::string {
      std::vector<std::string> live;
      for (const std::string& n : v) {
        if (!gone.count(n)) live.push_back(n);
      }
      if (live.empty()) return "";
      return live[Int(0, static_cast<int>(live.size()) - 1)];
    };
    auto yaw = [&](double x, double y, double z) {
      const double a = U(-3, 3);
      return MakeTransformRpy(Vec3(x, y, z), {0, 0, a});
    };
    UpdateBatch b;
    for (int k = Int(1, 4); k > 0; --k) {
      const double r = U(0, 1);
      if (r < 0.4) {
        const std::string m = pick(mugs);
        if (m.empty()) continue;
        const double z = U(0, 1) < 0.5 ? 0.75 : U(0, 1.2);
        b.Pose(m, yaw(U(-0.5, 3.5), U(-0.5, 0.5), z));
      } else if (r < 0.5) {
        const std::string t = pick(tables);
        if (!t.empty()) b.Pose(t, yaw(U(-0.5, 3.5), U(-0.3, 0.3), 0));
      } else if (r < 0.6) {
        b.Joints("cab1", {{"slide", U(0, 0.4)}});
      } else if (r < 0.72) {
        const std::string t = pick(tables);
        const std::string name = "mug_x" + std::to_string(next_++);
        b.Add(name, "mug", U(0, 1) < 0.5 || t.empty() ? "map" : t,
              yaw(U(-0.3, 3.3), U(-0.3, 0.3), U(0, 1) < 0.5 ? 0.75 : 0.9));
        mugs.push_back(name);
      } else if (r < 0.8) {
        const std::string m = pick(mugs);
        if (m.empty()) continue;
        b.Remove(m);
        gone.insert(m);
      } else if (r < 0.84) {
        const std::string t = pick(tables);
        if (t.empty()) continue;
        b.Remove(t);
        gone.insert(t);
      } else if (r < 0.88) {
        const std::string name = "table_x" + std::to_string(next_++);
        b.Add(name, "table", "map", yaw(U(-0.5, 3.5), U(-0.3, 0.3), 0));
        tables.push_back(name);
      } else if (r < 0.95) {
        const std::string m = pick(mugs);
        const std::string t = pick(tables);
        if (m.empty()) continue;
        const double q = U(0, 1);
        b.Reparent(m, q < 0.3 || t.empty() ? "map" : q < 0.5 ? "cab1/drawer" : t,
                   U(0, 1) < 0.5 ? KeepPose::kWorld : KeepPose::kRelative);
      } else {
        const auto names = engine.spec_names();
        if (std::find(names.begin(), names.end(), "mug_near_mug") !=
            names.end()) {
          b.RemoveRelation("mug_near_mug");
        } else {
          RelationSpecDesc d;
          d.name = "mug_near_mug";
          d.test = "within_range";
          d.subject.class_name = "Mug";
          d.object.class_name = "Mug";
          d.range = 0.4;
          d.threshold = 0.02;
          d.hysteresis_exit = 0.05;
          b.AddRelation(d);
        }
      }
    }
    return b;
  }

  int Int(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
  double U(double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng_);
  }

 private:
  std::mt19937 rng_;
  int next_ = 0;
};

const char* kBoundMugs = R"(
  - name: mug_bound
    test: "on"
    subject: {class: Mug}
    object: {class: Table}
    bind: true
)";

// Whether the batch adds, removes or reparents (more than poses and joints).
bool IsStructural(const UpdateBatch& batch) {
  for (const Update& u : batch.updates) {
    if (!std::holds_alternative<PoseUpdate>(u.op) &&
        !std::holds_alternative<JointsUpdate>(u.op)) {
      return true;
    }
  }
  return false;
}

TEST(EngineRollback, ThrowingKernelChangesNothingAndLaterBatchesAreAsWithoutIt) {
  const SceneDescription scene = Scene(kBoundMugs);
  int failed = 0, applied = 0, rejected = 0, structural_failed = 0;
  for (uint32_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    // `engine` sees every batch, some with a kernel that throws on its
    // N-th pair; `reference` only the batches that went through.
    Engine engine = FromScene(scene);
    Engine reference = FromScene(scene);
    int countdown = 0;  // throw on the countdown-th evaluation; 0: never
    engine.SetEvaluationHookForTesting(
        [&](const RelationSpec&, const Party&, const Party&) {
          if (countdown > 0 && --countdown == 0) {
            throw std::runtime_error("injected kernel failure");
          }
        });
    RandomBatches gen(seed);
    for (int i = 0; i < 150; ++i) {
      SCOPED_TRACE("batch " + std::to_string(i + 1));
      const UpdateBatch batch = gen.Next(engine);
      const bool arm = gen.U(0, 1) < 0.35;
      countdown = arm ? gen.Int(1, 8) : 0;
      const std::string before = State(engine);
      std::map<std::string, std::vector<PairFact>> facts_before;
      for (const std::string& n : engine.spec_names()) {
        facts_before[n] = engine.Facts(n).value();
      }
      Expected<ChangeSet> got = engine.Apply(batch);
      const bool threw = arm && countdown == 0;
      countdown = 0;
      if (threw) {
        ASSERT_FALSE(got.has_value());
        ASSERT_EQ(got.errors().size(), 1u);
        EXPECT_TRUE(test::ErrorMatches(
            got.errors().front(), ErrorCode::kUnsupported, "update",
            "re-grounding failed, the batch was not applied .*relation \"[a-z_]+\" "
            ".*subject \".+\" .*object \".+\".*injected kernel failure"));
        ASSERT_EQ(State(engine), before);
        ++failed;
        if (IsStructural(batch)) ++structural_failed;
        continue;
      }
      Expected<ChangeSet> want = reference.Apply(batch);
      ASSERT_EQ(got.has_value(), want.has_value());
      if (!got) {
        ++rejected;
        EXPECT_EQ(got.errors().front().ToString(),
                  want.errors().front().ToString());
        ASSERT_EQ(State(engine), before);
        continue;
      }
      ++applied;
      EXPECT_EQ(got->seq, want->seq);
      EXPECT_EQ(AllLines(*got), AllLines(*want));
      ASSERT_EQ(State(engine), State(reference));
      ExpectMatchesOracleAfter(engine, facts_before);
    }
  }
  // The run is not vacuous: kernel failures (also in batches that add,
  // remove or reparent), applied batches, and some rejected ones.
  EXPECT_GT(failed, 40);
  EXPECT_GT(structural_failed, 10);
  EXPECT_GT(applied, 200);
  std::printf("rollback: %d batches failed in a kernel (%d structural), %d "
              "applied, %d rejected\n",
              failed, structural_failed, applied, rejected);
}

TEST(EnginePrepare, AbortChangesNothingAndCommitEqualsApply) {
  // `engine` prepares every batch and aborts about a third of them (a store
  // that could not write); `reference` applies only the committed ones.
  const SceneDescription scene = Scene(kBoundMugs);
  int aborted = 0, committed = 0, structural_aborted = 0;
  for (uint32_t seed : {5u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Engine engine = FromScene(scene);
    Engine reference = FromScene(scene);
    RandomBatches gen(seed);
    for (int i = 0; i < 150; ++i) {
      SCOPED_TRACE("batch " + std::to_string(i + 1));
      const UpdateBatch batch = gen.Next(engine);
      const std::string before = State(engine);
      const uint64_t seq_before = engine.seq();
      Expected<ChangeSet> got = engine.Prepare(batch);
      if (!got) {
        EXPECT_FALSE(engine.prepared());
        ASSERT_EQ(State(engine), before);
        ASSERT_FALSE(reference.Apply(batch).has_value());
        continue;
      }
      ASSERT_TRUE(engine.prepared());
      EXPECT_EQ(got->seq, seq_before + 1);
      EXPECT_EQ(engine.seq(), seq_before);  // not yet counted
      if (gen.U(0, 1) < 0.35) {
        engine.Abort();
        EXPECT_FALSE(engine.prepared());
        ASSERT_EQ(State(engine), before);
        EXPECT_EQ(engine.seq(), seq_before);
        ++aborted;
        if (IsStructural(batch)) ++structural_aborted;
        continue;
      }
      engine.Commit();
      ++committed;
      EXPECT_EQ(engine.seq(), got->seq);
      Expected<ChangeSet> want = reference.Apply(batch);
      ASSERT_TRUE(want.has_value());
      EXPECT_EQ(got->seq, want->seq);
      EXPECT_EQ(AllLines(*got), AllLines(*want));
      ASSERT_EQ(State(engine), State(reference));
    }
  }
  // Not vacuous: batches of every sort were aborted and committed.
  EXPECT_GT(aborted, 30);
  EXPECT_GT(structural_aborted, 5);
  EXPECT_GT(committed, 60);
}

TEST(EngineRollback, FailedBatchKeepsNoPendingChangesAndTheNextOneReportsAll) {
  Engine engine = FromScene(Scene(kBoundMugs));
  bool fail = false;
  engine.SetEvaluationHookForTesting(
      [&](const RelationSpec& spec, const Party&, const Party&) {
        if (fail && spec.name == "mug_near_cabinet_parts") {
          throw Error(ErrorCode::kBadMesh, "kernel", "degenerate hull");
        }
      });
  // Moving mug1 from table1 onto cab1 changes mug_on_table and
  // mug_near_table before the per-link spec throws.
  const UpdateBatch lift = UpdateBatch().Pose("mug1", At(0.1, 1.8, 0.7));
  const std::string before = State(engine);
  fail = true;
  auto r = engine.Apply(lift);
  ASSERT_FALSE(r.has_value());
  EXPECT_TRUE(test::ErrorMatches(r.errors().front(), ErrorCode::kUnsupported,
                                 "update 1",
                                 "relation \"mug_near_cabinet_parts\" "
                                 "\\(within_range\\), subject \"mug1\".*"
                                 "degenerate hull"));
  EXPECT_EQ(State(engine), before);
  EXPECT_EQ(engine.seq(), 0u);
  // The same batch once the kernel works: seq 1, every change once, and the
  // facts are the from-scratch grounding.
  fail = false;
  r = engine.Apply(lift);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->seq, 1u);
  Engine fresh = FromScene(Scene(kBoundMugs));
  auto want = fresh.Apply(lift);
  ASSERT_TRUE(want.has_value());
  EXPECT_EQ(Lines(*r), Lines(*want));
  EXPECT_THAT(Lines(*r), ::testing::Contains(HasSubstr(
                             R"("op":"-","rel":"mug_on_table","subject":"mug1")")));
  EXPECT_EQ(State(engine), State(fresh));
  ExpectMatchesOracle(engine);
}

TEST(Engine, JointUpdateRefreshesOnlyTheLinksBelowTheJoint) {
  Engine engine = FromScene(Scene());
  // mug2 close to the carcass only.
  auto cs = engine.Apply(UpdateBatch().Pose("mug2", At(0.7, 2.0, 0.0)));
  ASSERT_TRUE(cs.has_value());
  cs = engine.Apply(UpdateBatch().Joints("cab1", {{"slide", 0.35}}));
  ASSERT_TRUE(cs.has_value());
  // Parties of cab1: carcass, drawer, knob (per link). The drawer and knob
  // moved; the carcass did not.
  EXPECT_EQ(cs->counters.parties_refreshed, 2);
  EXPECT_THAT(Lines(*cs), ::testing::Contains(HasSubstr(
                              R"("rel":"mug_near_cabinet_parts",)"
                              R"("subject":"mug2","object":"cab1/drawer")")));
  ExpectMatchesOracle(engine);
}

TEST(Engine, ThresholdEmitsValueChangesOnlyPastIt) {
  Engine engine = FromScene(Scene());
  auto near_lines = [](const ChangeSet& cs) {
    int n = 0;
    for (const ChangeLine& l : cs.changes) {
      n += l.rel == "mug_near_table" && l.subject == "mug1" &&
           l.object == "table1" && l.op == '~';
    }
    return n;
  };
  // mug1 is 0 from table1 (on top). Raise it in steps of 0.03 (< 0.05).
  auto a = engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 0.78)));
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(near_lines(*a), 0);
  auto b = engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 0.81)));
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(near_lines(*b), 1);  // 0.06 since last reported
  ExpectMatchesOracle(engine);
}

TEST(Engine, HysteresisHoldsUntilTheExitMargin) {
  Engine engine = FromScene(Scene());
  auto holds = [&] {
    const std::vector<PairFact> facts = engine.Facts("mug_near_table").value();
    for (const PairFact& f : facts) {
      if (engine.world().instance(f.subject.instance).name() == "mug1" &&
          engine.world().instance(f.object.instance).name() == "table1") {
        return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(holds());
  // 0.55 above the table: past the range (0.5), inside the exit (0.6).
  ASSERT_TRUE(engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 1.3))));
  EXPECT_TRUE(holds());
  ASSERT_TRUE(engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 1.4))));
  EXPECT_FALSE(holds());
  // Back to 0.45: inside the range but not the enter margin (0.4).
  ASSERT_TRUE(engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 1.2))));
  EXPECT_FALSE(holds());
  ASSERT_TRUE(engine.Apply(UpdateBatch().Pose("mug1", At(0.1, 0.1, 1.1))));
  EXPECT_TRUE(holds());
}

TEST(Engine, SpecsAreAddedAndRemovedAtRunTime) {
  Engine engine = FromScene(Scene());
  auto batches = ParseUpdateStream(
      R"({"add_relation": {"name": "tables_apart", "test": "min_distance", "subject": {"class": "Table"}, "object": {"class": "Table"}}}
{"remove_relation": "tables_apart"}
{"remove_relation": "nope"}
)");
  ASSERT_TRUE(batches.has_value());
  auto a = engine.Apply((*batches)[0]);
  ASSERT_TRUE(a.has_value()) << a.errors()[0].ToString();
  EXPECT_THAT(Lines(*a), ::testing::ElementsAre(
                             HasSubstr(R"("op":"+","rel":"tables_apart",)"
                                       R"("subject":"table1","object":"table2",)"
                                       R"("value":2.0)"),
                             HasSubstr(R"("subject":"table2")")));
  ExpectMatchesOracle(engine);
  auto b = engine.Apply((*batches)[1]);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->changes.size(), 2u);
  EXPECT_EQ(b->changes[0].op, '-');
  EXPECT_EQ(engine.FindSpec("tables_apart"), nullptr);
  auto c = engine.Apply((*batches)[2]);
  ASSERT_FALSE(c.has_value());
  test::ExpectError(c, ErrorCode::kUnknownRelation,
                    "update line 3, relation \"nope\"",
                    "^no relation named \"nope\"$");
}

TEST(Engine, FactsOfAnUnknownRelationIsAnError) {
  Engine engine = FromScene(Scene());
  const auto known = engine.Facts("mug_on_table");
  ASSERT_TRUE(known.has_value());
  EXPECT_FALSE(known->empty());
  test::ExpectError(engine.Facts("mug_under_table"),
                    ErrorCode::kUnknownRelation, "Engine::Facts",
                    test::Literal("no relation named \"mug_under_table\" "
                                  "(relations: \"mug_on_table\", "
                                  "\"mug_near_table\", "
                                  "\"mug_near_cabinet_parts\")") +
                        "$");
  // A removed spec is unknown too.
  ASSERT_TRUE(engine.Apply(UpdateBatch().RemoveRelation("mug_on_table")));
  test::ExpectError(engine.Facts("mug_on_table"), ErrorCode::kUnknownRelation,
                    "Engine::Facts", "no relation named \"mug_on_table\"");
}

TEST(Engine, RemoveAndReAddUnderOneNameNetsOut) {
  Engine engine = FromScene(Scene());
  UpdateBatch batch;
  batch.Remove("mug1");
  batch.Add("mug1", "mug", "map", At(0.1, 0.1, 0.75));
  auto cs = engine.Apply(batch);
  ASSERT_TRUE(cs.has_value());
  EXPECT_TRUE(cs->changes.empty()) << Lines(*cs)[0];
  batch = UpdateBatch();
  batch.Remove("mug1");
  batch.Add("mug1", "mug", "map", At(0.1, 0.1, 0.85));
  cs = engine.Apply(batch);
  ASSERT_TRUE(cs.has_value());
  EXPECT_THAT(Lines(*cs), ::testing::ElementsAre(
                              HasSubstr(R"("op":"-","rel":"mug_on_table")"),
                              HasSubstr(R"("op":"~","rel":"mug_near_table")")));
  ExpectMatchesOracle(engine);
}

TEST(Engine, SameInputsGiveIdenticalChangeSets) {
  const std::string stream =
      R"({"pose": {"frame": "mug1", "xyz": [0.4, 0.3, 0.75], "rpy": [0, 0, 1]}, "commit": true}
{"pose": {"frame": "table1", "xyz": [2.6, 0, 0]}, "commit": false}
{"add": {"name": "mug3", "model": "mug", "parent": "table2", "pose": {"xyz": [0, 0, 0.75]}}}
{"joints": {"instance": "cab1", "positions": {"slide": 0.2}}, "commit": true}
{"reparent": {"frame": "mug2", "parent": "table1", "keep": "relative"}, "commit": true}
)";
  auto batches = ParseUpdateStream(stream);
  ASSERT_TRUE(batches.has_value()) << batches.errors()[0].ToString();
  ASSERT_EQ(batches->size(), 3u);
  std::vector<std::string> runs[2];
  for (auto& out : runs) {
    Engine engine = FromScene(Scene());
    for (const std::string& l : Lines(engine.InitialGrounding())) {
      out.push_back(l);
    }
    for (const UpdateBatch& b : *batches) {
      auto cs = engine.Apply(b);
      ASSERT_TRUE(cs.has_value()) << cs.errors()[0].ToString();
      for (const std::string& l : Lines(*cs)) out.push_back(l);
    }
    ExpectMatchesOracle(engine);
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_GT(runs[0].size(), 5u);
}

TEST(Engine, ConstructorRejectsSpecsItCannotEvaluate) {
  const std::string specs = R"(
  - name: rcc_on_bodies
    test: rcc8
    subject: {class: Mug, geometry: body}
    object: {class: Table, geometry: body}
)";
  test::ExpectError([&] { Engine engine = FromScene(Scene(specs)); }, ErrorCode::kBadValue,
                    "rcc_on_bodies", "");
}

// One object moves among the office scene's 300 objects with its 17 specs.
// Prints the latency; never asserts on it.
TEST(EngineLatency, OfficeOneObjectMoves) {
  if (std::getenv("SEMAP_OFFICE_LATENCY") == nullptr) {
    GTEST_SKIP() << "set SEMAP_OFFICE_LATENCY=1 to measure";
  }
  const SceneDescription scene =
      LoadScene(std::string(SEMAP_SOURCE_DIR) + "/examples/office/office.yaml");
  Engine engine = FromScene(scene);
  // Pick a mug (or any object) to move back and forth.
  std::string mover;
  for (const InstanceDesc& d : scene.instances) {
    if (d.name.find("mug") != std::string::npos) {
      mover = d.name;
      break;
    }
  }
  if (mover.empty()) mover = scene.instances.back().name;
  const World& w = engine.world();
  const Transform X0 =
      w.frame_tree().relative_pose(w.instance(*w.FindInstance(mover)).frame());
  std::vector<double> us;
  BatchCounters total;
  const int n = std::max(20000, std::atoi(std::getenv("SEMAP_OFFICE_LATENCY")));
  for (int i = 0; i < n; ++i) {
    Transform X = X0;
    X.translation().x() += 0.002 * ((i % 20) - 10);
    UpdateBatch b;
    b.Pose(mover, X);
    const auto t0 = std::chrono::steady_clock::now();
    auto cs = engine.Apply(b);
    const auto t1 = std::chrono::steady_clock::now();
    ASSERT_TRUE(cs.has_value());
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    total.bvh_queries += cs->counters.bvh_queries;
    total.narrow_phase_tests += cs->counters.narrow_phase_tests;
    total.parties_refreshed += cs->counters.parties_refreshed;
  }
  std::sort(us.begin(), us.end());
  std::printf("office: %zu instances, %zu specs, moving %s: median %.2f us, "
              "p99 %.2f us; per batch %.1f parties, %.1f BVH queries, "
              "%.1f narrow-phase tests\n",
              w.num_instances(), engine.spec_names().size(), mover.c_str(),
              us[n / 2], us[n * 99 / 100],
              static_cast<double>(total.parties_refreshed) / n,
              static_cast<double>(total.bvh_queries) / n,
              static_cast<double>(total.narrow_phase_tests) / n);
  ExpectMatchesOracle(engine);
}

}  // namespace
}  // namespace semap::incremental

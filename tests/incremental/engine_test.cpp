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

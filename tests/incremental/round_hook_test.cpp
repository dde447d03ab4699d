// SPDX-License-Identifier: Apache-2.0
// Engine rounds (RoundHook) on their own, with hand-written hooks in place
// of the rules: what each round sees, membership changes adding and removing
// a spec's parties within one batch under one seq, lines netted across
// rounds, and the initial grounding as a fixpoint.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"
#include "tests/common/builders.h"

namespace semap::incremental {
namespace {

using test::BoxModelYaml;
using test::Translation;

// Crates a and b touching, c apart; spec `hot_touch`: class Hot x class
// Crate, intersects on aabb3d. No instance is Hot to begin with.
World Crates() {
  const std::string yaml = R"(
semap: 1
taxonomy:
  Crate: null
  Hot: null
models:
)" + BoxModelYaml("crate", "Crate", "body", "[1, 1, 1]", "0.5") +
                           R"(instances:
  - {name: a, model: crate, pose: {xyz: [0, 0, 0]}}
  - {name: b, model: crate, pose: {xyz: [1, 0, 0]}}
  - {name: c, model: crate, pose: {xyz: [5, 0, 0]}}
)";
  return BuildWorld(LoadSceneString(yaml, ".", "crates.yaml"));
}

std::vector<RelationSpecDesc> HotTouch() {
  RelationSpecDesc d;
  d.name = "hot_touch";
  d.test = "intersects";
  d.subject.class_name = "Hot";
  d.subject.geometry = GeometryKind::kAabb3d;
  d.object.class_name = "Crate";
  d.object.geometry = GeometryKind::kAabb3d;
  return {d};
}

std::vector<std::string> Text(const std::vector<ChangeLine>& lines) {
  std::vector<std::string> out;
  for (const ChangeLine& l : lines) {
    out.push_back(std::string(1, l.op) + " " + l.rel + " " + l.subject + " " +
                  l.object);
  }
  return out;
}

// A hook that returns the scripted class changes round by round and
// records the lines of each round.
struct Script {
  std::vector<std::vector<ClassChange>> rounds;
  std::vector<std::vector<std::string>> seen;
  RoundHook Hook() {
    return [this](const std::vector<ChangeLine>& lines,
                  const std::vector<ChangeLine>&) {
      seen.push_back(Text(lines));
      const size_t k = seen.size() - 1;
      return k < rounds.size() ? rounds[k] : std::vector<ClassChange>{};
    };
  }
};

TEST(RoundHook, InitialGroundingIsTheFixpoint) {
  Script script;
  script.rounds = {{{"a", "Hot", true}}};
  Engine engine(Crates(), HotTouch(), script.Hook());
  ASSERT_EQ(script.seen.size(), 2u);
  EXPECT_TRUE(script.seen[0].empty());
  EXPECT_EQ(script.seen[1], (std::vector<std::string>{"+ hot_touch a b"}));
  EXPECT_EQ(Text(engine.InitialGrounding().changes),
            (std::vector<std::string>{"+ hot_touch a b"}));
  EXPECT_TRUE(engine.world().IsA(*engine.world().FindInstance("a"), "Hot"));
  EXPECT_EQ(engine.seq(), 0u);
}

// The crates with `a` made Hot by the initial rounds (a touches b).
Engine EngineWithAHot() {
  Script init;
  init.rounds = {{{"a", "Hot", true}}};
  return Engine(Crates(), HotTouch(), init.Hook());
}

TEST(RoundHook, MembershipChangesMoveThePartiesUnderOneSeq) {
  Engine engine = EngineWithAHot();

  // c moves onto a's and b's edge: round 0 sees `+ hot_touch a c`; the
  // hook then makes c Hot and a not, so round 1 sees a's facts go and c's
  // come.
  Script script;
  script.rounds = {{{"c", "Hot", true}, {"a", "Hot", false}}};
  UpdateBatch batch;
  batch.Pose("c", Translation(0, 1, 0));
  const ChangeSet cs = engine.Apply(batch, script.Hook()).value();
  ASSERT_EQ(script.seen.size(), 2u);
  EXPECT_EQ(script.seen[0], (std::vector<std::string>{"+ hot_touch a c"}));
  EXPECT_EQ(cs.seq, 1u);
  // a c was added in round 0 and removed in round 1: no line.
  EXPECT_EQ(Text(cs.changes), (std::vector<std::string>{
                                  "+ hot_touch c a",
                                  "+ hot_touch c b",
                                  "- hot_touch a b",
                              }));
  for (const ChangeLine& l : cs.changes) EXPECT_EQ(l.seq, 1u);
  EXPECT_EQ(cs.counters.facts_added, 2);
  EXPECT_EQ(cs.counters.facts_removed, 1);
}

TEST(RoundHook, ARemovalUndoneInALaterRoundIsNoLine) {
  Engine engine = EngineWithAHot();
  Script script;
  script.rounds = {{{"a", "Hot", false}}, {{"a", "Hot", true}}};
  UpdateBatch batch;
  batch.Pose("c", Translation(6, 0, 0));
  const ChangeSet cs = engine.Apply(batch, script.Hook()).value();
  ASSERT_EQ(script.seen.size(), 3u);
  EXPECT_EQ(script.seen[1], (std::vector<std::string>{"- hot_touch a b"}));
  EXPECT_EQ(script.seen[2], (std::vector<std::string>{"+ hot_touch a b"}));
  EXPECT_TRUE(cs.changes.empty()) << Text(cs.changes).front();
  const std::vector<PairFact> facts = engine.Facts("hot_touch").value();
  EXPECT_EQ(facts.size(), 1u);
}

TEST(RoundHook, ClassChangesOfRemovedInstancesAreIgnored) {
  Engine engine = EngineWithAHot();
  Script script;
  script.rounds = {{{"a", "Hot", false}, {"b", "Hot", true}}};
  UpdateBatch batch;
  batch.Remove("a");
  const ChangeSet cs = engine.Apply(batch, script.Hook()).value();
  EXPECT_EQ(Text(cs.changes), (std::vector<std::string>{"- hot_touch a b"}));
  // b is Hot now, but touches nothing that is left.
  EXPECT_TRUE(engine.world().IsA(*engine.world().FindInstance("b"), "Hot"));
}

TEST(RoundHook, AHookThatThrowsRollsTheWholeBatchBack) {
  Engine engine = EngineWithAHot();
  UpdateBatch batch;
  batch.Pose("c", Translation(0, 1, 0));
  int calls = 0;
  const RoundHook throwing = [&](const std::vector<ChangeLine>&,
                                 const std::vector<ChangeLine>&) {
    if (++calls == 2) throw std::runtime_error("rules failed");
    return std::vector<ClassChange>{{"c", "Hot", true}, {"a", "Hot", false}};
  };
  const auto r = engine.Apply(batch, throwing);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.errors().front().code, ErrorCode::kUnsupported);
  EXPECT_NE(r.errors().front().message.find("rules failed"), std::string::npos);
  const World& w = engine.world();
  EXPECT_TRUE(w.IsA(*w.FindInstance("a"), "Hot"));
  EXPECT_FALSE(w.IsA(*w.FindInstance("c"), "Hot"));
  EXPECT_EQ(w.world_pose(*w.FindInstance("c")).translation().x(), 5.0);
  EXPECT_EQ(engine.seq(), 0u);
  EXPECT_EQ(Text(engine.InitialGrounding().changes),
            (std::vector<std::string>{"+ hot_touch a b"}));
  // The same batch then gives what it gives on an engine that never saw
  // the failure.
  Script script;
  script.rounds = {{{"c", "Hot", true}, {"a", "Hot", false}}};
  EXPECT_EQ(Text(engine.Apply(batch, script.Hook()).value().changes),
            (std::vector<std::string>{"+ hot_touch c a", "+ hot_touch c b",
                                      "- hot_touch a b"}));
}

TEST(RoundHook, RoundsThatDoNotSettleAreAnErrorAndChangeNothing) {
  Engine engine = EngineWithAHot();
  bool hot = true;
  const RoundHook flip = [&](const std::vector<ChangeLine>&,
                             const std::vector<ChangeLine>&) {
    hot = !hot;
    return std::vector<ClassChange>{{"a", "Hot", hot}};
  };
  UpdateBatch batch;
  batch.Pose("c", Translation(6, 0, 0));
  const auto r = engine.Apply(batch, flip);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.errors().front().message.find("did not settle"),
            std::string::npos);
  EXPECT_TRUE(engine.world().IsA(*engine.world().FindInstance("a"), "Hot"));
  EXPECT_EQ(engine.seq(), 0u);
}

}  // namespace
}  // namespace semap::incremental

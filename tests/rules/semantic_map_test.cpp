// SPDX-License-Identifier: Apache-2.0
// SemanticMap: the office rules give the hand-checked classifications; the
// change stream carries derived changes under the batch's seq; and, over a
// random stream of moves, additions and removals on the office scene, the
// maintained derived facts equal a from-scratch evaluation of the rules over
// the engine's current facts after every batch (the glue between the engine
// and the evaluator: values, instances, removals), with the derived change
// lines adding up to the current set.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/pose.h"
#include "core/scene/scene.h"
#include "rules/semantic_map.h"

namespace semap::rules {
namespace {

using incremental::ChangeSet;
using incremental::UpdateBatch;
using Key = std::tuple<std::string, std::string, std::string>;

const std::string kOffice = std::string(SEMAP_SOURCE_DIR) + "/examples/office/office.yaml";

const SceneDescription& Office() {
  static const SceneDescription kScene = LoadScene(kOffice);
  return kScene;
}

std::set<std::string> Members(const std::vector<ChangeLine>& lines,
                              const std::string& rel) {
  std::set<std::string> out;
  for (const ChangeLine& l : lines) {
    if (l.rel == rel) out.insert(l.subject);
  }
  return out;
}

TEST(SemanticMap, OfficeRoomsAreClassifiedByTheirContents) {
  const SemanticMap map(Office());
  ASSERT_TRUE(map.has_rules());
  const std::vector<ChangeLine> derived = map.DerivedFacts();
  // room_11 holds pc_4, pc_7, pc_9: a computer lab, so not an office though
  // it has desks; room_4 the conference table and seven chairs; room_6 the
  // fridge; room_8 (printer room) and room_18 (lounge) shelves and nothing
  // that makes them anything else; room_10 (corridor) nothing.
  EXPECT_EQ(Members(derived, "ComputerLab"), std::set<std::string>{"room_11"});
  EXPECT_EQ(Members(derived, "ConferenceRoom"), std::set<std::string>{"room_4"});
  EXPECT_EQ(Members(derived, "Kitchen"), std::set<std::string>{"room_6"});
  EXPECT_EQ(Members(derived, "StorageRoom"),
            (std::set<std::string>{"room_18", "room_8"}));
  EXPECT_EQ(Members(derived, "Office"),
            (std::set<std::string>{"room_1", "room_12", "room_13", "room_14",
                                   "room_15", "room_16", "room_17", "room_2",
                                   "room_3", "room_5", "room_7", "room_9"}));
  EXPECT_TRUE(map.evaluator().IsA("room_13", "Room"));
  EXPECT_TRUE(map.evaluator().Holds("Workplace", "desk_1"));
  EXPECT_TRUE(map.evaluator().Holds("free_desk", "desk_1", "room_2"));
  // in_room through `on`: what is on a desk is in the desk's room.
  EXPECT_TRUE(map.evaluator().Holds("in_room", "mug_fig11", "room_1"));
}

TEST(SemanticMap, WhyExplainsDownToSpatialFacts) {
  const SemanticMap map(Office());
  const Explanation e = map.Why(ParseFactName("Office(room_2)"));
  EXPECT_TRUE(e.holds);
  const std::string text = e.ToText();
  EXPECT_NE(text.find("object_in_room(desk_1, room_2) (test in, subject aabb2d, object aabb2d)"),
            std::string::npos)
      << text;
  const Explanation no = map.Why(ParseFactName("Office(room_4)"));
  EXPECT_FALSE(no.holds);
  EXPECT_NE(no.ToText().find("does not hold"), std::string::npos);
  EXPECT_NE(no.ToText().find("DeskTable(d)"), std::string::npos) << no.ToText();
  const Explanation spatial =
      map.Why(ParseFactName("mug_on_table(mug_fig11, desk_fig11)"));
  EXPECT_TRUE(spatial.holds);
  EXPECT_THROW(map.Why(ParseFactName("Nope(x)")), Error);
  EXPECT_THROW(ParseFactName("Office room_2"), Error);
  EXPECT_THROW(ParseFactName("near(a, b, c)"), Error);
}

// The derived facts of a fresh evaluation over the map's current facts.
std::set<Key> FromScratch(const SemanticMap& map) {
  Evaluator ev(map.evaluator().program());
  AddInstances(map.engine().world(), ev);
  for (const ChangeLine& l : map.engine().InitialGrounding().changes) {
    ev.Apply(ToBaseChange(l));
  }
  (void)ev.Commit();
  std::set<Key> out;
  const Program& p = ev.program();
  for (const std::string& c : p.derived_classes()) {
    for (const auto& [s, o] : ev.Facts(c)) out.insert({c, s, o});
  }
  for (const std::string& r : p.derived_relations()) {
    for (const auto& [s, o] : ev.Facts(r)) out.insert({r, s, o});
  }
  return out;
}

std::set<Key> Maintained(const SemanticMap& map) {
  std::set<Key> out;
  for (const ChangeLine& l : map.DerivedFacts()) out.insert({l.rel, l.subject, l.object});
  return out;
}

TEST(SemanticMap, DerivedFactsEqualAFromScratchEvaluationAfterEveryBatch) {
  SemanticMap map(Office());
  const Program& program = map.evaluator().program();
  std::set<std::string> derived_preds;
  for (const auto& c : program.derived_classes()) derived_preds.insert(c);
  for (const auto& r : program.derived_relations()) derived_preds.insert(r);

  // The movable things: mugs, PCs, laptops, chairs, monitors and a fridge,
  // moved between rooms and tables.
  std::vector<std::string> movers;
  const World& w = map.engine().world();
  for (InstanceId id : w.instances()) {
    const std::string& cls = w.model(w.instance(id).model()).class_name;
    if (w.taxonomy().IsA(cls, "Mug") || w.taxonomy().IsA(cls, "PC") ||
        w.taxonomy().IsA(cls, "Laptop") || w.taxonomy().IsA(cls, "Chair") ||
        w.taxonomy().IsA(cls, "Monitor") || w.taxonomy().IsA(cls, "Fridge")) {
      if (w.frame_tree().parent(w.instance(id).frame()) == w.frame_tree().root()) {
        movers.push_back(w.instance(id).name());
      }
    }
  }
  ASSERT_GT(movers.size(), 20u);
  std::vector<Vec3> spots;  // on top of desks and on the floor of rooms
  for (InstanceId id : w.instances()) {
    const std::string& cls = w.model(w.instance(id).model()).class_name;
    const Aabb3& b = w.geometry(id)->aabb3;
    if (w.taxonomy().IsA(cls, "Table")) {
      spots.push_back(Vec3(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()),
                           b.max.z() + 0.001));
    }
    if (w.taxonomy().IsA(cls, "Room")) {
      spots.push_back(Vec3(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()), 0.0));
    }
  }
  std::mt19937 rng(7);
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  std::set<Key> current = Maintained(map);
  int added = 0, removed = 0, batches = 0;
  std::vector<std::string> spawned;
  for (int i = 0; i < 150; ++i) {
    UpdateBatch batch;
    const int kind = static_cast<int>(pick(10));
    if (kind < 7) {
      const Vec3 p = spots[pick(spots.size())];
      const double yaw = 0.3 * static_cast<double>(pick(20));
      batch.Pose(movers[pick(movers.size())],
                 MakeTransform(p + Vec3(0.01 * static_cast<double>(pick(9)), 0, 0),
                               Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix()));
    } else if (kind < 9 || spawned.empty()) {
      const std::string name = "pc_new_" + std::to_string(i);
      const Vec3 p = spots[pick(spots.size())];
      batch.Add(name, "pc", "map", MakeTransform(p, Mat3::Identity()));
      spawned.push_back(name);
    } else {
      const size_t k = pick(spawned.size());
      batch.Remove(spawned[k]);
      spawned.erase(spawned.begin() + static_cast<long>(k));
    }
    auto r = map.Apply(batch);
    ASSERT_TRUE(r) << r.errors().front().ToString();
    ++batches;
    for (const ChangeLine& l : r->changes) {
      EXPECT_EQ(l.seq, r->seq);
      if (!derived_preds.count(l.rel)) continue;
      const Key key{l.rel, l.subject, l.object};
      if (l.op == '+') {
        EXPECT_TRUE(current.insert(key).second) << "twice +: " << l.rel << " " << l.subject;
        ++added;
      } else {
        ASSERT_EQ(l.op, '-');
        EXPECT_EQ(current.erase(key), 1u) << "- of an absent fact: " << l.rel;
        ++removed;
      }
    }
    const std::set<Key> want = FromScratch(map);
    ASSERT_EQ(Maintained(map), want) << "after batch " << batches;
    ASSERT_EQ(current, want) << "change lines do not add up, batch " << batches;
  }
  EXPECT_GT(added, 20);
  EXPECT_GT(removed, 20);
}

// Every spec's facts and every derived fact, as text.
std::string Everything(const SemanticMap& map) {
  std::string out;
  const World& world = map.engine().world();
  for (const std::string& spec : map.engine().spec_names()) {
    const auto facts = map.engine().Facts(spec);
    for (const PairFact& f : facts.value()) {
      out += spec + " " + world.instance(f.subject.instance).name() + " " +
             world.instance(f.object.instance).name() + "\n";
    }
  }
  for (const ChangeLine& l : map.DerivedFacts()) {
    out += l.rel + " " + l.subject + " " + l.object + "\n";
  }
  return out;
}

TEST(SemanticMap, AbortedBatchesChangeNothingAndCommittedOnesEqualApply) {
  // `map` prepares each batch and aborts every other one; `reference`
  // applies the committed ones. PCs added in rooms change the rooms' derived
  // classes, so the rules see batches that are then aborted.
  SemanticMap map(Office());
  SemanticMap reference(Office());
  std::vector<Vec3> rooms;
  const World& w = map.engine().world();
  for (InstanceId id : w.instances()) {
    if (w.taxonomy().IsA(w.model(w.instance(id).model()).class_name, "Room")) {
      const Aabb3& b = w.geometry(id)->aabb3;
      rooms.push_back(Vec3(0.5 * (b.min.x() + b.max.x()),
                           0.5 * (b.min.y() + b.max.y()), 0.0));
    }
  }
  ASSERT_GT(rooms.size(), 5u);
  int derived_aborted = 0;
  for (int i = 0; i < 24; ++i) {
    SCOPED_TRACE("batch " + std::to_string(i + 1));
    UpdateBatch batch;
    for (int k = 0; k < 3; ++k) {
      batch.Add("pc_new_" + std::to_string(i) + "_" + std::to_string(k), "pc",
                "map",
                MakeTransform(rooms[(3 * i + k) % rooms.size()] +
                                  Vec3(0.1 * k, 0.2, 0.0),
                              Mat3::Identity()));
    }
    const std::string before = Everything(map);
    auto r = map.Prepare(batch);
    ASSERT_TRUE(r) << r.errors().front().ToString();
    if (i % 2 == 0) {
      for (const ChangeLine& l : r->changes) {
        if (!map.engine().FindSpec(l.rel)) {
          ++derived_aborted;
          break;
        }
      }
      map.Abort();
      ASSERT_EQ(Everything(map), before);
      EXPECT_EQ(map.engine().seq(), reference.engine().seq());
      continue;
    }
    map.Commit();
    auto want = reference.Apply(batch);
    ASSERT_TRUE(want);
    ASSERT_EQ(r->changes.size(), want->changes.size());
    for (size_t k = 0; k < r->changes.size(); ++k) {
      EXPECT_EQ(FormatChangeLine(r->changes[k]), FormatChangeLine(want->changes[k]));
    }
    ASSERT_EQ(Everything(map), Everything(reference));
  }
  EXPECT_GT(derived_aborted, 2);  // the rules saw aborted batches
}

}  // namespace
}  // namespace semap::rules

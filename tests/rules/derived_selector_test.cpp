// SPDX-License-Identifier: Apache-2.0
// Relation specs and queries that select by derived classes (`class:
// Office`): a hand scene where moving one desk turns one room into an office
// and another out of it, and the parties of a spec selecting Office follow
// in the same batch; a derived class counting as its taxonomy parent; the
// load and batch errors for specs whose parties depend on their own facts.
// Then the differential test: random scenes with three levels of specs over
// derived classes and random batches; after every batch the spec facts and
// the derived facts equal a from-scratch evaluation written here (box
// overlap and the rules as plain loops; no code of core/, incremental/ or
// rules/), and the change lines add up to the current facts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "tests/common/builders.h"
#include "tests/common/expect_error.h"
#include "core/query/query.h"
#include "core/scene/scene.h"
#include "rules/semantic_map.h"

namespace semap::rules {
namespace {

using incremental::ChangeSet;
using incremental::UpdateBatch;
using Key = std::tuple<std::string, std::string, std::string>;
using test::BoxModelYaml;
using test::ExpectError;
using test::Translation;

// Two rooms side by side, a desk in room_a, a chair in each.
std::string RoomsYaml(const std::string& relations, const std::string& rules,
                      const std::string& taxonomy_extra = "") {
  return R"(
semap: 1
taxonomy:
  Room: null
  Furniture: null
  DeskTable: Furniture
  Chair: Furniture
)" + taxonomy_extra +
         "models:\n" + BoxModelYaml("room", "Room", "floor", "[4, 4, 0.1]", "0.05") +
         BoxModelYaml("desk", "DeskTable", "top", "[1, 0.6, 0.7]", "0.35") +
         BoxModelYaml("chair", "Chair", "seat", "[0.4, 0.4, 0.5]", "0.25") +
         R"(instances:
  - {name: room_a, model: room, pose: {xyz: [0, 0, 0]}}
  - {name: room_b, model: room, pose: {xyz: [10, 0, 0]}}
  - {name: desk_1, model: desk, pose: {xyz: [0.5, 0, 0]}}
  - {name: chair_1, model: chair, pose: {xyz: [-1, 0, 0]}}
  - {name: chair_2, model: chair, pose: {xyz: [9, 0, 0]}}
relations:
  - name: furniture_in_room
    test: in
    subject: {class: Furniture, geometry: aabb2d}
    object: {class: Room, geometry: aabb2d}
)" + relations +
         "rules:\n" + rules;
}

const char* kChairInOffice = R"(  - name: chair_in_office
    test: in
    subject: {class: Chair, geometry: aabb2d}
    object: {class: Office, geometry: aabb2d}
)";

const char* kOfficeRule =
    "  - 'Office(r) :- Room(r), furniture_in_room(d, r), DeskTable(d).'\n";

SceneDescription Scene(const std::string& yaml) {
  return LoadSceneString(yaml, ".", "rooms.yaml");
}

std::set<std::pair<std::string, std::string>> Pairs(const SemanticMap& map,
                                                    const std::string& spec) {
  std::set<std::pair<std::string, std::string>> out;
  const std::vector<PairFact> facts = map.engine().Facts(spec).value();
  for (const PairFact& f : facts) {
    out.insert({PartyName(map.engine().world(), f.subject),
                PartyName(map.engine().world(), f.object)});
  }
  return out;
}

std::vector<std::string> Lines(const ChangeSet& cs) {
  std::vector<std::string> out;
  for (const ChangeLine& l : cs.changes) {
    out.push_back(std::string(1, l.op) + " " + l.rel + " " + l.subject +
                  (l.object.empty() ? "" : " " + l.object));
  }
  return out;
}

TEST(DerivedSelector, SpecPartiesFollowDerivedMembershipInTheSameBatch) {
  SemanticMap map(Scene(RoomsYaml(kChairInOffice, kOfficeRule)));
  using P = std::set<std::pair<std::string, std::string>>;
  EXPECT_EQ(Pairs(map, "chair_in_office"), (P{{"chair_1", "room_a"}}));
  EXPECT_TRUE(map.engine().world().IsA(
      *map.engine().world().FindInstance("room_a"), "Office"));

  UpdateBatch move;
  move.Pose("desk_1", Translation(10.5, 0, 0));
  const ChangeSet cs = map.Apply(move).value();
  EXPECT_EQ(cs.seq, 1u);
  for (const ChangeLine& l : cs.changes) EXPECT_EQ(l.seq, 1u);
  EXPECT_EQ(Lines(cs), (std::vector<std::string>{
                           "+ Office room_b",
                           "+ chair_in_office chair_2 room_b",
                           "+ furniture_in_room desk_1 room_b",
                           "- Office room_a",
                           "- chair_in_office chair_1 room_a",
                           "- furniture_in_room desk_1 room_a",
                       }));
  EXPECT_EQ(Pairs(map, "chair_in_office"), (P{{"chair_2", "room_b"}}));

  // Back and forth inside one batch: the rounds net to nothing.
  UpdateBatch both;
  both.Pose("desk_1", Translation(0.5, 0, 0));
  both.Pose("desk_1", Translation(10.5, 0, 0));
  EXPECT_TRUE(map.Apply(both).value().changes.empty());
}

TEST(DerivedSelector, OneShotQueriesSelectDerivedClasses) {
  SemanticMap map(Scene(RoomsYaml(kChairInOffice, kOfficeRule)));
  const World& world = map.engine().world();
  Query q;
  q.test = TestKind::kIn;
  q.subject.class_name = "Chair";
  q.subject.geometry = GeometryKind::kAabb2d;
  q.object.class_name = "Office";
  q.object.geometry = GeometryKind::kAabb2d;
  const std::vector<PairFact> facts = RunQuery(world, q);
  ASSERT_EQ(facts.size(), 1u);
  EXPECT_EQ(PartyName(world, facts[0].subject), "chair_1");
  EXPECT_EQ(PartyName(world, facts[0].object), "room_a");
}

TEST(DerivedSelector, ADerivedClassCountsAsItsTaxonomyParent) {
  // Seating is-a Workspace; no model is one. A chair in an office becomes
  // Seating, so the spec over Workspace sees it.
  const std::string spec = std::string(kChairInOffice) + R"(  - name: workspace_in_room
    test: in
    subject: {class: Workspace, geometry: aabb2d}
    object: {class: Room, geometry: aabb2d}
)";
  const std::string rules = std::string(kOfficeRule) +
                            "  - 'Seating(c) :- chair_in_office(c, r).'\n";
  SemanticMap map(Scene(
      RoomsYaml(spec, rules, "  Workspace: null\n  Seating: Workspace\n")));
  using P = std::set<std::pair<std::string, std::string>>;
  EXPECT_EQ(Pairs(map, "workspace_in_room"), (P{{"chair_1", "room_a"}}));
  UpdateBatch move;
  move.Pose("desk_1", Translation(10.5, 0, 0));
  const ChangeSet cs = map.Apply(move).value();
  EXPECT_EQ(Pairs(map, "workspace_in_room"), (P{{"chair_2", "room_b"}}));
  // Three rounds: desk -> Office -> chair_in_office -> Seating -> spec.
  const std::vector<std::string> lines = Lines(cs);
  EXPECT_NE(std::find(lines.begin(), lines.end(),
                      "+ workspace_in_room chair_2 room_b"),
            lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "- Seating chair_1"),
            lines.end());
}

TEST(DerivedSelector, ASpecOverAClassDerivedFromItsOwnFactsIsALoadError) {
  // Through negation.
  ExpectError(
      [&] {
        SemanticMap map(Scene(RoomsYaml(
            kChairInOffice,
            "  - 'Office(r) :- Room(r), not chair_in_office(_, r).'\n")));
      },
      ErrorCode::kCycle, "rooms.yaml relations[1]",
      "relation \"chair_in_office\" selects class \"Office\", which "
      "rooms.yaml");
  // Positively: the facts would hold themselves up.
  ExpectError(
      [&] {
        SemanticMap map(Scene(RoomsYaml(
            kChairInOffice, "  - 'Office(r) :- chair_in_office(_, r).'\n")));
      },
      ErrorCode::kCycle, "rooms.yaml relations[1]",
      "may not depend on its own facts");
  // Through a second spec over a derived class.
  const std::string two = std::string(kChairInOffice) + R"(  - name: desk_in_hub
    test: in
    subject: {class: DeskTable, geometry: aabb2d}
    object: {class: Hub, geometry: aabb2d}
)";
  ExpectError(
      [&] {
        SemanticMap map(Scene(RoomsYaml(
            two,
            "  - 'Office(r) :- Room(r), desk_in_hub(_, r).'\n"
            "  - 'Hub(r) :- Room(r), chair_in_office(_, r).'\n")));
      },
      ErrorCode::kCycle, "relations[",
      "derive from the facts of \"desk_in_hub\"");
  // A class whose rules already require the selected class adds no members
  // to it: Office below Room, a spec over Room read by Office's rule.
  SemanticMap fine(Scene(RoomsYaml(kChairInOffice, kOfficeRule,
                                   "  Office: Room\n")));
  EXPECT_TRUE(fine.evaluator().Holds("Office", "room_a"));
}

TEST(DerivedSelector, ABatchAddingACyclicSpecIsRefusedWhole) {
  SemanticMap map(Scene(RoomsYaml(kChairInOffice, kOfficeRule)));
  RelationSpecDesc d;
  d.name = "chair_in_busy";
  d.test = "in";
  d.subject.class_name = "Chair";
  d.object.class_name = "Office";
  UpdateBatch ok;
  ok.AddRelation(d);
  ASSERT_TRUE(map.Apply(ok).has_value());
  EXPECT_EQ(map.engine().seq(), 1u);

  // A spec over Office that Office's rules read is refused, with the move
  // beside it: the batch changes nothing.
  const std::string before = map.engine().world().instance(
      *map.engine().world().FindInstance("desk_1")).name();
  UpdateBatch bad;
  bad.Pose("desk_1", Translation(10.5, 0, 0));
  RelationSpecDesc self;
  self.name = "furniture_in_room";
  self.test = "in";
  self.subject.class_name = "Furniture";
  self.object.class_name = "Office";
  bad.RemoveRelation("furniture_in_room");
  bad.AddRelation(self);
  const auto r = map.Apply(bad);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.errors().front().code, ErrorCode::kCycle);
  EXPECT_NE(r.errors().front().location.find("update 3, add_relation"),
            std::string::npos)
      << r.errors().front().location;
  EXPECT_EQ(map.engine().seq(), 1u);
  using P = std::set<std::pair<std::string, std::string>>;
  EXPECT_EQ(Pairs(map, "chair_in_office"), (P{{"chair_1", "room_a"}}));
  EXPECT_EQ(before, "desk_1");
}

TEST(DerivedSelector, RulesReadExactValuesBelowTheReportingThreshold) {
  // `gap` reports a `~` only when the distance moves by 1 m; the rule
  // compares the exact value, which reaches it through ChangeSet::values.
  const std::string yaml = R"(
semap: 1
taxonomy:
  Crate: null
models:
)" + BoxModelYaml("crate", "Crate", "body", "[1, 1, 1]", "0.5") + R"(instances:
  - {name: crate_a, model: crate, pose: {xyz: [0, 0, 0]}}
  - {name: crate_b, model: crate, pose: {xyz: [1.8, 0, 0]}}
relations:
  - name: gap
    test: min_distance
    subject: {names: [crate_a], geometry: aabb3d}
    object: {names: [crate_b], geometry: aabb3d}
    range: 5
    threshold: 1
rules:
  - 'close(a, b) :- gap(a, b, v), v < 0.5.'
  - 'Crowded(a) :- close(a, b).'
)";
  SemanticMap map(Scene(yaml));
  EXPECT_FALSE(map.evaluator().Holds("close", "crate_a", "crate_b"));
  UpdateBatch nearer;
  nearer.Pose("crate_b", Translation(1.3, 0, 0));  // gap 0.8 -> 0.3
  const ChangeSet cs = map.Apply(nearer).value();
  EXPECT_EQ(Lines(cs), (std::vector<std::string>{"+ Crowded crate_a",
                                                 "+ close crate_a crate_b"}));
  ASSERT_EQ(cs.values.size(), 1u);
  EXPECT_NEAR(*cs.values[0].value, 0.3, 1e-9);
  UpdateBatch back;
  back.Pose("crate_b", Translation(1.6, 0, 0));  // gap 0.6
  EXPECT_EQ(Lines(map.Apply(back).value()),
            (std::vector<std::string>{"- Crowded crate_a",
                                      "- close crate_a crate_b"}));
}

// ------------------------------------------------------- differential --

// The random scenes: items (1 x 1 x 1) and zones (4 x 4 x 1) on a grid of
// half metres, so boxes often touch exactly. Specs (all `intersects` on
// aabb3d; closed boxes: touching intersects):
//   level 0  item_zone     Item   x Zone
//   level 1  hot_item      Hot    x Item   (Hot: derived)
//            item_busy     Item   x Busy   (Busy: derived)
//            marked_zone   Marked x Zone   (Marked: parent of Hot)
//   level 2  linked_zone   Linked x Zone   (Linked: derived from level 1)
// Rules, with random thresholds k1, k2:
//   Hot(x)    :- Item(x), count(z : item_zone(x, z)) >= k1.
//   Quiet(z)  :- Zone(z), count(x : item_zone(x, z)) >= k2.
//   Busy(z)   :- Zone(z), item_zone(x, z), Hot(x), not Quiet(z).
//   Warm(y)   :- hot_item(x, y), x != y.
//   Linked(x) :- item_busy(x, z), not Warm(x).
//   Reached(z) :- linked_zone(x, z).
//   Flagged(z) :- marked_zone(x, z).
struct Box {
  std::array<double, 3> lo, hi;
};

bool Overlap(const Box& a, const Box& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.lo[i] > b.hi[i] || b.lo[i] > a.hi[i]) return false;
  }
  return true;
}

struct RefWorld {
  std::map<std::string, std::array<double, 3>> items, zones;  // positions

  static Box ItemBox(const std::array<double, 3>& p) {
    return {{p[0] - 0.5, p[1] - 0.5, p[2]}, {p[0] + 0.5, p[1] + 0.5, p[2] + 1}};
  }
  static Box ZoneBox(const std::array<double, 3>& p) {
    return {{p[0] - 2, p[1] - 2, p[2]}, {p[0] + 2, p[1] + 2, p[2] + 1}};
  }
};

// Every fact, spatial and derived, as (rel, subject, object).
std::set<Key> Reference(const RefWorld& w, int k1, int k2) {
  std::set<Key> out;
  auto pairs = [&](const std::set<std::string>& subjects, bool zone_objects,
                   const std::set<std::string>& objects, const char* rel) {
    for (const std::string& s : subjects) {
      const bool s_zone = w.zones.count(s) != 0;
      const Box sb = s_zone ? RefWorld::ZoneBox(w.zones.at(s))
                            : RefWorld::ItemBox(w.items.at(s));
      for (const std::string& o : objects) {
        if (s == o) continue;
        const Box ob = zone_objects ? RefWorld::ZoneBox(w.zones.at(o))
                                    : RefWorld::ItemBox(w.items.at(o));
        if (Overlap(sb, ob)) out.insert({rel, s, o});
      }
    }
  };
  auto facts = [&](const char* rel) {
    std::vector<std::pair<std::string, std::string>> v;
    for (const auto& [r, s, o] : out) {
      if (r == rel) v.push_back({s, o});
    }
    return v;
  };
  auto unary = [&](const char* rel, const std::set<std::string>& members) {
    for (const std::string& m : members) out.insert({rel, m, ""});
  };
  std::set<std::string> items, zones;
  for (const auto& [n, p] : w.items) items.insert(n);
  for (const auto& [n, p] : w.zones) zones.insert(n);

  pairs(items, true, zones, "item_zone");
  std::map<std::string, int> zones_of, items_of;
  for (const auto& [x, z] : facts("item_zone")) {
    ++zones_of[x];
    ++items_of[z];
  }
  std::set<std::string> hot, quiet, busy, warm, linked, reached, flagged;
  for (const std::string& x : items) {
    if (zones_of[x] >= k1) hot.insert(x);
  }
  for (const std::string& z : zones) {
    if (items_of[z] >= k2) quiet.insert(z);
  }
  for (const auto& [x, z] : facts("item_zone")) {
    if (hot.count(x) && !quiet.count(z)) busy.insert(z);
  }
  unary("Hot", hot);
  unary("Quiet", quiet);
  unary("Busy", busy);
  pairs(hot, false, items, "hot_item");
  pairs(items, true, busy, "item_busy");
  pairs(hot, true, zones, "marked_zone");
  for (const auto& [x, y] : facts("hot_item")) warm.insert(y);
  for (const auto& [x, z] : facts("item_busy")) {
    if (!warm.count(x)) linked.insert(x);
  }
  unary("Warm", warm);
  unary("Linked", linked);
  pairs(linked, true, zones, "linked_zone");
  for (const auto& [x, z] : facts("linked_zone")) reached.insert(z);
  for (const auto& [x, z] : facts("marked_zone")) flagged.insert(z);
  unary("Reached", reached);
  unary("Flagged", flagged);
  return out;
}

std::string Spec(const char* name, const char* subject, const char* object) {
  return std::string("  - name: ") + name +
         "\n    test: intersects\n    subject: {class: " + subject +
         ", geometry: aabb3d}\n    object: {class: " + object +
         ", geometry: aabb3d}\n";
}

std::string DifferentialYaml(const RefWorld& w, int k1, int k2) {
  std::string y = R"(
semap: 1
taxonomy:
  Item: null
  Zone: null
  Marked: null
  Hot: Marked
models:
)" + BoxModelYaml("item", "Item", "body", "[1, 1, 1]", "0.5") +
                  BoxModelYaml("zone", "Zone", "body", "[4, 4, 1]", "0.5") +
                  "instances:\n";
  auto place = [&](const std::string& n, const char* model,
                   const std::array<double, 3>& p) {
    y += "  - {name: " + n + ", model: " + model + ", pose: {xyz: [" +
         FormatNumber(p[0]) + ", " + FormatNumber(p[1]) + ", " +
         FormatNumber(p[2]) + "]}}\n";
  };
  for (const auto& [n, p] : w.items) place(n, "item", p);
  for (const auto& [n, p] : w.zones) place(n, "zone", p);
  y += "relations:\n" + Spec("item_zone", "Item", "Zone") +
       Spec("hot_item", "Hot", "Item") + Spec("item_busy", "Item", "Busy") +
       Spec("marked_zone", "Marked", "Zone") +
       Spec("linked_zone", "Linked", "Zone");
  y += "rules:\n";
  y += "  - 'Hot(x) :- Item(x), count(z : item_zone(x, z)) >= " +
       std::to_string(k1) + ".'\n";
  y += "  - 'Quiet(z) :- Zone(z), count(x : item_zone(x, z)) >= " +
       std::to_string(k2) + ".'\n";
  y += "  - 'Busy(z) :- Zone(z), item_zone(x, z), Hot(x), not Quiet(z).'\n";
  y += "  - 'Warm(y) :- hot_item(x, y), x != y.'\n";
  y += "  - 'Linked(x) :- item_busy(x, z), not Warm(x).'\n";
  y += "  - 'Reached(z) :- linked_zone(x, z).'\n";
  y += "  - 'Flagged(z) :- marked_zone(x, z).'\n";
  return y;
}

std::set<Key> Current(const SemanticMap& map) {
  std::set<Key> out;
  const World& world = map.engine().world();
  for (const std::string& spec : map.engine().spec_names()) {
    const std::vector<PairFact> facts = map.engine().Facts(spec).value();
    for (const PairFact& f : facts) {
      out.insert({spec, PartyName(world, f.subject), PartyName(world, f.object)});
    }
  }
  for (const ChangeLine& l : map.DerivedFacts()) {
    out.insert({l.rel, l.subject, l.object});
  }
  return out;
}

std::array<double, 3> GridPoint(std::mt19937& rng, int span) {
  std::uniform_int_distribution<int> u(0, 2 * span);
  std::uniform_int_distribution<int> h(0, 2);
  return {0.5 * u(rng), 0.5 * u(rng), 0.5 * h(rng)};
}

struct Tally {
  std::map<std::string, int> added, removed;  // by relation
};

void RunSeed(unsigned seed, int batches, Tally* tally) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> k(1, 3);
  const int k1 = k(rng);
  const int k2 = k(rng) + 1;
  RefWorld w;
  int next = 0;
  for (int i = 0; i < 14; ++i) w.items[test::Named("item_", next++)] = GridPoint(rng, 8);
  for (int i = 0; i < 5; ++i) w.zones[test::Named("zone_", next++)] = GridPoint(rng, 8);
  SemanticMap map(LoadSceneString(DifferentialYaml(w, k1, k2), ".", "random.yaml"));
  std::set<Key> current = Current(map);
  ASSERT_EQ(current, Reference(w, k1, k2)) << "seed " << seed << " initial";

  std::uniform_int_distribution<int> pick(0, 99);
  for (int b = 0; b < batches; ++b) {
    UpdateBatch batch;
    const int updates = 1 + pick(rng) % 3;
    for (int u = 0; u < updates; ++u) {
      const int r = pick(rng);
      auto any = [&](auto& m) {
        auto it = m.begin();
        std::advance(it, std::uniform_int_distribution<size_t>(0, m.size() - 1)(rng));
        return it->first;
      };
      if (r < 60 && !w.items.empty()) {
        const std::string n = any(w.items);
        w.items[n] = GridPoint(rng, 8);
        const auto& p = w.items[n];
        batch.Pose(n, Translation(p[0], p[1], p[2]));
      } else if (r < 72 && !w.zones.empty()) {
        const std::string n = any(w.zones);
        w.zones[n] = GridPoint(rng, 8);
        const auto& p = w.zones[n];
        batch.Pose(n, Translation(p[0], p[1], p[2]));
      } else if (r < 84) {
        const std::string n = test::Named("item_", next++);
        w.items[n] = GridPoint(rng, 8);
        const auto& p = w.items[n];
        batch.Add(n, "item", FrameTree::kRootName, Translation(p[0], p[1], p[2]));
      } else if (r < 96 && w.items.size() > 4) {
        const std::string n = any(w.items);
        w.items.erase(n);
        batch.Remove(n);
      } else if (w.zones.size() > 2) {
        const std::string n = any(w.zones);
        w.zones.erase(n);
        batch.Remove(n);
      }
    }
    if (batch.empty()) continue;
    const ChangeSet cs = map.Apply(batch).value();
    std::set<Key> seen;
    for (const ChangeLine& l : cs.changes) {
      const Key key{l.rel, l.subject, l.object};
      ASSERT_TRUE(seen.insert(key).second)
          << "two lines for one fact, seed " << seed << " batch " << b;
      ASSERT_EQ(l.seq, cs.seq);
      if (l.op == '+') {
        ASSERT_TRUE(current.insert(key).second) << l.rel << " " << l.subject;
        ++tally->added[l.rel];
      } else if (l.op == '-') {
        ASSERT_EQ(current.erase(key), 1u) << l.rel << " " << l.subject;
        ++tally->removed[l.rel];
      }
    }
    const std::set<Key> want = Reference(w, k1, k2);
    ASSERT_EQ(current, want) << "change lines do not add up, seed " << seed
                             << " batch " << b;
    ASSERT_EQ(Current(map), want) << "seed " << seed << " batch " << b;
  }
}

TEST(DerivedSelector, DifferentialAgainstAFromScratchEvaluation) {
  Tally tally;
  int batches = 0;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    RunSeed(seed, 120, &tally);
    if (HasFatalFailure()) return;
    batches += 120;
  }
  // Not vacuous: every level's specs and derived classes came and went.
  for (const char* rel : {"item_zone", "hot_item", "item_busy", "marked_zone",
                          "linked_zone", "Hot", "Quiet", "Busy", "Warm",
                          "Linked", "Reached", "Flagged"}) {
    EXPECT_GT(tally.added[rel], 10) << rel;
    EXPECT_GT(tally.removed[rel], 10) << rel;
  }
  std::printf("derived selectors: %d batches\n", batches);
}

}  // namespace
}  // namespace semap::rules

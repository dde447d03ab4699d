// SPDX-License-Identifier: Apache-2.0
// Hand cases for the evaluator: each example of docs/rules.md (the office
// rules), taxonomy propagation of derived classes, recursion, negation,
// count/min/max, constants, `_`, value changes, batches whose changes cancel,
// and explanations.
#include "rules/evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "core/common/error.h"
#include "rules/program.h"

namespace semap::rules {

void PrintTo(const DerivedChange& c, std::ostream* os) {
  *os << c.op << c.rel << "(" << c.subject
      << (c.object.empty() ? "" : ", " + c.object) << ")";
}

namespace {

Schema OfficeSchema() {
  Schema s;
  s.taxonomy = {{"Object", ""},
                {"Furniture", "Object"},
                {"Table", "Furniture"},
                {"DeskTable", "Table"},
                {"OfficeDesk", "DeskTable"},
                {"Seat", "Furniture"},
                {"Chair", "Seat"},
                {"Device", "Object"},
                {"PC", "Device"},
                {"Monitor", "Device"},
                {"Person", "Object"},
                {"Mug", "Object"},
                {"Room", ""},
                {"Office", "Room"},
                {"ComputerLab", "Room"}};
  s.relations = {"object_in_room",   "object_on_table", "chair_near_table",
                 "monitor_on_table", "person_on",       "object_near"};
  return s;
}

std::vector<RuleText> OfficeRules() {
  std::vector<std::string> texts = {
      "Office(r)        :- Room(r), object_in_room(d, r), DeskTable(d), not "
      "ComputerLab(r).",
      "ComputerLab(r)   :- Room(r), count(p : object_in_room(p, r), PC(p)) >= "
      "3.",
      "Workplace(d)     :- DeskTable(d), chair_near_table(c, d), "
      "monitor_on_table(m, d).",
      "near_pair(a, b)  :- object_near(a, b, v), v < 0.5, a != b.",
      "in_room(x, r)    :- object_on_table(x, t), in_room(t, r).          % "
      "recursion",
      "in_room(x, r)    :- object_in_room(x, r).",
      "free_desk(d, r)  :- in_room(d, r), DeskTable(d), not occupied(d).",
      "occupied(d)      :- chair_near_table(c, d), person_on(p, c).",
  };
  std::vector<RuleText> out;
  for (size_t i = 0; i < texts.size(); ++i) {
    out.push_back({texts[i], "office.yaml:" + std::to_string(100 + i) +
                                 " rules[" + std::to_string(i) + "]"});
  }
  return out;
}

BaseChange Add(std::string rel, std::string s, std::string o, Value v = {}) {
  return {BaseChange::kAdd, std::move(rel), std::move(s), std::move(o),
          std::move(v)};
}
BaseChange Remove(std::string rel, std::string s, std::string o) {
  return {BaseChange::kRemove, std::move(rel), std::move(s), std::move(o), {}};
}
BaseChange Change(std::string rel, std::string s, std::string o, Value v) {
  return {BaseChange::kChange, std::move(rel), std::move(s), std::move(o),
          std::move(v)};
}

std::vector<RuleText> Rules(std::vector<std::string> texts) {
  std::vector<RuleText> out;
  for (size_t i = 0; i < texts.size(); ++i) {
    out.push_back({texts[i], "test rules[" + std::to_string(i) + "]"});
  }
  return out;
}

using Changes = std::vector<DerivedChange>;
DerivedChange Plus(std::string rel, std::string s, std::string o = "") {
  return {'+', std::move(rel), std::move(s), std::move(o)};
}
DerivedChange Minus(std::string rel, std::string s, std::string o = "") {
  return {'-', std::move(rel), std::move(s), std::move(o)};
}

class OfficeTest : public ::testing::Test {
 protected:
  OfficeTest() : ev_(Compile(OfficeRules(), OfficeSchema())) {
    ev_.AddInstance("room_1", "Room");
    ev_.AddInstance("room_2", "Room");
    ev_.AddInstance("desk_1", "OfficeDesk");
    ev_.AddInstance("desk_2", "OfficeDesk");
    ev_.AddInstance("chair_1", "Chair");
    ev_.AddInstance("monitor_1", "Monitor");
    ev_.AddInstance("mug_1", "Mug");
    ev_.AddInstance("alice", "Person");
    for (int i = 0; i < 3; ++i)
      ev_.AddInstance("pc_" + std::to_string(i), "PC");
    ev_.Apply(Add("object_in_room", "desk_1", "room_1"));
    ev_.Apply(Add("object_in_room", "desk_2", "room_2"));
    ev_.Apply(Add("object_in_room", "pc_0", "room_2"));
    ev_.Apply(Add("object_in_room", "pc_1", "room_2"));
    ev_.Apply(Add("object_on_table", "mug_1", "desk_1"));
    ev_.Apply(Add("object_on_table", "monitor_1", "desk_1"));
    ev_.Apply(Add("monitor_on_table", "monitor_1", "desk_1"));
    ev_.Apply(Add("chair_near_table", "chair_1", "desk_1"));
    ev_.Apply(Add("object_near", "mug_1", "monitor_1", 0.3));
    ev_.Apply(Add("object_near", "mug_1", "chair_1", 0.8));
    initial_ = ev_.Commit();
  }
  Evaluator ev_;
  Changes initial_;
};

TEST_F(OfficeTest, InitialModel) {
  EXPECT_TRUE(ev_.Holds("Office", "room_1"));
  EXPECT_TRUE(ev_.Holds("Office", "room_2"));
  EXPECT_FALSE(ev_.Holds("ComputerLab", "room_2"));
  EXPECT_TRUE(ev_.Holds("Workplace", "desk_1"));
  EXPECT_TRUE(ev_.Holds("near_pair", "mug_1", "monitor_1"));
  EXPECT_FALSE(ev_.Holds("near_pair", "mug_1", "chair_1"));
  EXPECT_TRUE(ev_.Holds("in_room", "mug_1", "room_1"));
  EXPECT_TRUE(ev_.Holds("in_room", "monitor_1", "room_1"));
  EXPECT_TRUE(ev_.Holds("free_desk", "desk_1", "room_1"));
  EXPECT_TRUE(ev_.Holds("free_desk", "desk_2", "room_2"));
  std::vector<std::pair<std::string, std::string>> offices = {{"room_1", ""},
                                                              {"room_2", ""}};
  EXPECT_EQ(ev_.Facts("Office"), offices);
  // Initial commit reports everything as added, sorted.
  ASSERT_FALSE(initial_.empty());
  for (const auto& c : initial_) EXPECT_EQ(c.op, '+');
  EXPECT_TRUE(std::is_sorted(
      initial_.begin(), initial_.end(), [](const auto& a, const auto& b) {
        return std::tie(a.op, a.rel, a.subject, a.object) <
               std::tie(b.op, b.rel, b.subject, b.object);
      }));
}

TEST_F(OfficeTest, CountThresholdAndNegationFlip) {
  ev_.AddInstance("pc_x", "PC");
  ev_.Apply(Add("object_in_room", "pc_x", "room_2"));
  Changes c = ev_.Commit();
  EXPECT_EQ(c, (Changes{Plus("ComputerLab", "room_2"),
                        Plus("in_room", "pc_x", "room_2"),
                        Minus("Office", "room_2")}));
  EXPECT_TRUE(ev_.IsA("room_2", "ComputerLab"));
  EXPECT_TRUE(ev_.IsA("room_2", "Room"));
  ev_.Apply(Remove("object_in_room", "pc_x", "room_2"));
  c = ev_.Commit();
  EXPECT_EQ(c,
            (Changes{Plus("Office", "room_2"), Minus("ComputerLab", "room_2"),
                     Minus("in_room", "pc_x", "room_2")}));
}

TEST_F(OfficeTest, RecursionAddsAndRemovesTransitively) {
  ev_.Apply(Add("object_on_table", "pc_2", "monitor_1"));  // stacked
  Changes c = ev_.Commit();
  EXPECT_EQ(c, (Changes{Plus("in_room", "pc_2", "room_1")}));
  ev_.Apply(Remove("object_in_room", "desk_1", "room_1"));
  c = ev_.Commit();
  EXPECT_EQ(c, (Changes{Minus("Office", "room_1"),
                        Minus("free_desk", "desk_1", "room_1"),
                        Minus("in_room", "desk_1", "room_1"),
                        Minus("in_room", "monitor_1", "room_1"),
                        Minus("in_room", "mug_1", "room_1"),
                        Minus("in_room", "pc_2", "room_1")}));
}

TEST_F(OfficeTest, NegationThroughDerivedPredicate) {
  ev_.Apply(Add("person_on", "alice", "chair_1"));
  EXPECT_EQ(ev_.Commit(), (Changes{Plus("occupied", "desk_1"),
                                   Minus("free_desk", "desk_1", "room_1")}));
  ev_.Apply(Remove("person_on", "alice", "chair_1"));
  EXPECT_EQ(ev_.Commit(), (Changes{Plus("free_desk", "desk_1", "room_1"),
                                   Minus("occupied", "desk_1")}));
}

TEST_F(OfficeTest, ValueChangeTouchesOnlyValueRules) {
  ev_.Apply(Change("object_near", "mug_1", "chair_1", 0.4));
  EXPECT_EQ(ev_.Commit(), (Changes{Plus("near_pair", "mug_1", "chair_1")}));
  ev_.Apply(Change("object_near", "mug_1", "chair_1", 0.45));
  EXPECT_TRUE(ev_.Commit().empty());
  ev_.Apply(Change("object_near", "mug_1", "chair_1", 0.5));
  EXPECT_EQ(ev_.Commit(), (Changes{Minus("near_pair", "mug_1", "chair_1")}));
}

TEST_F(OfficeTest, ChangesThatCancelWithinABatchAreNotReported) {
  ev_.Apply(Add("person_on", "alice", "chair_1"));
  ev_.Apply(Remove("person_on", "alice", "chair_1"));
  EXPECT_TRUE(ev_.Commit().empty());
  ev_.Apply(Remove("object_in_room", "desk_2", "room_2"));
  ev_.Apply(Add("object_in_room", "desk_2", "room_2"));
  EXPECT_TRUE(ev_.Commit().empty());
}

TEST_F(OfficeTest, InstanceRemovalWithItsFacts) {
  ev_.RemoveInstance("desk_2");
  ev_.Apply(Remove("object_in_room", "desk_2", "room_2"));
  EXPECT_EQ(ev_.Commit(), (Changes{Minus("Office", "room_2"),
                                   Minus("free_desk", "desk_2", "room_2"),
                                   Minus("in_room", "desk_2", "room_2")}));
  EXPECT_THROW(ev_.RemoveInstance("desk_2"), Error);
}

TEST_F(OfficeTest, MembersAndIsAIncludeDerivedClassesAndTaxonomy) {
  EXPECT_TRUE(ev_.IsA("desk_1", "DeskTable"));
  EXPECT_TRUE(ev_.IsA("desk_1", "Furniture"));
  EXPECT_FALSE(ev_.IsA("desk_1", "Room"));
  EXPECT_TRUE(ev_.IsA("room_1", "Office"));
  EXPECT_EQ(ev_.Members("Office"),
            (std::vector<std::string>{"room_1", "room_2"}));
  EXPECT_EQ(ev_.Members("Workplace"), (std::vector<std::string>{"desk_1"}));
}

TEST_F(OfficeTest, ExplainDerivedFact) {
  Explanation e = ev_.Explain("free_desk", "desk_1", "room_1");
  ASSERT_TRUE(e.holds);
  EXPECT_EQ(e.rule_index, 6);
  EXPECT_EQ(e.rule_location, "office.yaml:106 rules[6]");
  ASSERT_EQ(e.children.size(), 3u);
  EXPECT_EQ(e.children[0].kind, Explanation::Kind::kDerived);  // in_room
  EXPECT_EQ(
      e.children[1].text,
      "desk_1 is a DeskTable (model class OfficeDesk, OfficeDesk: DeskTable)");
  EXPECT_EQ(e.children[2].kind, Explanation::Kind::kNegation);
  EXPECT_EQ(e.children[2].text, "no occupied(desk_1)");
  std::string text = e.ToText();
  EXPECT_NE(text.find("object_in_room(desk_1, room_1)"), std::string::npos)
      << text;
  std::string json = e.ToJson();
  nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["kind"], "derived");
  EXPECT_EQ(j["rule"]["index"], 6);
  EXPECT_EQ(j["bindings"]["d"], "desk_1");
  ASSERT_EQ(j["children"].size(), 3u);
  EXPECT_EQ(j["children"][2]["kind"], "negation");
  EXPECT_EQ(j["children"][0]["children"][0]["kind"], "relation");
  EXPECT_NE(json.find("\"bindings\""), std::string::npos);
  EXPECT_NE(json.find("\"location\":\"office.yaml:106 rules[6]\""),
            std::string::npos)
      << json;

  Explanation near = ev_.Explain("near_pair", "mug_1", "monitor_1");
  ASSERT_TRUE(near.holds);
  ASSERT_EQ(near.children.size(), 3u);
  EXPECT_EQ(std::get<double>(near.children[0].value), 0.3);
  EXPECT_EQ(near.children[1].text, "0.3 < 0.5");
}

TEST_F(OfficeTest, ExplainRecursiveAndAggregate) {
  Explanation e = ev_.Explain("in_room", "mug_1", "room_1");
  ASSERT_TRUE(e.holds);
  EXPECT_EQ(e.rule_index, 4);
  ASSERT_EQ(e.children.size(), 2u);
  EXPECT_TRUE(e.children[1].holds);
  EXPECT_EQ(e.children[1].rule_index, 5);

  ev_.AddInstance("pc_x", "PC");
  ev_.Apply(Add("object_in_room", "pc_x", "room_2"));
  ev_.Commit();
  Explanation lab = ev_.Explain("ComputerLab", "room_2");
  ASSERT_TRUE(lab.holds);
  ASSERT_EQ(lab.children.size(), 2u);
  EXPECT_EQ(lab.children[1].kind, Explanation::Kind::kAggregate);
  EXPECT_EQ(std::get<double>(lab.children[1].value), 3.0);
  EXPECT_EQ(lab.children[1].members,
            (std::vector<std::string>{"pc_0", "pc_1", "pc_x"}));
}

TEST_F(OfficeTest, ExplainFactThatDoesNotHold) {
  Explanation e = ev_.Explain("Workplace", "desk_2");
  EXPECT_FALSE(e.holds);
  ASSERT_EQ(e.children.size(), 1u);
  EXPECT_NE(
      e.children[0].text.find("no binding survives `chair_near_table(c, d)`"),
      std::string::npos)
      << e.children[0].text;
  Explanation b = ev_.Explain("object_in_room", "mug_1", "room_2");
  EXPECT_FALSE(b.holds);
  EXPECT_NE(b.text.find("no such relation fact"), std::string::npos);
  Explanation ok = ev_.Explain("object_in_room", "desk_1", "room_1");
  EXPECT_TRUE(ok.holds);
}

TEST(Evaluator, DerivedClassPropagatesToTaxonomyParents) {
  Schema s;
  s.taxonomy = {{"Room", ""}, {"Office", "Room"}, {"Thing", ""}};
  s.relations = {"in"};
  // Office is derived without a Room(...) guard, so Room atoms see it.
  Evaluator ev(
      Compile(Rules({"Office(r) :- in(d, r), Thing(d).",
                     "big(r, r) :- Room(r), in(a, r), in(b, r), a != b."}),
              s));
  ev.AddInstance("space", "Thing");  // not a Room by model
  ev.AddInstance("t1", "Thing");
  ev.AddInstance("t2", "Thing");
  ev.Apply(Add("in", "t1", "space"));
  ev.Apply(Add("in", "t2", "space"));
  EXPECT_EQ(ev.Commit(),
            (Changes{Plus("Office", "space"), Plus("big", "space", "space")}));
  EXPECT_TRUE(ev.IsA("space", "Room"));
  ev.Apply(Remove("in", "t1", "space"));
  EXPECT_EQ(ev.Commit(), (Changes{Minus("big", "space", "space")}));
  ev.Apply(Remove("in", "t2", "space"));
  EXPECT_EQ(ev.Commit(), (Changes{Minus("Office", "space")}));
  EXPECT_FALSE(ev.IsA("space", "Room"));
}

TEST(Evaluator, MinMaxConstantsAndAnonymous) {
  Schema s;
  s.taxonomy = {{"Obj", ""}};
  s.relations = {"dist", "on"};
  Evaluator ev(Compile(
      Rules({"nearest(a, b) :- dist(a, b, v), m = min(w, z : dist(a, z, w)), v "
             "= m.",
             "farthest(a, b) :- dist(a, b, v), max(w, z : dist(a, z, w)) <= v.",
             "Loose(x) :- Obj(x), not on(x, _).",
             "on_table(x) :- on(x, \"table\").",
             "Crowded(x) :- Obj(x), n = count(y : dist(x, y, w), w < 1), n >= "
             "2."}),
      s));
  for (std::string n : {"a", "b", "c", "table"}) ev.AddInstance(n, "Obj");
  ev.Apply(Add("dist", "a", "b", 0.5));
  ev.Apply(Add("dist", "a", "c", 0.9));
  ev.Apply(Add("on", "b", "table"));
  EXPECT_EQ(
      ev.Commit(),
      (Changes{Plus("Crowded", "a"), Plus("Loose", "a"), Plus("Loose", "c"),
               Plus("Loose", "table"), Plus("farthest", "a", "c"),
               Plus("nearest", "a", "b"), Plus("on_table", "b")}));
  ev.Apply(Change("dist", "a", "c", 0.1));
  EXPECT_EQ(ev.Commit(),
            (Changes{Plus("farthest", "a", "b"), Plus("nearest", "a", "c"),
                     Minus("farthest", "a", "c"), Minus("nearest", "a", "b")}));
  ev.Apply(Change("dist", "a", "b", 1.5));
  EXPECT_EQ(ev.Commit(), (Changes{Minus("Crowded", "a")}));
  ev.Apply(Add("on", "a", "b"));
  EXPECT_EQ(ev.Commit(), (Changes{Minus("Loose", "a")}));
}

TEST(Evaluator, TwoAggregatesInOneRule) {
  Schema s;
  s.taxonomy = {{"Room", ""}, {"Obj", ""}, {"Mug", "Obj"}};
  s.relations = {"in", "dist"};
  // Two mugs and something else in a room, and a room whose farthest thing
  // is closer than 2 m to the door.
  Evaluator ev(
      Compile(Rules({"MugRoom(r) :- Room(r), n = count(x : in(x, r), Mug(x)), "
                     "m = count(y : in(y, r)), n >= 2, n < m.",
                     "tidy(r, d) :- Room(r), dist(d, r), max(v, x : in(x, r), "
                     "dist(d, x, v)) < 2, "
                     "count(x : in(x, r)) >= 1."}),
              s));
  ev.AddInstance("r", "Room");
  ev.AddInstance("door", "Obj");
  ev.AddInstance("m1", "Mug");
  ev.AddInstance("o1", "Obj");
  ev.Apply(Add("in", "m1", "r"));
  ev.Apply(Add("in", "o1", "r"));
  ev.Apply(Add("dist", "door", "r", 0.0));
  ev.Apply(Add("dist", "door", "m1", 1.5));
  EXPECT_EQ(ev.Commit(), (Changes{Plus("tidy", "r", "door")}));  // one mug only
  ev.AddInstance("m2", "Mug");
  ev.Apply(Add("in", "m2", "r"));
  ev.Apply(Add("dist", "door", "m2", 2.5));
  EXPECT_EQ(ev.Commit(),
            (Changes{Plus("MugRoom", "r"), Minus("tidy", "r", "door")}));
  ev.Apply(Change("dist", "door", "m2", 1.0));
  EXPECT_EQ(ev.Commit(), (Changes{Plus("tidy", "r", "door")}));
}

TEST(Evaluator, ValueChangeLeavesRulesWithoutTheValueAlone) {
  Schema s;
  s.taxonomy = {{"Obj", ""}};
  s.relations = {"near"};
  Evaluator ev(Compile(Rules({"linked(a, b) :- near(a, b)."}), s));
  ev.Apply(Add("near", "a", "b", 0.5));
  EXPECT_EQ(ev.Commit(), (Changes{Plus("linked", "a", "b")}));
  ev.Apply(Change("near", "a", "b", 0.7));
  EXPECT_TRUE(ev.Commit().empty());
  EXPECT_TRUE(ev.Holds("near", "a", "b"));
  EXPECT_EQ(std::get<double>(ev.Explain("near", "a", "b").value), 0.7);
}

TEST(Evaluator, CountWithZeroGroupBindsZero) {
  Schema s;
  s.taxonomy = {{"Room", ""}, {"Obj", ""}};
  s.relations = {"in"};
  Evaluator ev(Compile(
      Rules({"Empty(r) :- Room(r), n = count(x : in(x, r)), n = 0."}), s));
  ev.AddInstance("r1", "Room");
  ev.AddInstance("o", "Obj");
  EXPECT_EQ(ev.Commit(), (Changes{Plus("Empty", "r1")}));
  ev.Apply(Add("in", "o", "r1"));
  EXPECT_EQ(ev.Commit(), (Changes{Minus("Empty", "r1")}));
}

TEST(Evaluator, ApplyRejectsBadInputAndLeavesStateUnchanged) {
  Schema s;
  s.taxonomy = {{"Obj", ""}};
  s.relations = {"dist"};
  Evaluator ev(Compile(Rules({"close(a, b) :- dist(a, b, v), v < 1."}), s));
  try {
    ev.Apply(Add("nope", "a", "b"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  }
  try {
    ev.Apply(Add("dist", "a", "b", std::nan("")));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotANumber);
  }
  EXPECT_EQ(ev.num_base_facts(), 0u);
  try {
    ev.AddInstance("x", "Unknown");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnknownClass);
  }
  ev.AddInstance("x", "Obj");
  try {
    ev.AddInstance("x", "Obj");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDuplicateName);
  }
  EXPECT_TRUE(ev.Commit().empty());
}

TEST(Evaluator, LabelsCompareAsStrings) {
  Schema s;
  s.taxonomy = {{"Obj", ""}};
  s.relations = {"rcc"};
  Evaluator ev(
      Compile(Rules({"touching(a, b) :- rcc(a, b, l), l = \"EC\"."}), s));
  ev.Apply(Add("rcc", "a", "b", std::string("EC")));
  ev.Apply(Add("rcc", "a", "c", std::string("DC")));
  EXPECT_EQ(ev.Commit(), (Changes{Plus("touching", "a", "b")}));
  ev.Apply(Change("rcc", "a", "c", std::string("EC")));
  EXPECT_EQ(ev.Commit(), (Changes{Plus("touching", "a", "c")}));
}

}  // namespace
}  // namespace semap::rules

// SPDX-License-Identifier: Apache-2.0
// Compile(): one test per error kind (code, location and message), the
// accessors, stratification and DependsOn.
#include "rules/program.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace semap::rules {
namespace {

using ::testing::HasSubstr;

Schema TestSchema() {
  Schema s;
  s.taxonomy = {{"Object", ""},         {"Table", "Object"},
                {"DeskTable", "Table"}, {"PC", "Object"},
                {"Room", ""},           {"Office", "Room"},
                {"ComputerLab", "Room"}};
  s.relations = {"object_in_room", "object_near", "on"};
  return s;
}

std::vector<RuleText> Rules(std::vector<std::string> texts) {
  std::vector<RuleText> out;
  for (size_t i = 0; i < texts.size(); ++i) {
    out.push_back({texts[i], "scene.yaml:" + std::to_string(10 + i) +
                                 " rules[" + std::to_string(i) + "]"});
  }
  return out;
}

// Compiles and returns the error; fails the test if none is thrown.
ErrorInfo CompileError(std::vector<std::string> texts,
                       Schema schema = TestSchema()) {
  try {
    Compile(Rules(std::move(texts)), schema);
  } catch (const Error& e) {
    return e.info();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(Compile, SyntaxErrorNamesColumnAndRule) {
  ErrorInfo e = CompileError(
      {"Office(r) :- Room(r), object_in_room(d, r", "x(a) :- on(a, b)."});
  EXPECT_EQ(e.code, ErrorCode::kParse);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("column 42: expected ')' or ','"));
  EXPECT_THAT(e.message,
              HasSubstr("`Office(r) :- Room(r), object_in_room(d, r`"));
}

TEST(Compile, SyntaxErrorMissingImplies) {
  ErrorInfo e = CompileError({"Office(r) Room(r)"});
  EXPECT_EQ(e.code, ErrorCode::kParse);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(
      e.message,
      HasSubstr("column 11: expected ':-' after the head, found 'Room'"));
}

TEST(Compile, SyntaxErrorCapitalVariable) {
  ErrorInfo e = CompileError({"Office(R) :- Room(R)."});
  EXPECT_EQ(e.code, ErrorCode::kParse);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message,
              HasSubstr("variable 'R' must start with a lower-case letter"));
}

TEST(Compile, UnsafeHeadVariable) {
  ErrorInfo e = CompileError(
      {"ok(r) :- Room(r).", "pair(a, b) :- Room(a), not on(a, b)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:11 rules[1]");
  EXPECT_THAT(e.message,
              HasSubstr("column 9: unsafe variable `b` in the head"));
}

TEST(Compile, UnsafeNegatedVariable) {
  ErrorInfo e = CompileError({"Lonely(a) :- PC(a), not on(a, b)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("unsafe variable `b` in `not on(a, b)`"));
}

TEST(Compile, UnsafeComparisonVariable) {
  ErrorInfo e = CompileError({"Close(a) :- PC(a), v < 0.5."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("unsafe variable `v` in `v < 0.5`"));
}

TEST(Compile, HeadBoundOnlyToAValue) {
  ErrorInfo e = CompileError({"far(a, v) :- object_near(a, b, v)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message,
              HasSubstr("head variable `v` is bound only to a value"));
}

TEST(Compile, HeadThatIsASpecName) {
  ErrorInfo e = CompileError({"on(a, b) :- object_in_room(a, b)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("head `on` is a relation spec"));
}

TEST(Compile, HeadArity) {
  ErrorInfo e = CompileError({"tri(a, b, c) :- on(a, b), on(b, c)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("head `tri` has 3 arguments"));
}

TEST(Compile, ArityMismatches) {
  ErrorInfo e = CompileError({"x(a, b) :- on(a, b).", "x(a) :- PC(a)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:11 rules[1]");
  EXPECT_THAT(
      e.message,
      HasSubstr(
          "head `x` has 1 arguments but scene.yaml:10 rules[0] gives it 2"));
  e = CompileError({"x(a) :- Room(a, b)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message,
              HasSubstr("`Room` is a class and takes one argument, not 2"));
  e = CompileError({"x(a, b) :- on(a, b).", "y(a) :- x(a, b, v)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:11 rules[1]");
  EXPECT_THAT(e.message, HasSubstr("derived relation `x` has no value"));
  e = CompileError({"y(a) :- on(a)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("relation `on` takes two arguments"));
}

TEST(Compile, UnknownPredicate) {
  ErrorInfo e = CompileError({"Office(r) :- Room(r), Kitchenette(r)."});
  EXPECT_EQ(e.code, ErrorCode::kUnknownClass);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("column 23: unknown class `Kitchenette`"));
  e = CompileError({"Office(r) :- Room(r), contains(r, x)."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("unknown relation `contains`"));
}

TEST(Compile, CycleThroughNegationNamesEveryRule) {
  ErrorInfo e =
      CompileError({"a(x, y) :- on(x, y), not b(x, y).", "c(x, y) :- a(x, y).",
                    "b(x, y) :- c(x, y).", "d(x, y) :- on(x, y)."});
  EXPECT_EQ(e.code, ErrorCode::kCycle);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("cycle through negation at `not b(x, y)`"));
  EXPECT_THAT(e.message, HasSubstr("scene.yaml:10 rules[0]"));
  EXPECT_THAT(e.message, HasSubstr("scene.yaml:11 rules[1]"));
  EXPECT_THAT(e.message, HasSubstr("scene.yaml:12 rules[2]"));
  EXPECT_THAT(e.message, ::testing::Not(HasSubstr("rules[3]")));
}

TEST(Compile, CycleThroughAggregate) {
  ErrorInfo e = CompileError(
      {"Busy(r) :- Room(r), count(x : object_in_room(x, r), Busy(x)) >= 1."});
  EXPECT_EQ(e.code, ErrorCode::kCycle);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("cycle through an aggregate"));
}

TEST(Compile, UnsupportedNegationInAggregate) {
  ErrorInfo e = CompileError(
      {"Busy(r) :- Room(r), count(x : object_in_room(x, r), not PC(x)) >= 1."});
  EXPECT_EQ(e.code, ErrorCode::kUnsupported);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("negation inside an aggregate body"));
}

TEST(Compile, AggregateGroupVariableMustBeBoundOutside) {
  ErrorInfo e = CompileError(
      {"Busy(y) :- PC(y), count(x : object_in_room(x, r)) >= 1, r != y."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, ::testing::AnyOf(HasSubstr("group variable `r`"),
                                          HasSubstr("unsafe")));
  e = CompileError(
      {"Busy(r) :- Room(r), count(x : object_in_room(x, r), w > 1) >= 1."});
  EXPECT_EQ(e.code, ErrorCode::kBadValue);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message, HasSubstr("unsafe variable `w` in `w > 1`"));
}

TEST(Compile, TaxonomyErrors) {
  Schema s = TestSchema();
  s.taxonomy["Lab"] = "Nowhere";
  ErrorInfo e = CompileError({"x(a) :- PC(a)."}, s);
  EXPECT_EQ(e.code, ErrorCode::kUnknownClass);
  EXPECT_EQ(e.location, "taxonomy");
  s = TestSchema();
  s.taxonomy["A"] = "B";
  s.taxonomy["B"] = "A";
  e = CompileError({"x(a) :- PC(a)."}, s);
  EXPECT_EQ(e.code, ErrorCode::kCycle);
  EXPECT_EQ(e.location, "taxonomy");
}

TEST(Compile, DesignExamplesStratifyWithTheOfficeTaxonomy) {
  // Office and ComputerLab are both Rooms; their rules require Room(r), so a
  // derived Office does not feed Room atoms and `not ComputerLab` is legal.
  Program p =
      Compile(Rules({
                  "Office(r) :- Room(r), object_in_room(d, r), DeskTable(d), "
                  "not ComputerLab(r).",
                  "ComputerLab(r) :- Room(r), count(p : object_in_room(p, r), "
                  "PC(p)) >= 3.",
                  "near_pair(a, b) :- object_near(a, b, v), v < 0.5, a != b.",
                  "in_room(x, r) :- on(x, t), in_room(t, r).  % recursion",
                  "in_room(x, r) :- object_in_room(x, r)",
              }),
              TestSchema());
  EXPECT_EQ(p.num_rules(), 5);
  EXPECT_EQ(p.derived_classes(),
            (std::vector<std::string>{"ComputerLab", "Office"}));
  EXPECT_EQ(p.derived_relations(),
            (std::vector<std::string>{"in_room", "near_pair"}));
  EXPECT_EQ(p.relations_used(),
            (std::vector<std::string>{"object_in_room", "object_near", "on"}));
  EXPECT_TRUE(p.IsDerived("Office"));
  EXPECT_FALSE(p.IsDerived("Room"));
  EXPECT_EQ(p.rule_location(1), "scene.yaml:11 rules[1]");
  // ComputerLab before Office; the two in_room rules share a recursive stratum.
  auto strata = p.strata();
  int lab = -1, office = -1, rec = -1;
  for (size_t i = 0; i < strata.size(); ++i) {
    for (int r : strata[i]) {
      if (r == 1) lab = static_cast<int>(i);
      if (r == 0) office = static_cast<int>(i);
      if (r == 3) rec = static_cast<int>(i);
    }
  }
  EXPECT_LT(lab, office);
  ASSERT_GE(rec, 0);
  EXPECT_EQ(strata[rec], (std::vector<int>{3, 4}));
  EXPECT_TRUE(p.stratum_is_recursive(rec));
  bool neg = false;
  EXPECT_TRUE(p.DependsOn("Office", "object_in_room", &neg));
  EXPECT_TRUE(neg);  // also through `not ComputerLab` -> count(...)
  EXPECT_TRUE(p.DependsOn("Office", "PC", &neg));
  EXPECT_TRUE(neg);
  EXPECT_TRUE(p.DependsOn("near_pair", "object_near", &neg));
  EXPECT_FALSE(neg);
  EXPECT_FALSE(p.DependsOn("near_pair", "on", &neg));
  EXPECT_TRUE(p.DependsOn("in_room", "on", &neg));
  EXPECT_FALSE(neg);
  std::map<std::string, bool> deps = p.Dependencies("Office");
  EXPECT_EQ(deps, (std::map<std::string, bool>{
                      {"ComputerLab", true},
                      {"DeskTable", false},
                      {"PC", true},
                      {"Room", true},  // also through not ComputerLab(r)
                      {"object_in_room", true}}));
  EXPECT_TRUE(p.Dependencies("Room").empty());
}

// Mangled rules (characters dropped, duplicated or replaced) either compile
// or throw semap::Error with the rule's location; nothing else escapes.
TEST(Compile, MangledRulesFailCleanly) {
  const std::vector<std::string> good = {
      "Office(r) :- Room(r), object_in_room(d, r), DeskTable(d), not "
      "ComputerLab(r).",
      "ComputerLab(r) :- Room(r), count(p : object_in_room(p, r), PC(p)) >= 3.",
      "near(a, b) :- object_near(a, b, v), v < 0.5, a != b, m = min(w, z : "
      "object_near(a, z, w)), v = m.",
      "x(a, b) :- on(a, \"desk_1\"), on(b, _), not on(a, b)."};
  const std::string alphabet = "(),:-._\"%=<>!notcuamxinrv0123456789 ";
  std::mt19937 rng(7);
  int errors = 0, compiled = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = good[trial % good.size()];
    int edits = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < edits && !t.empty(); ++k) {
      size_t at = rng() % t.size();
      switch (rng() % 3) {
        case 0:
          t.erase(at, 1);
          break;
        case 1:
          t.insert(at, 1, t[at]);
          break;
        default:
          t[at] = alphabet[rng() % alphabet.size()];
          break;
      }
    }
    try {
      Compile(Rules({t}), TestSchema());
      ++compiled;
    } catch (const Error& e) {
      EXPECT_EQ(e.info().location, "scene.yaml:10 rules[0]") << t;
      EXPECT_FALSE(e.info().message.empty());
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);
  EXPECT_GT(compiled, 10);
}

TEST(Compile, MessagesQuoteTheRuleWithoutComments) {
  ErrorInfo e = CompileError(
      {"% offices\nOffice(r) :- Room(r), Kitchenette(r).  % no such class"});
  EXPECT_EQ(e.code, ErrorCode::kUnknownClass);
  EXPECT_EQ(e.location, "scene.yaml:10 rules[0]");
  EXPECT_THAT(e.message,
              HasSubstr("in rule `Office(r) :- Room(r), Kitchenette(r).`"));
}

TEST(Compile, AcceptsCommentsConstantsAndOptionalDot) {
  Program p =
      Compile(Rules({"% a whole-line comment\nat_desk(x) :- on(x, \"desk_1\")",
                     "Far(x) :- PC(x), object_near(x, _, v), v >= 2.5e0."}),
              TestSchema());
  EXPECT_EQ(p.derived_classes(), (std::vector<std::string>{"Far", "at_desk"}));
}

}  // namespace
}  // namespace semap::rules

// SPDX-License-Identifier: Apache-2.0
// Tests of Taxonomy: IsA (reflexive, transitive, across implicit classes),
// duplicate and cycle rejection with the taxonomy unchanged, Subclasses, and a
// randomized comparison of IsA with walking the parent chain.
#include "core/world/taxonomy.h"

#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/common/builders.h"

namespace semap {
namespace {

using test::Named;

std::string Dump(const Taxonomy& t) {
  std::ostringstream os;
  for (const std::string& c : t.classes()) {
    os << c << " < " << t.parent(c).value_or("-") << " "
       << (t.is_declared(c) ? "declared" : "implicit") << "\n";
  }
  return os.str();
}

TEST(Taxonomy, IsAIsReflexiveAndTransitive) {
  Taxonomy t;
  ASSERT_TRUE(t.AddClass("Object"));
  ASSERT_TRUE(t.AddClass("Furniture", "Object"));
  ASSERT_TRUE(t.AddClass("Table", "Furniture"));
  ASSERT_TRUE(t.AddClass("DeskTable", "Table"));
  ASSERT_TRUE(t.AddClass("Container", "Object"));
  ASSERT_TRUE(t.AddClass("Mug", "Container"));
  EXPECT_TRUE(t.IsA("Mug", "Mug"));
  EXPECT_TRUE(t.IsA("Mug", "Container"));
  EXPECT_TRUE(t.IsA("Mug", "Object"));
  EXPECT_TRUE(t.IsA("DeskTable", "Furniture"));
  EXPECT_FALSE(t.IsA("Mug", "Table"));
  EXPECT_FALSE(t.IsA("Object", "Mug"));
  EXPECT_FALSE(t.IsA("Mug", "Unknown"));
  EXPECT_FALSE(t.IsA("Unknown", "Unknown"));
  EXPECT_TRUE(t.Contains("Table"));
  EXPECT_FALSE(t.Contains("Chair"));
  EXPECT_EQ(t.Subclasses("Object"),
            (std::vector<std::string>{"Furniture", "Table", "DeskTable",
                                      "Container", "Mug"}));
  EXPECT_EQ(t.Subclasses("Mug"), std::vector<std::string>{});
  EXPECT_EQ(t.parent("Mug"), "Container");
  EXPECT_EQ(t.parent("Object"), std::nullopt);
  // Queries after further additions see them.
  ASSERT_TRUE(t.AddClass("Cup", "Container"));
  EXPECT_TRUE(t.IsA("Cup", "Object"));
  EXPECT_TRUE(t.IsA(*t.Find("Cup"), *t.Find("Container")));
}

TEST(Taxonomy, ImplicitParentsCanBeDeclaredLater) {
  Taxonomy t;
  ASSERT_TRUE(t.AddClass("Mug", "Container"));  // Container implied
  EXPECT_FALSE(t.is_declared("Container"));
  EXPECT_FALSE(t.IsA("Mug", "Object"));
  ASSERT_TRUE(t.AddClass("Container", "Object"));
  EXPECT_TRUE(t.is_declared("Container"));
  EXPECT_TRUE(t.IsA("Mug", "Object"));
  // EnsureClass adds implicit roots (what the World does for model classes).
  const int robot = t.EnsureClass("Robot");
  EXPECT_EQ(t.EnsureClass("Robot"), robot);
  ASSERT_TRUE(t.AddClass("Robot", "Object"));
  EXPECT_TRUE(t.IsA("Robot", "Object"));
}

TEST(Taxonomy, RedeclaringWithSameParentIsANoOp) {
  Taxonomy t;
  ASSERT_TRUE(t.AddClass("Table", "Furniture"));
  const std::string before = Dump(t);
  ASSERT_TRUE(t.AddClass("Table", "Furniture"));
  EXPECT_EQ(Dump(t), before);
}

TEST(Taxonomy, DuplicateWithDifferentParentIsRejectedAndUnchanged) {
  Taxonomy t;
  ASSERT_TRUE(t.AddClass("Object"));
  ASSERT_TRUE(t.AddClass("Table", "Furniture"));
  const std::string before = Dump(t);
  auto e = t.AddClass("Table", "Object");
  ASSERT_FALSE(e);
  EXPECT_EQ(e.errors().front().code, ErrorCode::kDuplicateName);
  EXPECT_NE(e.errors().front().message.find("parent \"Furniture\""),
            std::string::npos);
  auto root = t.AddClass("Object", "Thing");
  ASSERT_FALSE(root);
  EXPECT_EQ(root.errors().front().code, ErrorCode::kDuplicateName);
  EXPECT_EQ(Dump(t), before);  // "Thing" was not added either
  auto empty = t.AddClass("");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.errors().front().code, ErrorCode::kBadValue);
}

TEST(Taxonomy, CyclesAreRejectedAndUnchanged) {
  Taxonomy t;
  ASSERT_TRUE(t.AddClass("A", "B"));  // B implicit
  ASSERT_TRUE(t.AddClass("C", "A"));
  const std::string before = Dump(t);
  auto self = t.AddClass("D", "D");
  ASSERT_FALSE(self);
  EXPECT_EQ(self.errors().front().code, ErrorCode::kCycle);
  auto loop = t.AddClass("B", "C");  // C < A < B
  ASSERT_FALSE(loop);
  EXPECT_EQ(loop.errors().front().code, ErrorCode::kCycle);
  EXPECT_NE(loop.errors().front().message.find("\"C\" is a subclass of \"B\""),
            std::string::npos);
  EXPECT_EQ(Dump(t), before);
  EXPECT_TRUE(t.IsA("C", "B"));
}

TEST(Taxonomy, RandomizedIsAMatchesParentWalk) {
  for (uint32_t seed : {5u, 6u, 7u}) {
    SCOPED_TRACE(Named("seed ", seed));
    std::mt19937 rng(seed);
    Taxonomy t;
    for (int i = 0; i < 300; ++i) {
      const std::string name = Named("C", i);
      if (i == 0 || std::uniform_int_distribution<int>(0, 9)(rng) == 0) {
        ASSERT_TRUE(t.AddClass(name));
      } else {
        const int p = std::uniform_int_distribution<int>(0, i - 1)(rng);
        ASSERT_TRUE(t.AddClass(name, Named("C", p)));
      }
      if (i % 37 == 0) (void)t.IsA(name, "C0");  // rebuild mid-way
    }
    auto walk = [&](const std::string& c, const std::string& a) {
      for (std::optional<std::string> x = c; x; x = t.parent(*x)) {
        if (*x == a) return true;
      }
      return false;
    };
    for (int k = 0; k < 3000; ++k) {
      const std::string c =
          Named("C", std::uniform_int_distribution<int>(0, 299)(rng));
      const std::string a =
          Named("C", std::uniform_int_distribution<int>(0, 299)(rng));
      ASSERT_EQ(t.IsA(c, a), walk(c, a)) << c << " isa " << a;
    }
  }
}

}  // namespace
}  // namespace semap

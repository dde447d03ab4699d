// SPDX-License-Identifier: Apache-2.0
// MarkerBook (dds/markers.h): the full set, and deltas that name exactly the
// instances that moved, appeared or went away and the fact lines that moved.
#include "dds/markers.h"

#include <gtest/gtest.h>

#include <map>

#include "core/frames/frame_tree.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "tests/common/builders.h"

namespace semap::dds {
namespace {

World TableAndMug() {
  const std::string text = test::kTableMugCabinetYaml + R"(instances:
  - {name: table, model: table, pose: {xyz: [2, 1, 0], rpy: [0, 0, 0]}}
  - {name: mug, model: mug, pose: {xyz: [2.2, 1.1, 0.75], rpy: [0, 0, 0]}}
)";
  return BuildWorld(LoadSceneString(text, ".", "scene.yaml"));
}

std::map<std::string, MarkerValue> ByText(const std::vector<MarkerValue>& ms,
                                          const char* ns) {
  std::map<std::string, MarkerValue> out;
  for (const MarkerValue& m : ms) {
    if (m.ns == ns) out[m.text] = m;
  }
  return out;
}

ChangeLine Fact(char op, const std::string& rel, const std::string& s,
                const std::string& o) {
  ChangeLine line;
  line.op = op;
  line.rel = rel;
  line.subject = s;
  line.object = o;
  return line;
}

TEST(MarkerBook, FullSetHasABoxPerInstanceAlongItsAxes) {
  World world = TableAndMug();
  MarkerBook book({});
  const auto boxes = ByText(book.Full(world), kInstanceNamespace);
  ASSERT_EQ(boxes.size(), 2u);
  const MarkerValue& table = boxes.at("table");
  EXPECT_EQ(table.type, kMarkerCube);
  EXPECT_EQ(table.action, kMarkerAdd);
  EXPECT_TRUE(table.position.isApprox(Vec3(2, 1, 0.375), 1e-12));
  EXPECT_TRUE(table.scale.isApprox(Vec3(1.0, 0.8, 0.75), 1e-12));
  EXPECT_NE(table.id, boxes.at("mug").id);
  EXPECT_TRUE(book.Delta(world).empty());
}

TEST(MarkerBook, DeltaNamesWhatMovedAppearedOrWentAway) {
  World world = TableAndMug();
  MarkerBook book({});
  const auto first = ByText(book.Full(world), kInstanceNamespace);
  const InstanceId mug = *world.FindInstance("mug");
  ASSERT_TRUE(world.SetWorldPose(mug, test::Translation(3, 1, 0.75)).has_value());
  std::vector<MarkerValue> delta = book.Delta(world);
  ASSERT_EQ(delta.size(), 1u);
  EXPECT_EQ(delta[0].text, "mug");
  EXPECT_EQ(delta[0].id, first.at("mug").id);
  EXPECT_NEAR(delta[0].position.x(), 3.0, 1e-12);

  ASSERT_TRUE(world.RemoveInstance(*world.FindInstance("table")).has_value());
  const ModelId mug_model = *world.FindModel("mug");
  ASSERT_TRUE(world.AddInstance("mug_2", mug_model, world.frame_tree().root(),
                                test::Translation(0, 0, 0))
                  .has_value());
  delta = book.Delta(world);
  ASSERT_EQ(delta.size(), 2u);
  const MarkerValue* gone = nullptr;
  const MarkerValue* added = nullptr;
  for (const MarkerValue& m : delta) {
    (m.action == kMarkerDelete ? gone : added) = &m;
  }
  ASSERT_NE(gone, nullptr);
  ASSERT_NE(added, nullptr);
  EXPECT_EQ(gone->id, first.at("table").id);
  EXPECT_EQ(added->text, "mug_2");
  EXPECT_NE(added->id, first.at("table").id);  // ids are not reused
  EXPECT_NE(added->id, first.at("mug").id);
  EXPECT_TRUE(book.Delta(world).empty());
}

TEST(MarkerBook, FactLinesFollowTheFactsAndTheirEndpoints) {
  World world = TableAndMug();
  MarkerBook book({"on"});
  book.Note({Fact('+', "on", "mug", "table"), Fact('+', "near", "mug", "table")});
  const auto lines = ByText(book.Full(world), kFactNamespace);
  ASSERT_EQ(lines.size(), 1u);
  const MarkerValue& on = lines.at("on");
  EXPECT_EQ(on.type, kMarkerLineList);
  ASSERT_EQ(on.points.size(), 2u);  // mug centre to table centre
  EXPECT_TRUE(on.points[1].isApprox(Vec3(2, 1, 0.375), 1e-12));

  // The table moves: the line is re-sent with its new end.
  ASSERT_TRUE(world
                  .SetWorldPose(*world.FindInstance("table"),
                                test::Translation(5, 1, 0))
                  .has_value());
  auto delta = ByText(book.Delta(world), kFactNamespace);
  ASSERT_EQ(delta.count("on"), 1u);
  EXPECT_NEAR(delta.at("on").points[1].x(), 5.0, 1e-12);

  // A fact of a spec that is not drawn changes nothing; the drawn one
  // ending empties the line.
  book.Note({Fact('-', "near", "mug", "table")});
  EXPECT_TRUE(book.Delta(world).empty());
  book.Note({Fact('-', "on", "mug", "table")});
  delta = ByText(book.Delta(world), kFactNamespace);
  ASSERT_EQ(delta.count("on"), 1u);
  EXPECT_TRUE(delta.at("on").points.empty());
}

TEST(MarkerBook, ClassColoursAreStableAndDiffer) {
  EXPECT_EQ(ClassColour("Mug"), ClassColour("Mug"));
  int distinct = 0;
  for (const char* c : {"Table", "Chair", "Monitor", "Laptop", "Shelf"}) {
    distinct += ClassColour(c) != ClassColour("Mug") ? 1 : 0;
  }
  EXPECT_GE(distinct, 3);
}

}  // namespace
}  // namespace semap::dds

// SPDX-License-Identifier: Apache-2.0
// The update stream reader: every update kind, batch grouping by `commit`,
// and errors that name the line and the element.
#include "incremental/update_batch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace semap::incremental {
namespace {

using ::testing::HasSubstr;

TEST(UpdateStream, ParsesEveryUpdateKind) {
  const std::string text =
      R"({"pose": {"frame": "mug3", "xyz": [1, 2, 3], "quat": [0, 0, 0, 1]}, "t": 0.5}
{"pose": {"frame": "mug3", "xyz": [1, 2, 3], "rpy": [0, 0, 1.5]}}
{"joints": {"instance": "kuka", "positions": {"joint_1": 0.3}}}
{"add": {"name": "mug9", "model": "mug", "parent": "desk", "pose": {"xyz": [0, 0, 1]}, "joints": {"lid": 0.1}}}
{"remove": "mug9"}
{"reparent": {"frame": "mug3", "parent": "desk2", "keep": "relative"}}

{"reparent": {"frame": "mug3", "parent": "desk2"}}
{"add_relation": {"name": "near", "test": "within_range", "range": 1.5, "subject": {"class": "Chair"}, "object": {"names": ["table1"], "geometry": "hull2d"}, "hysteresis": {"enter": 0.1, "exit": 0.2}, "threshold": 0.05}}
{"remove_relation": "near"}
)";
  auto batches = ParseUpdateStream(text);
  ASSERT_TRUE(batches.has_value()) << batches.errors().front().ToString();
  ASSERT_EQ(batches->size(), 9u);
  const auto& b = *batches;
  const auto& pose = std::get<PoseUpdate>(b[0].updates[0].op);
  EXPECT_EQ(pose.frame, "mug3");
  EXPECT_EQ(pose.pose.xyz[2], 3.0);
  ASSERT_TRUE(pose.pose.quat.has_value());
  EXPECT_EQ(b[0].updates[0].line, 1);
  EXPECT_EQ(*b[0].updates[0].t, 0.5);
  EXPECT_TRUE(std::get<PoseUpdate>(b[1].updates[0].op).pose.rpy.has_value());
  EXPECT_EQ(std::get<JointsUpdate>(b[2].updates[0].op).positions.at("joint_1"),
            0.3);
  const auto& add = std::get<AddUpdate>(b[3].updates[0].op);
  EXPECT_EQ(add.parent, "desk");
  EXPECT_EQ(add.joints.at("lid"), 0.1);
  EXPECT_EQ(std::get<RemoveUpdate>(b[4].updates[0].op).name, "mug9");
  EXPECT_EQ(std::get<ReparentUpdate>(b[5].updates[0].op).keep,
            KeepPose::kRelative);
  EXPECT_EQ(std::get<ReparentUpdate>(b[6].updates[0].op).keep,
            KeepPose::kWorld);
  EXPECT_EQ(b[6].updates[0].line, 8);  // the blank line counts
  const auto& rel = std::get<AddRelationUpdate>(b[7].updates[0].op).spec;
  EXPECT_EQ(rel.name, "near");
  EXPECT_EQ(*rel.range, 1.5);
  EXPECT_EQ(rel.subject.class_name, "Chair");
  EXPECT_EQ(rel.object.names, std::vector<std::string>{"table1"});
  EXPECT_EQ(*rel.object.geometry, GeometryKind::kHull2d);
  EXPECT_EQ(*rel.hysteresis_enter, 0.1);
  EXPECT_EQ(*rel.hysteresis_exit, 0.2);
  EXPECT_EQ(*rel.threshold, 0.05);
  EXPECT_EQ(std::get<RemoveRelationUpdate>(b[8].updates[0].op).name, "near");
}

TEST(UpdateStream, CommitGroupsLinesIntoBatches) {
  const std::string text =
      R"({"pose": {"frame": "a", "xyz": [1, 0, 0]}}
{"pose": {"frame": "b", "xyz": [2, 0, 0]}, "commit": true}
{"remove": "c"}
{"commit": true}
{"commit": true}
)";
  auto batches = ParseUpdateStream(text);
  ASSERT_TRUE(batches.has_value()) << batches.errors().front().ToString();
  ASSERT_EQ(batches->size(), 3u);
  EXPECT_EQ((*batches)[0].size(), 2u);
  EXPECT_EQ((*batches)[1].size(), 1u);
  EXPECT_TRUE((*batches)[2].empty());
}

TEST(UpdateStream, UnclosedCommitBatchIsAnError) {
  auto batches = ParseUpdateStream(
      "{\"remove\": \"a\", \"commit\": true}\n{\"remove\": \"b\"}\n");
  ASSERT_FALSE(batches.has_value());
  EXPECT_EQ(batches.errors().front().code, ErrorCode::kParse);
  EXPECT_THAT(batches.errors().front().ToString(),
              HasSubstr("update line 2"));
}

TEST(UpdateStream, ErrorsNameTheLineAndTheElement) {
  const std::string text =
      R"({"pose": {"frame": "a", "xyz": [1, 0]}}
not json
{"pose": {"frame": "a", "xyz": [1, 0, 0], "quat": [0, 0, 0, 1], "rpy": [0, 0, 0]}}
{"jionts": {}}
{"remove": "a", "add": {"name": "b", "model": "m"}}
{"add": {"name": "b"}}
{"add_relation": {"name": "r", "test": "within_range", "subject": {"class": "A"}, "object": {"class": "B"}}}
{"add_relation": {"name": "r", "test": "on", "range": 1, "subject": {"class": "A", "names": ["x"]}, "object": {"class": "B", "geometry": "blob"}}}
{"reparent": {"frame": "a", "parent": "b", "keep": "sideways"}}
{"pose": {"frame": "a", "xyz": ["1", 0, 0]}, "t": "now"}
[1, 2]
)";
  auto batches = ParseUpdateStream(text);
  ASSERT_FALSE(batches.has_value());
  std::string all;
  for (const auto& e : batches.errors()) all += e.ToString() + "\n";
  EXPECT_THAT(all, HasSubstr("update line 1, pose.xyz: expected an array of 3"));
  EXPECT_THAT(all, HasSubstr("update line 2: not valid JSON"));
  EXPECT_THAT(all, HasSubstr("update line 3, pose: give `quat` or `rpy`"));
  EXPECT_THAT(all, HasSubstr("update line 4, jionts: unknown key"));
  EXPECT_THAT(all, HasSubstr("update line 5, remove: a line holds one update"));
  EXPECT_THAT(all, HasSubstr("update line 6, add: missing required key "
                             "\"model\""));
  EXPECT_THAT(all, HasSubstr("update line 7, add_relation: test "
                             "\"within_range\" requires `range`"));
  EXPECT_THAT(all, HasSubstr("update line 8, add_relation.range: test \"on\" "
                             "takes no `range`"));
  EXPECT_THAT(all, HasSubstr("update line 8, add_relation.subject: give "
                             "exactly one of `class` or `names`"));
  EXPECT_THAT(all, HasSubstr("update line 8, add_relation.object.geometry: "
                             "unknown geometry kind \"blob\""));
  EXPECT_THAT(all, HasSubstr("update line 9, reparent.keep: expected one of "
                             "world, relative"));
  EXPECT_THAT(all, HasSubstr("update line 10, pose.xyz[0]: expected a "
                             "number"));
  EXPECT_THAT(all, HasSubstr("update line 10, t: expected a number"));
  EXPECT_THAT(all, HasSubstr("update line 11: expected one JSON object"));
}

TEST(UpdateStreamReader, EveryLineModeRefusesCommit) {
  UpdateStreamReader reader(BatchGrouping::kEveryLine);
  auto a = reader.ReadLine(R"({"remove": "a"})");
  ASSERT_TRUE(a.has_value());
  ASSERT_TRUE(a->has_value());
  EXPECT_EQ((*a)->size(), 1u);
  auto b = reader.ReadLine(R"({"remove": "a", "commit": true})");
  ASSERT_FALSE(b.has_value());
  EXPECT_THAT(b.errors().front().ToString(), HasSubstr("update line 2"));
  EXPECT_TRUE(reader.Finish().has_value());
}

TEST(UpdateBatch, BuildersKeepOrderAndValues) {
  UpdateBatch b;
  Transform X = MakeTransformRpy(Vec3(1, 2, 3), {0.0, 0.0, 0.5});
  b.Pose("mug", X).Remove("x").Reparent("a", "b", KeepPose::kRelative);
  ASSERT_EQ(b.size(), 3u);
  const auto& p = std::get<PoseUpdate>(b.updates[0].op).pose;
  EXPECT_EQ(p.xyz[1], 2.0);
  ASSERT_TRUE(p.quat.has_value());
  EXPECT_NEAR((*p.quat)[2], std::sin(0.25), 1e-12);
  EXPECT_EQ(b.updates[0].line, 0);
}

TEST(ParseRelationJson, ReadsARelation) {
  auto r = ParseRelationJson(
      R"({"name": "on1", "test": "on", "gap": 0.05, "bind": true, "hysteresis": 0.01, "subject": {"class": "Mug"}, "object": {"class": "Table"}})",
      "here");
  ASSERT_TRUE(r.has_value()) << r.errors().front().ToString();
  EXPECT_EQ(*r->gap, 0.05);
  EXPECT_TRUE(*r->bind);
  EXPECT_EQ(*r->hysteresis_exit, 0.01);
}

}  // namespace
}  // namespace semap::incremental

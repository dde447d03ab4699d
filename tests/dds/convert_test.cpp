// SPDX-License-Identifier: Apache-2.0
// In-process tests of dds/convert.cpp: samples built here as plain structs
// (no participant, no traffic) become UpdateBatch values, and change lines
// become samples and back. Covers tf parent matching and leading '/', bare
// and `instance/joint` joint names, ambiguous and unknown names, name and
// position count mismatches, and unknown ObjectCommand ops.
#include "dds/convert_internal.h"

#include <string>
#include <variant>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "tests/common/builders.h"
#include "tests/common/expect_error.h"

namespace semap::dds::internal {
namespace {

using incremental::JointsUpdate;
using incremental::PoseUpdate;
using incremental::UpdateBatch;
using ::testing::ElementsAre;
using ::testing::Pair;

// The table, mug and cabinet of kTableMugCabinetYaml (the cabinet has the
// only "slide") and two arms, each with a movable "shoulder", so that the
// bare name is ambiguous.
const std::string kScene = test::kTableMugCabinetYaml + R"(  - name: arm
    class: Object
    links:
      - name: base
        geometry:
          - box: {size: [0.2, 0.2, 0.2]}
      - name: upper
      - name: tool
    joints:
      - name: shoulder
        type: revolute
        parent: base
        child: upper
        origin: {xyz: [0, 0, 0.3]}
        axis: [0, 0, 1]
        limits: {lower: -3, upper: 3}
      - name: tool_mount
        type: fixed
        parent: upper
        child: tool
        origin: {xyz: [0, 0, 0.5]}
instances:
  - name: table1
    model: table
  - name: mug1
    model: mug
    parent: table1
    pose: {xyz: [0.1, 0, 0.75]}
  - name: arm1
    model: arm
    pose: {xyz: [2, 0, 0]}
  - name: arm2
    model: arm
    pose: {xyz: [4, 0, 0]}
  - name: cab1
    model: cabinet
    pose: {xyz: [0, 3, 0]}
)";

World MakeWorld() {
  return BuildWorld(LoadSceneString(kScene, ".", "convert_test.yaml"));
}

// Owns the strings and arrays a sample points into.
struct TfSample {
  std::vector<std::string> children, parents;
  std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms;
  tf2_msgs_msg_dds__TFMessage_ message{};

  void Add(const std::string& parent, const std::string& child, double x) {
    parents.push_back(parent);
    children.push_back(child);
    geometry_msgs_msg_dds__TransformStamped_ t{};
    t.transform_.translation_.x_ = x;
    t.transform_.rotation_.w_ = 1.0;
    transforms.push_back(t);
  }
  const tf2_msgs_msg_dds__TFMessage_& Get() {
    for (size_t i = 0; i < transforms.size(); ++i) {
      transforms[i].header_.frame_id_ = parents[i].data();
      transforms[i].child_frame_id_ = children[i].data();
    }
    message.transforms_._length = static_cast<uint32_t>(transforms.size());
    message.transforms_._maximum = message.transforms_._length;
    message.transforms_._buffer = transforms.data();
    message.transforms_._release = false;
    return message;
  }
};

struct JointStateSample {
  std::vector<std::string> names;
  std::vector<char*> name_ptrs;
  std::vector<double> positions;
  sensor_msgs_msg_dds__JointState_ message{};

  JointStateSample(std::vector<std::string> n, std::vector<double> p)
      : names(std::move(n)), positions(std::move(p)) {}
  const sensor_msgs_msg_dds__JointState_& Get() {
    name_ptrs.clear();
    for (std::string& s : names) name_ptrs.push_back(s.data());
    message.name_._length = static_cast<uint32_t>(name_ptrs.size());
    message.name_._maximum = message.name_._length;
    message.name_._buffer = name_ptrs.data();
    message.position_._length = static_cast<uint32_t>(positions.size());
    message.position_._maximum = message.position_._length;
    message.position_._buffer = positions.data();
    return message;
  }
};

const PoseUpdate& PoseAt(const UpdateBatch& b, size_t i) {
  return std::get<PoseUpdate>(b.updates.at(i).op);
}
const JointsUpdate& JointsAt(const UpdateBatch& b, size_t i) {
  return std::get<JointsUpdate>(b.updates.at(i).op);
}

TEST(TfToBatch, DrivesFramesWhoseParentMatchesAndSkipsTheRest) {
  const World world = MakeWorld();
  TfSample tf;
  tf.Add("table1", "mug1", 0.2);     // parent matches
  tf.Add("/map", "/arm1", 2.5);      // leading '/' stripped on both
  tf.Add("map", "mug1", 1.0);        // mug1's parent is table1, not map
  tf.Add("odom", "base_link", 0.0);  // not a semap frame
  tf.Add("", "map", 0.0);            // the root is never driven
  tf.Add("map", "arm1/upper", 0.0);  // a link's parent is its parent link
  uint64_t ignored = 0;
  const UpdateBatch b = TfToBatch(tf.Get(), world, &ignored);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(PoseAt(b, 0).frame, "mug1");
  EXPECT_EQ(PoseAt(b, 0).pose.xyz[0], 0.2);
  ASSERT_TRUE(PoseAt(b, 0).pose.quat.has_value());
  EXPECT_EQ((*PoseAt(b, 0).pose.quat)[3], 1.0);
  EXPECT_EQ(PoseAt(b, 1).frame, "arm1");
  EXPECT_EQ(PoseAt(b, 1).pose.xyz[0], 2.5);
  EXPECT_EQ(ignored, 4u);
}

TEST(TfToBatch, EmptyMessageIsAnEmptyBatch) {
  const World world = MakeWorld();
  TfSample tf;
  uint64_t ignored = 0;
  EXPECT_TRUE(TfToBatch(tf.Get(), world, &ignored).empty());
  EXPECT_EQ(ignored, 0u);
}

TEST(RosFrameName, StripsOneLeadingSlash) {
  EXPECT_EQ(RosFrameName("/map"), "map");
  EXPECT_EQ(RosFrameName("map"), "map");
  EXPECT_EQ(RosFrameName("//map"), "/map");
  EXPECT_EQ(RosFrameName(""), "");
  EXPECT_EQ(RosFrameName(nullptr), "");
}

TEST(JointIndex, BareQualifiedAmbiguousAndUnknownNames) {
  const World world = MakeWorld();
  JointIndex index;
  index.Rebuild(world);
  JointStateSample js(
      {"slide", "arm2/shoulder", "shoulder", "tool_mount", "no_such_joint",
       "arm9/shoulder", "arm1/shoulder", "cab1/slide"},
      {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8});
  uint64_t ignored = 0;
  const auto b = index.ToBatch(js.Get(), world, &ignored);
  ASSERT_TRUE(b.has_value()) << b.errors().front().ToString();
  // "shoulder" is ambiguous (two arms), "tool_mount" is fixed, the others
  // name nothing: 4 skipped. One group per instance in first-seen order; a
  // later value of the same joint wins ("cab1/slide" after "slide").
  EXPECT_EQ(ignored, 4u);
  ASSERT_EQ(b->size(), 3u);
  EXPECT_EQ(JointsAt(*b, 0).instance, "cab1");
  EXPECT_THAT(JointsAt(*b, 0).positions, ElementsAre(Pair("slide", 0.8)));
  EXPECT_EQ(JointsAt(*b, 1).instance, "arm2");
  EXPECT_THAT(JointsAt(*b, 1).positions, ElementsAre(Pair("shoulder", 0.2)));
  EXPECT_EQ(JointsAt(*b, 2).instance, "arm1");
  EXPECT_THAT(JointsAt(*b, 2).positions, ElementsAre(Pair("shoulder", 0.7)));
}

TEST(JointIndex, QualifiedNameCarriesUnknownJointsToTheEngine) {
  // An existing instance with a joint it does not have is passed on: the
  // engine rejects it with kUnknownJoint.
  const World world = MakeWorld();
  JointIndex index;
  index.Rebuild(world);
  JointStateSample js({"arm1/elbow", "arm1/shoulder"}, {0.1, 0.2});
  uint64_t ignored = 0;
  const auto b = index.ToBatch(js.Get(), world, &ignored);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(ignored, 0u);
  ASSERT_EQ(b->size(), 1u);
  EXPECT_EQ(JointsAt(*b, 0).instance, "arm1");
  EXPECT_THAT(JointsAt(*b, 0).positions,
              ElementsAre(Pair("elbow", 0.1), Pair("shoulder", 0.2)));
}

TEST(JointIndex, BareNameIsUnambiguousOnceTheOtherArmIsGone) {
  World world = MakeWorld();
  JointIndex index;
  index.Rebuild(world);
  ASSERT_TRUE(world.RemoveInstance(*world.FindInstance("arm1")));
  JointStateSample js({"shoulder"}, {0.5});
  uint64_t ignored = 0;
  auto b = index.ToBatch(js.Get(), world, &ignored);
  ASSERT_TRUE(b.has_value());
  EXPECT_TRUE(b->empty());  // the index is stale until rebuilt
  EXPECT_EQ(ignored, 1u);
  index.Rebuild(world);
  ignored = 0;
  b = index.ToBatch(js.Get(), world, &ignored);
  ASSERT_TRUE(b.has_value());
  ASSERT_EQ(b->size(), 1u);
  EXPECT_EQ(JointsAt(*b, 0).instance, "arm2");
  EXPECT_EQ(ignored, 0u);
}

TEST(JointIndex, CountMismatchIsBadValue) {
  const World world = MakeWorld();
  JointIndex index;
  index.Rebuild(world);
  JointStateSample js({"slide", "arm1/shoulder"}, {0.1});
  uint64_t ignored = 0;
  test::ExpectError(index.ToBatch(js.Get(), world, &ignored),
                    ErrorCode::kBadValue, "JointState",
                    "^2 names but 1 positions$");
  EXPECT_EQ(ignored, 0u);
}

TEST(ToBatch, JointUpdateCountMismatchIsBadValue) {
  std::string instance = "cab1", name = "slide";
  char* names[] = {name.data()};
  double positions[] = {0.1, 0.2};
  semap_JointUpdate s{};
  s.instance = instance.data();
  s.names._length = s.names._maximum = 1;
  s.names._buffer = names;
  s.positions._length = s.positions._maximum = 2;
  s.positions._buffer = positions;
  test::ExpectError(ToBatch(s), ErrorCode::kBadValue, "JointUpdate \"cab1\"",
                    "^1 names but 2 positions$");
  s.positions._length = 1;
  const auto b = ToBatch(s);
  ASSERT_TRUE(b.has_value());
  ASSERT_EQ(b->size(), 1u);
  EXPECT_EQ(JointsAt(*b, 0).instance, "cab1");
  EXPECT_THAT(JointsAt(*b, 0).positions, ElementsAre(Pair("slide", 0.1)));
}

TEST(ToBatch, GnssFixKeepsEveryField) {
  std::string frame = "harvester";
  semap_GnssFix s{};
  s.frame = frame.data();
  s.latitude = 52.2833449339;
  s.longitude = 8.0502930652;
  s.altitude = 60.5;
  s.has_heading = true;
  s.heading = 271.25;
  const auto b = ToBatch(s);
  ASSERT_TRUE(b.has_value());
  ASSERT_EQ(b->size(), 1u);
  const auto* g = std::get_if<incremental::GnssUpdate>(&b->updates[0].op);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->frame, "harvester");
  EXPECT_EQ(g->fix.lat, 52.2833449339);
  EXPECT_EQ(g->fix.lon, 8.0502930652);
  EXPECT_EQ(g->fix.alt, 60.5);
  EXPECT_EQ(g->fix.heading, 271.25);
  s.has_heading = false;
  const auto keep = ToBatch(s);
  ASSERT_TRUE(keep.has_value());
  EXPECT_FALSE(std::get<incremental::GnssUpdate>(keep->updates[0].op)
                   .fix.heading.has_value());
}

// A Batch of a fix, a joint update and a pose, in that order.
class BatchSample : public ::testing::Test {
 protected:
  void SetUp() override {
    fix_.frame = harvester_.data();
    fix_.latitude = 52.28;
    fix_.longitude = 8.05;
    fix_.has_heading = true;
    fix_.heading = 90;
    joints_.instance = harvester_.data();
    joints_.names._length = joints_.names._maximum = 1;
    joints_.names._buffer = names_;
    joints_.positions._length = joints_.positions._maximum = 1;
    joints_.positions._buffer = positions_;
    pose_.frame = mug_.data();
    pose_.orientation[3] = 1;
    s_.fixes._length = s_.fixes._maximum = 1;
    s_.fixes._buffer = &fix_;
    s_.joints._length = s_.joints._maximum = 1;
    s_.joints._buffer = &joints_;
    s_.poses._length = s_.poses._maximum = 1;
    s_.poses._buffer = &pose_;
    s_.order = order_.data();
  }
  std::string harvester_ = "harvester", mug_ = "mug1", auger_ = "auger_swivel";
  std::string order_ = "gjp";
  char* names_[1] = {auger_.data()};
  double positions_[1] = {1.5};
  semap_GnssFix fix_{};
  semap_JointUpdate joints_{};
  semap_PoseUpdate pose_{};
  semap_Batch s_{};
};

TEST_F(BatchSample, KeepsTheOrderOfItsLetters) {
  const auto b = ToBatch(s_);
  ASSERT_TRUE(b.has_value());
  ASSERT_EQ(b->size(), 3u);
  const auto* g = std::get_if<incremental::GnssUpdate>(&b->updates[0].op);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->frame, "harvester");
  EXPECT_EQ(g->fix.heading, 90);
  EXPECT_EQ(JointsAt(*b, 1).instance, "harvester");
  EXPECT_THAT(JointsAt(*b, 1).positions, ElementsAre(Pair("auger_swivel", 1.5)));
  EXPECT_EQ(PoseAt(*b, 2).frame, "mug1");
}

TEST_F(BatchSample, OrderMustTakeEveryElementOnce) {
  order_ = "gj";
  s_.order = order_.data();
  test::ExpectError(ToBatch(s_), ErrorCode::kBadValue, "Batch",
                    "^order \"gj\": names 2 updates but 3 are sent$");
  order_ = "gjpp";
  s_.order = order_.data();
  test::ExpectError(ToBatch(s_), ErrorCode::kBadValue, "Batch",
                    "^order \"gjpp\": letter 4 'p' has no element left$");
  order_ = "gjx";
  s_.order = order_.data();
  test::ExpectError(ToBatch(s_), ErrorCode::kBadValue, "Batch",
                    "^order \"gjx\": letter 3 is not one of 'c', 'p', 'j', 'g'$");
  order_ = "";
  s_.order = order_.data();
  s_.fixes._length = s_.joints._length = s_.poses._length = 0;
  test::ExpectError(ToBatch(s_), ErrorCode::kBadValue, "Batch",
                    "^order \"\": an empty batch$");
}

TEST_F(BatchSample, AnElementsErrorNamesItsPlace) {
  positions_[0] = 0;
  joints_.positions._length = 0;
  test::ExpectError(ToBatch(s_), ErrorCode::kBadValue,
                    "Batch update 2, JointUpdate \"harvester\"",
                    "^1 names but 0 positions$");
}

TEST(ToBatch, PoseUpdateKeepsPositionAndQuaternion) {
  std::string frame = "mug1";
  semap_PoseUpdate s{};
  s.frame = frame.data();
  s.position[0] = 1;
  s.position[1] = 2;
  s.position[2] = 3;
  s.orientation[3] = 1;
  const auto b = ToBatch(s);
  ASSERT_TRUE(b.has_value());
  ASSERT_EQ(b->size(), 1u);
  EXPECT_EQ(PoseAt(*b, 0).frame, "mug1");
  EXPECT_EQ(PoseAt(*b, 0).pose.xyz, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(PoseAt(*b, 0).pose.quat, (std::array<double, 4>{0, 0, 0, 1}));
}

TEST(ToBatch, ObjectCommandOps) {
  std::string add = "add", remove = "remove", reparent = "reparent",
              fly = "fly", name = "mug9", model = "mug", parent = "table1";
  semap_ObjectCommand s{};
  s.name = name.data();
  s.model = model.data();
  s.parent = parent.data();
  s.orientation[3] = 1;
  for (std::string* op : {&add, &remove, &reparent}) {
    SCOPED_TRACE(*op);
    s.op = op->data();
    const auto b = ToBatch(s);
    ASSERT_TRUE(b.has_value());
    EXPECT_EQ(b->size(), 1u);
  }
  s.op = fly.data();
  test::ExpectError(ToBatch(s), ErrorCode::kBadValue, "ObjectCommand \"mug9\"",
                    "^op \"fly\" is not one of");
}

TEST(ChangeSamples, RoundTripLinesWithAndWithoutValue) {
  ChangeLine with;
  with.seq = 7;
  with.op = '~';
  with.rel = "mug_near_table";
  with.subject = "mug1";
  with.object = "table1";
  with.value = 0.25;
  ChangeLine label = with;
  label.op = '+';
  label.value.reset();
  label.label = "PO";
  for (const ChangeLine& line : {with, label}) {
    SCOPED_TRACE(FormatChangeLine(line));
    EXPECT_EQ(FormatChangeLine(FromSample(ToSample(line))),
              FormatChangeLine(line));
    ChangeLine fact = line;
    fact.op = '+';
    EXPECT_EQ(FormatChangeLine(FromFactSample(ToFactSample(line))),
              FormatChangeLine(fact));
  }
}

}  // namespace
}  // namespace semap::dds::internal

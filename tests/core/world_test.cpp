// SPDX-License-Identifier: Apache-2.0
// Tests of World: the model library, instances and their link frames, joint
// updates that touch only the frames below the joint, removal that keeps
// attached objects in place, rejected input leaving the world unchanged, and
// a randomized check that cached world geometry equals a fresh computation.
#include "core/world/world.h"

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/common/builders.h"
#include "tests/common/dump.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

using test::DumpWorld;
using test::ExpectError;
using test::Literal;
using test::Named;
using test::RandomTransform;
using test::Translation;

// Cached vs. fresh geometry, and world poses vs. forward kinematics.
constexpr double kTolerance = 1e-9;

// Reach of the random poses (metres).
constexpr double kReach = 3.0;

Link BoxLink(const std::string& name, const Vec3& size,
             const Transform& origin = Transform::Identity()) {
  Link link;
  link.name = name;
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = size;
  box.origin = origin;
  link.shapes.push_back(box);
  return link;
}

Model BoxModel(const std::string& name, const std::string& cls,
               const Vec3& size) {
  Model m;
  m.name = name;
  m.class_name = cls;
  m.links.push_back(BoxLink("base", size, Translation(0, 0, size.z() / 2)));
  m.Finalize();
  return m;
}

Joint MakeJoint(const std::string& name, JointType type, int parent, int child,
                const Transform& origin, const Vec3& axis, double lower = 0,
                double upper = 0, bool limits = false) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.origin = origin;
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  j.has_limits = limits;
  return j;
}

// base -shoulder(rev z)-> upper -elbow(rev y)-> fore -tip(fixed)-> tip (no
// shapes); base -slide(prismatic x, [0, 0.5])-> drawer; base -mount(fixed)->
// plate; fore -wrist(continuous x)-> hand. Offsets keep the link boxes off
// each other's face planes: CGAL 5.5's convex_hull_3 into an indexed
// triangle set (used by MergeGeometrySets) fails on hull facets shared by
// two boxes (a drawer flush with its cabinet); reported to the geometry
// owner.
Model ArmModel() {
  Model m;
  m.name = "arm";
  m.class_name = "Robot";
  m.links.push_back(BoxLink("base", Vec3(1, 1, 0.5)));        // 0
  m.links.push_back(
      BoxLink("upper", Vec3(0.2, 0.2, 1), Translation(0, 0, 0.5)));  // 1
  m.links.push_back(
      BoxLink("fore", Vec3(0.2, 0.2, 0.8), Translation(0, 0, 0.4)));  // 2
  Link tip;
  tip.name = "tip";
  m.links.push_back(tip);                                     // 3
  m.links.push_back(BoxLink("drawer", Vec3(0.4, 0.6, 0.1)));  // 4
  m.links.push_back(BoxLink("plate", Vec3(0.3, 0.3, 0.02)));  // 5
  m.links.push_back(BoxLink("hand", Vec3(0.1, 0.1, 0.1)));    // 6
  m.joints.push_back(MakeJoint("shoulder", JointType::kRevolute, 0, 1,
                               Translation(0, 0, 0.25), Vec3::UnitZ(), -2, 2,
                               true));
  m.joints.push_back(MakeJoint("elbow", JointType::kRevolute, 1, 2,
                               Translation(0, 0, 1), Vec3::UnitY(), -1.5, 1.5,
                               true));
  m.joints.push_back(MakeJoint("tip", JointType::kFixed, 2, 3,
                               Translation(0, 0, 0.8), Vec3::UnitX()));
  m.joints.push_back(MakeJoint("slide", JointType::kPrismatic, 0, 4,
                               Translation(0.27, 0, 0.1), Vec3::UnitX(), 0,
                               0.5, true));
  m.joints.push_back(MakeJoint("mount", JointType::kFixed, 0, 5,
                               Translation(-0.37, 0.03, 0.25), Vec3::UnitX()));
  m.joints.push_back(MakeJoint("wrist", JointType::kContinuous, 2, 6,
                               Translation(0, 0, 0.4), Vec3::UnitX()));
  m.Finalize();
  return m;
}

Model EmptyModel() {
  Model m;
  m.name = "marker";
  m.class_name = "Marker";
  Link l;
  l.name = "origin";
  m.links.push_back(l);
  m.Finalize();
  return m;
}

// Fresh world geometry from the relative poses and the model alone.
std::optional<GeometrySet> FreshGeometry(const World& w, InstanceId id) {
  const Instance& inst = w.instance(id);
  const Model& model = w.model(inst.model());
  const FrameTree& t = w.frame_tree();
  auto recompute = [&](FrameId f) {
    Transform X = Transform::Identity();
    for (FrameId a = f; a.is_valid(); a = t.parent(a)) {
      X = t.relative_pose(a) * X;
    }
    return X;
  };
  // The whole object is merged in the instance frame (links at their poses
  // relative to it) and then mapped to the world, so that its oriented box
  // and frame box do not depend on where the object stands.
  const Transform X_WI = recompute(inst.frame());
  std::vector<GeometrySet> parts;
  for (size_t l = 0; l < model.links.size(); ++l) {
    if (!model.links[l].geometry) continue;
    parts.push_back(TransformGeometrySet(
        *model.links[l].geometry,
        X_WI.inverse() * recompute(inst.link_frame(static_cast<int>(l)))));
  }
  if (parts.empty()) return std::nullopt;
  if (parts.size() == 1 && model.links.size() == 1) {
    return TransformGeometrySet(parts.front(), X_WI);
  }
  std::vector<const GeometrySet*> ptrs;
  for (const auto& p : parts) ptrs.push_back(&p);
  return TransformGeometrySet(MergeGeometrySets(ptrs, Vec3::Zero()), X_WI);
}

void ExpectSameGeometry(const GeometrySet& a, const GeometrySet& b) {
  EXPECT_LT((a.position - b.position).norm(), kTolerance);
  EXPECT_LT((a.aabb3.min - b.aabb3.min).norm(), kTolerance);
  EXPECT_LT((a.aabb3.max - b.aabb3.max).norm(), kTolerance);
  EXPECT_LT((a.aabb2.min - b.aabb2.min).norm(), kTolerance);
  EXPECT_LT((a.aabb2.max - b.aabb2.max).norm(), kTolerance);
  EXPECT_LT((a.obb3.get().center - b.obb3.get().center).norm(), 1e-6);
  EXPECT_NEAR(a.obb3.get().half_extents.prod(), b.obb3.get().half_extents.prod(), 1e-6);
  // Hull vertex counts may differ by nearly coplanar points whose poses
  // differ by rounding; compare what the hulls span instead.
  EXPECT_LT((ComputeAabb(a.hull3.get().mesh.vertices).min -
             ComputeAabb(b.hull3.get().mesh.vertices).min)
                .norm(),
            kTolerance);
  EXPECT_LT((ComputeAabb(a.hull3.get().mesh.vertices).max -
             ComputeAabb(b.hull3.get().mesh.vertices).max)
                .norm(),
            kTolerance);
  EXPECT_EQ(a.body == nullptr, b.body == nullptr);
}

class WorldTest : public ::testing::Test {
 protected:
  void SetUp() override {
    box_ = *world_.AddModel(BoxModel("table", "Table", Vec3(2, 1, 0.75)));
    mug_ = *world_.AddModel(BoxModel("mug", "Mug", Vec3(0.08, 0.08, 0.1)));
    arm_ = *world_.AddModel(ArmModel());
    room_ = *world_.AddFrame("room", world_.frame_tree().root(),
                             Translation(5, 0, 0));
  }

  World world_;
  ModelId box_, mug_, arm_;
  FrameId room_;
};

TEST_F(WorldTest, ModelLibraryAndTaxonomy) {
  EXPECT_EQ(world_.num_models(), 3u);
  EXPECT_EQ(world_.FindModel("mug"), mug_);
  EXPECT_FALSE(world_.FindModel("cup").has_value());
  EXPECT_EQ(world_.model(arm_).links.size(), 7u);
  // Unknown model classes join the taxonomy as implicit roots...
  EXPECT_TRUE(world_.taxonomy().Contains("Mug"));
  EXPECT_FALSE(world_.taxonomy().is_declared("Mug"));
  // ...and can be placed in the hierarchy later.
  ASSERT_TRUE(world_.taxonomy().AddClass("Mug", "Container"));
  EXPECT_TRUE(world_.taxonomy().IsA("Mug", "Container"));
}

TEST_F(WorldTest, AddModelRejectsDuplicatesAndUnfinalizedModels) {
  const std::string before = DumpWorld(world_);
  auto dup = world_.AddModel(BoxModel("mug", "Cup", Vec3(1, 1, 1)));
  ExpectError(dup, ErrorCode::kDuplicateName, "", Literal("\"mug\""));

  Model raw;
  raw.name = "raw";
  raw.class_name = "Raw";
  raw.links.push_back(BoxLink("base", Vec3(1, 1, 1)));
  auto unfinalized = world_.AddModel(raw);
  ExpectError(unfinalized, ErrorCode::kInvalidState, "", Literal("Finalize"));

  Model arm = ArmModel();
  arm.name = "arm2";
  Model raw_arm;
  raw_arm.name = "arm3";
  raw_arm.links = arm.links;
  raw_arm.joints = arm.joints;
  EXPECT_EQ(world_.AddModel(raw_arm).errors().front().code,
            ErrorCode::kInvalidState);
  EXPECT_EQ(DumpWorld(world_), before);
  EXPECT_FALSE(world_.taxonomy().Contains("Raw"));
  EXPECT_TRUE(world_.AddModel(arm));
}

TEST_F(WorldTest, AddInstanceCreatesLinkFramesFollowingTheJointTree) {
  const Transform X_RI = MakeTransformRpy(Vec3(1, 2, 0), {0, 0, 0.7});
  auto id = world_.AddInstance("robot", arm_, room_, X_RI,
                               {{"shoulder", 0.4}, {"slide", 0.2},
                                {"elbow", -0.3}, {"wrist", 3.0}});
  ASSERT_TRUE(id) << id.errors().front().ToString();
  const Instance& inst = world_.instance(*id);
  const FrameTree& t = world_.frame_tree();
  EXPECT_EQ(inst.name(), "robot");
  EXPECT_EQ(t.name(inst.frame()), "robot");
  EXPECT_EQ(t.parent(inst.frame()), room_);
  EXPECT_EQ(world_.FindInstance("robot"), *id);
  EXPECT_FALSE(world_.FindInstance("robot/fore").has_value());
  EXPECT_EQ(world_.instance_of(*t.Find("robot/fore")), *id);
  EXPECT_FALSE(world_.instance_of(room_).has_value());
  const Model& model = world_.model(arm_);
  ASSERT_EQ(inst.link_frames().size(), model.links.size());
  EXPECT_EQ(t.num_frames(), 2u + model.links.size());  // map, room, links

  JointPositions q;
  for (size_t j = 0; j < model.joints.size(); ++j) {
    q[static_cast<int>(j)] = inst.joint_positions()[j];
  }
  EXPECT_DOUBLE_EQ(q[*model.FindJoint("shoulder")], 0.4);
  const std::vector<Transform> X_ML = model.ForwardKinematics(q);
  const Transform X_WI = t.world_pose(room_) * X_RI;
  for (size_t l = 0; l < model.links.size(); ++l) {
    const FrameId f = inst.link_frame(static_cast<int>(l));
    if (static_cast<int>(l) != model.root_link) {
      EXPECT_EQ(t.name(f), "robot/" + model.links[l].name);
    }
    EXPECT_LT(((X_WI * X_ML[l]).matrix() - t.world_pose(f).matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              kTolerance)
        << model.links[l].name;
  }
  // The fore link's frame is a child of the upper link's frame.
  EXPECT_EQ(t.parent(inst.link_frame(2)), inst.link_frame(1));
}

TEST_F(WorldTest, JointDefaultsAreClampedIntoTheLimits) {
  Model m = ArmModel();
  m.name = "arm_high";
  m.joints[3].lower = 0.1;  // slide: [0.1, 0.5]
  const ModelId id = *world_.AddModel(m);
  auto inst = world_.AddInstance("r", id, room_, Transform::Identity());
  ASSERT_TRUE(inst);
  EXPECT_DOUBLE_EQ(world_.instance(*inst).joint_positions()[3], 0.1);
}

TEST_F(WorldTest, AddInstanceRejectsBadInputAndLeavesWorldUnchanged) {
  ASSERT_TRUE(world_.AddInstance("table1", box_, room_, Transform::Identity()));
  ASSERT_TRUE(world_.AddInstance("robot", arm_, room_, Transform::Identity()));
  const std::string before = DumpWorld(world_);
  auto code_of = [](const auto& e) { return e.errors().front().code; };
  auto message_of = [](const auto& e) {
    return e.errors().front().ToString();
  };

  auto unknown_model = world_.AddInstance("x", ModelId::FromIndex(17), room_,
                                          Transform::Identity());
  ASSERT_FALSE(unknown_model);
  EXPECT_EQ(code_of(unknown_model), ErrorCode::kUnknownModel);

  auto unknown_parent = world_.AddInstance("x", box_, FrameId::FromIndex(999),
                                           Transform::Identity());
  ASSERT_FALSE(unknown_parent);
  EXPECT_EQ(code_of(unknown_parent), ErrorCode::kUnknownFrame);

  auto dup = world_.AddInstance("table1", box_, room_, Transform::Identity());
  ASSERT_FALSE(dup);
  EXPECT_EQ(code_of(dup), ErrorCode::kDuplicateName);
  EXPECT_NE(message_of(dup).find("\"table1\""), std::string::npos);

  auto dup_frame =
      world_.AddInstance("room", box_, room_, Transform::Identity());
  ASSERT_FALSE(dup_frame);
  EXPECT_EQ(code_of(dup_frame), ErrorCode::kDuplicateName);

  // A plain frame whose name a link frame would take.
  ASSERT_TRUE(world_.AddFrame("robot2/fore", room_, Transform::Identity()));
  const std::string before2 = DumpWorld(world_);
  auto clash = world_.AddInstance("robot2", arm_, room_, Transform::Identity());
  ASSERT_FALSE(clash);
  EXPECT_EQ(code_of(clash), ErrorCode::kDuplicateName);
  EXPECT_NE(message_of(clash).find("\"robot2/fore\""), std::string::npos);

  auto unknown_joint = world_.AddInstance("r3", arm_, room_,
                                          Transform::Identity(),
                                          {{"knee", 0.1}});
  ASSERT_FALSE(unknown_joint);
  EXPECT_EQ(code_of(unknown_joint), ErrorCode::kUnknownJoint);
  EXPECT_NE(message_of(unknown_joint).find("\"knee\""), std::string::npos);
  EXPECT_NE(message_of(unknown_joint).find("\"shoulder\""), std::string::npos);

  auto nan = world_.AddInstance("r3", arm_, room_, Transform::Identity(),
                                {{"elbow", std::nan("")}});
  ASSERT_FALSE(nan);
  EXPECT_EQ(code_of(nan), ErrorCode::kNotANumber);
  EXPECT_NE(message_of(nan).find("\"elbow\""), std::string::npos);

  auto limits = world_.AddInstance("r3", arm_, room_, Transform::Identity(),
                                   {{"slide", 0.7}});
  ASSERT_FALSE(limits);
  EXPECT_EQ(code_of(limits), ErrorCode::kBadValue);
  EXPECT_NE(message_of(limits).find(
                "joint \"slide\": position 0.7 is outside the limits [0, 0.5]"),
            std::string::npos);

  auto fixed = world_.AddInstance("r3", arm_, room_, Transform::Identity(),
                                  {{"mount", 0.1}});
  ASSERT_FALSE(fixed);
  EXPECT_EQ(code_of(fixed), ErrorCode::kBadValue);
  EXPECT_NE(message_of(fixed).find("fixed"), std::string::npos);

  Transform bad = Transform::Identity();
  bad.translation().z() = INFINITY;
  auto bad_pose = world_.AddInstance("r3", box_, room_, bad);
  ASSERT_FALSE(bad_pose);
  EXPECT_EQ(code_of(bad_pose), ErrorCode::kNotANumber);

  auto empty = world_.AddInstance("", box_, room_, Transform::Identity());
  ASSERT_FALSE(empty);
  EXPECT_EQ(code_of(empty), ErrorCode::kBadValue);

  // All problems of one call are reported together.
  auto many = world_.AddInstance("table1", arm_, room_, bad,
                                 {{"knee", 1}, {"slide", -1}});
  ASSERT_FALSE(many);
  EXPECT_EQ(many.errors().size(), 4u);

  EXPECT_EQ(DumpWorld(world_), before2);
  EXPECT_NE(before, before2);  // only the deliberate AddFrame changed it
}

TEST_F(WorldTest, JointUpdateTouchesOnlyLinkFramesBelowTheJoint) {
  const InstanceId robot =
      *world_.AddInstance("robot", arm_, room_, Transform::Identity());
  const InstanceId cup =
      *world_.AddInstance("cup", mug_, world_.instance(robot).link_frame(2),
                          Translation(0, 0, 0.8));  // held by the fore link
  const InstanceId other =
      *world_.AddInstance("other", mug_, room_, Translation(1, 1, 0));
  const FrameTree& t = world_.frame_tree();
  std::map<FrameId, uint64_t> v;
  for (FrameId f : t.frames()) v[f] = t.world_version(f);
  const uint64_t robot_version = world_.geometry_version(robot);
  const uint64_t other_version = world_.geometry_version(other);
  const Transform X_W_upper =
      t.world_pose(world_.instance(robot).link_frame(1));

  ASSERT_TRUE(world_.SetJointPositions(robot, {{"elbow", 0.6}}));
  const Instance& inst = world_.instance(robot);
  std::set<FrameId> moved = {inst.link_frame(2), inst.link_frame(3),
                             inst.link_frame(6), world_.instance(cup).frame()};
  for (FrameId f : t.frames()) {
    if (moved.count(f)) {
      EXPECT_NE(t.world_version(f), v[f]) << t.name(f);
    } else {
      EXPECT_EQ(t.world_version(f), v[f]) << t.name(f);
    }
  }
  EXPECT_NE(world_.geometry_version(robot), robot_version);
  EXPECT_EQ(world_.geometry_version(other), other_version);
  EXPECT_TRUE(t.world_pose(inst.link_frame(1)).isApprox(X_W_upper));
  EXPECT_DOUBLE_EQ(inst.joint_positions()[1], 0.6);

  // Setting a joint to its current value touches nothing.
  for (FrameId f : t.frames()) v[f] = t.world_version(f);
  ASSERT_TRUE(world_.SetJointPositions(robot, {{"elbow", 0.6}}));
  for (FrameId f : t.frames()) EXPECT_EQ(t.world_version(f), v[f]);

  // The prismatic joint moves only the drawer.
  ASSERT_TRUE(world_.SetJointPositions(robot, {{"slide", 0.25}}));
  for (FrameId f : t.frames()) {
    if (f == inst.link_frame(4)) {
      EXPECT_NE(t.world_version(f), v[f]);
    } else {
      EXPECT_EQ(t.world_version(f), v[f]) << t.name(f);
    }
  }
  EXPECT_LT((t.world_pose(inst.link_frame(4)).translation() -
             (t.world_pose(room_) * Vec3(0.52, 0, 0.1)))
                .norm(),
            kTolerance);
}

TEST_F(WorldTest, SetJointPositionsRejectsBadInputAndLeavesWorldUnchanged) {
  const InstanceId robot =
      *world_.AddInstance("robot", arm_, room_, Transform::Identity());
  const std::string before = DumpWorld(world_);
  auto e = world_.SetJointPositions(
      robot, {{"shoulder", 0.1}, {"elbow", 2.0}, {"nose", 1.0}});
  ASSERT_FALSE(e);
  ASSERT_EQ(e.errors().size(), 2u);
  EXPECT_EQ(e.errors()[0].code, ErrorCode::kBadValue);  // elbow, map order
  EXPECT_NE(e.errors()[0].message.find("[-1.5, 1.5]"), std::string::npos);
  EXPECT_EQ(e.errors()[1].code, ErrorCode::kUnknownJoint);
  EXPECT_NE(e.errors()[0].location.find("\"robot\""), std::string::npos);
  EXPECT_EQ(DumpWorld(world_), before);  // shoulder was not applied either
  EXPECT_EQ(world_.SetJointPositions(InstanceId::FromIndex(5), {})
                .errors()
                .front()
                .code,
            ErrorCode::kUnknownInstance);
}

TEST_F(WorldTest, RemoveInstanceReparentsChildrenKeepingWorldPose) {
  const InstanceId table = *world_.AddInstance(
      "table1", box_, room_, MakeTransformRpy(Vec3(1, 1, 0), {0, 0, 0.5}));
  const InstanceId robot = *world_.AddInstance(
      "robot", arm_, world_.instance(table).frame(), Translation(0, 0, 0.75),
      {{"slide", 0.4}});
  const InstanceId mug = *world_.AddInstance(
      "mug1", mug_, world_.instance(robot).link_frame(4),  // in the drawer
      Translation(0.1, 0, 0.05));
  const FrameId marker = *world_.AddFrame(
      "marker", world_.instance(robot).frame(), Translation(0.2, 0.2, 0.6));
  const FrameTree& t = world_.frame_tree();
  const Transform X_W_mug = t.world_pose(world_.instance(mug).frame());
  const Transform X_W_marker = t.world_pose(marker);
  const uint64_t mug_version = t.world_version(world_.instance(mug).frame());
  const FrameId robot_fore = world_.instance(robot).link_frame(2);
  const size_t frames_before = t.num_frames();

  ASSERT_TRUE(world_.RemoveInstance(robot));
  EXPECT_FALSE(world_.contains(robot));
  EXPECT_FALSE(world_.FindInstance("robot").has_value());
  EXPECT_FALSE(t.Find("robot/fore").has_value());
  EXPECT_FALSE(t.contains(robot_fore));
  EXPECT_EQ(t.num_frames(), frames_before - 7);
  EXPECT_EQ(world_.num_instances(), 2u);
  const FrameId table_frame = world_.instance(table).frame();
  EXPECT_EQ(t.parent(world_.instance(mug).frame()), table_frame);
  EXPECT_EQ(t.parent(marker), table_frame);
  EXPECT_LT((t.world_pose(world_.instance(mug).frame()).matrix() -
             X_W_mug.matrix())
                .cwiseAbs()
                .maxCoeff(),
            kTolerance);
  EXPECT_LT((t.world_pose(marker).matrix() - X_W_marker.matrix())
                .cwiseAbs()
                .maxCoeff(),
            kTolerance);
  EXPECT_EQ(t.world_version(world_.instance(mug).frame()), mug_version);

  // The stale id is rejected everywhere, even after its slot is reused.
  const InstanceId again =
      *world_.AddInstance("robot", arm_, room_, Transform::Identity());
  EXPECT_EQ(again.index(), robot.index());
  EXPECT_NE(again, robot);
  const std::string before = DumpWorld(world_);
  auto e = world_.RemoveInstance(robot);
  ExpectError(e, ErrorCode::kUnknownInstance, "", Literal("stale"));
  EXPECT_EQ(world_.SetPose(robot, Transform::Identity()).errors().front().code,
            ErrorCode::kUnknownInstance);
  EXPECT_EQ(world_.Reparent(robot, room_, KeepPose::kWorld)
                .errors()
                .front()
                .code,
            ErrorCode::kUnknownInstance);
  EXPECT_EQ(DumpWorld(world_), before);
}

TEST_F(WorldTest, LinkFramesAndCyclesAreRefusedAndWorldUnchanged) {
  const InstanceId robot =
      *world_.AddInstance("robot", arm_, room_, Transform::Identity());
  const InstanceId cup =
      *world_.AddInstance("cup", mug_, room_, Transform::Identity());
  const Instance& inst = world_.instance(robot);
  const std::string before = DumpWorld(world_);
  auto link = world_.SetPose(inst.link_frame(2), Transform::Identity());
  ExpectError(link, ErrorCode::kInvalidState, "", Literal("\"robot/fore\""));
  EXPECT_EQ(world_.Reparent(inst.link_frame(2), room_, KeepPose::kWorld)
                .errors()
                .front()
                .code,
            ErrorCode::kInvalidState);
  auto cycle = world_.Reparent(robot, inst.link_frame(4), KeepPose::kWorld);
  ExpectError(cycle, ErrorCode::kCycle, "", "");
  EXPECT_EQ(world_.RemoveFrame(inst.link_frame(4)).errors().front().code,
            ErrorCode::kInvalidState);
  auto holds = world_.RemoveFrame(room_);
  ExpectError(holds, ErrorCode::kInvalidState, "", Literal("instance"));
  EXPECT_EQ(world_.SetPose(world_.frame_tree().root(), Transform::Identity())
                .errors()
                .front()
                .code,
            ErrorCode::kInvalidState);
  Transform nan = Transform::Identity();
  nan(0, 0) = std::nan("");
  EXPECT_EQ(world_.SetPose(cup, nan).errors().front().code,
            ErrorCode::kNotANumber);
  EXPECT_EQ(DumpWorld(world_), before);

  // Moving an instance by its frame id is allowed.
  ASSERT_TRUE(world_.SetPose(inst.frame(), Translation(1, 0, 0)));
  ASSERT_TRUE(world_.Reparent(cup, inst.link_frame(6), KeepPose::kRelative));
  EXPECT_EQ(world_.frame_tree().parent(world_.instance(cup).frame()),
            inst.link_frame(6));
}

TEST_F(WorldTest, ModelsWithoutGeometryHaveNone) {
  const ModelId marker = *world_.AddModel(EmptyModel());
  const InstanceId m =
      *world_.AddInstance("m", marker, room_, Transform::Identity());
  EXPECT_EQ(world_.geometry(m), nullptr);
  EXPECT_EQ(world_.link_geometry(m, 0), nullptr);
  const InstanceId robot =
      *world_.AddInstance("robot", arm_, room_, Transform::Identity());
  EXPECT_EQ(world_.link_geometry(robot, 3), nullptr);  // tip: no shapes
  EXPECT_NE(world_.link_geometry(robot, 2), nullptr);
}

TEST_F(WorldTest, GeometryIsInWorldCoordinatesAndCached) {
  const InstanceId t1 = *world_.AddInstance(
      "t1", box_, room_, MakeTransformRpy(Vec3(1, 0, 0), {0, 0, M_PI / 2}));
  const GeometrySet* g = world_.geometry(t1);
  ASSERT_NE(g, nullptr);
  // Table 2 x 1 x 0.75 with its base at z = 0, turned 90 degrees, at
  // room (5,0,0) + (1,0,0).
  EXPECT_LT((g->aabb3.min - Vec3(5.5, -1, 0)).norm(), 1e-9);
  EXPECT_LT((g->aabb3.max - Vec3(6.5, 1, 0.75)).norm(), 1e-9);
  EXPECT_LT((g->position - Vec3(6, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(g->body, world_.model(box_).links[0].geometry->body);  // shared
  EXPECT_EQ(world_.link_geometry(t1, 0), g);
  // Same pointer and contents while nothing changes.
  EXPECT_EQ(world_.geometry(t1), g);
  ASSERT_TRUE(world_.SetPose(room_, Translation(0, 0, 1)));
  const GeometrySet* moved = world_.geometry(t1);
  EXPECT_EQ(moved, g);  // refreshed in place
  EXPECT_LT((moved->aabb3.min - Vec3(0.5, -1, 1)).norm(), 1e-9);
}

// The merged geometry of a multi-link instance is rebuilt (a new merged body
// mesh) only when one of its frames moved.
TEST_F(WorldTest, GeometryIsRecomputedOnlyWhenItsFramesChanged) {
  const InstanceId robot =
      *world_.AddInstance("robot", arm_, room_, Transform::Identity());
  const InstanceId cup =
      *world_.AddInstance("cup", mug_, room_, Translation(2, 0, 0));
  const GeometrySet* g = world_.geometry(robot);
  ASSERT_NE(g, nullptr);
  const auto body = g->body;
  const GeometrySet* drawer = world_.link_geometry(robot, 4);
  const Vec3 drawer_min = drawer->aabb3.min;
  ASSERT_TRUE(world_.SetPose(cup, Translation(3, 0, 0)));
  ASSERT_TRUE(world_.SetJointPositions(robot, {{"shoulder", 0.0}}));  // same
  EXPECT_EQ(world_.geometry(robot)->body, body);  // not recomputed
  ASSERT_TRUE(world_.SetJointPositions(robot, {{"shoulder", 0.5}}));
  EXPECT_NE(world_.geometry(robot)->body, body);  // recomputed
  EXPECT_EQ(world_.link_geometry(robot, 4)->aabb3.min, drawer_min);
  ASSERT_TRUE(world_.SetJointPositions(robot, {{"slide", 0.1}}));
  EXPECT_LT((world_.link_geometry(robot, 4)->aabb3.min - drawer_min -
             Vec3(0.1, 0, 0))
                .norm(),
            kTolerance);
}

// Random moves, joint changes and reparents over a small scene; after each
// step the cached geometry of random instances equals a fresh computation.
TEST(WorldRandomized, GeometryCacheEqualsFreshRecomputation) {
  for (uint32_t seed : {11u, 12u, 13u, 4242u}) {
    SCOPED_TRACE(Named("seed ", seed));
    std::mt19937 rng(seed);
    World world;
    const ModelId box = *world.AddModel(BoxModel("box", "Box", Vec3(1, 2, 3)));
    const ModelId arm = *world.AddModel(ArmModel());
    std::vector<InstanceId> ids;
    std::vector<FrameId> frames = {world.frame_tree().root()};
    for (int i = 0; i < 12; ++i) {
      const bool is_arm = i % 3 == 0;
      const FrameId parent =
          frames[std::uniform_int_distribution<size_t>(0, frames.size() - 1)(
              rng)];
      auto id = world.AddInstance(Named("i", i), is_arm ? arm : box, parent,
                                  RandomTransform(rng, kReach));
      ASSERT_TRUE(id);
      ids.push_back(*id);
      for (FrameId f : world.instance(*id).link_frames()) frames.push_back(f);
      frames.push_back(world.instance(*id).frame());
    }
    auto pick = [&](size_t n) {
      return std::uniform_int_distribution<size_t>(0, n - 1)(rng);
    };
    std::uniform_real_distribution<double> angle(-1.4, 1.4);
    for (int step = 0; step < 100; ++step) {
      SCOPED_TRACE(Named("step ", step));
      const InstanceId id = ids[pick(ids.size())];
      const int op = std::uniform_int_distribution<int>(0, 4)(rng);
      if (op == 0) {
        ASSERT_TRUE(world.SetPose(id, RandomTransform(rng, kReach)));
      } else if (op == 1) {
        ASSERT_TRUE(world.SetWorldPose(id, RandomTransform(rng, kReach)));
      } else if (op == 2) {
        if (world.instance(id).model() == arm) {
          ASSERT_TRUE(world.SetJointPositions(
              id, {{"shoulder", angle(rng)},
                   {"elbow", angle(rng)},
                   {"slide", 0.5 * (angle(rng) + 1.4) / 2.8},
                   {"wrist", 4 * angle(rng)}}));
        }
      } else {
        const FrameId p = frames[pick(frames.size())];
        const FrameId f = world.instance(id).frame();
        const bool cycle =
            p == f || world.frame_tree().IsAncestor(f, p);
        auto r = world.Reparent(
            id, p, op == 3 ? KeepPose::kWorld : KeepPose::kRelative);
        ASSERT_EQ(static_cast<bool>(r), !cycle);
      }
      for (int k = 0; k < 2; ++k) {
        const InstanceId q = ids[pick(ids.size())];
        const GeometrySet* cached = world.geometry(q);
        const auto fresh = FreshGeometry(world, q);
        ASSERT_NE(cached, nullptr);
        ASSERT_TRUE(fresh.has_value());
        ExpectSameGeometry(*cached, *fresh);
        if (world.instance(q).model() == arm) {
          const int l = static_cast<int>(pick(7));
          const GeometrySet* link = world.link_geometry(q, l);
          if (l == 3) {
            EXPECT_EQ(link, nullptr);
          } else {
            ASSERT_NE(link, nullptr);
            EXPECT_LT(link->aabb3.min.x(), link->aabb3.max.x());
          }
        }
      }
    }
    for (InstanceId q : ids) ExpectSameGeometry(*world.geometry(q),
                                                *FreshGeometry(world, q));
  }
}

TEST(WorldRandomized, RemovalsKeepAttachedObjectsInPlace) {
  for (uint32_t seed : {21u, 22u, 23u}) {
    SCOPED_TRACE(Named("seed ", seed));
    std::mt19937 rng(seed);
    World world;
    const ModelId box = *world.AddModel(BoxModel("box", "Box", Vec3(1, 1, 1)));
    const ModelId arm = *world.AddModel(ArmModel());
    std::vector<InstanceId> ids;
    int next = 0;
    for (int step = 0; step < 200; ++step) {
      const int op = std::uniform_int_distribution<int>(0, 2)(rng);
      if (op < 2 || ids.empty()) {
        std::vector<FrameId> frames;
        for (FrameId f : world.frame_tree().frames()) frames.push_back(f);
        const FrameId parent = frames[std::uniform_int_distribution<size_t>(
            0, frames.size() - 1)(rng)];
        const int n = next++;
        auto id = world.AddInstance(Named("o", n), n % 4 == 0 ? arm : box,
                                    parent, RandomTransform(rng, kReach));
        ASSERT_TRUE(id);
        ids.push_back(*id);
      } else {
        const size_t k =
            std::uniform_int_distribution<size_t>(0, ids.size() - 1)(rng);
        std::map<InstanceId, Transform> before;
        for (InstanceId id : world.instances()) {
          before[id] = world.world_pose(id);
        }
        ASSERT_TRUE(world.RemoveInstance(ids[k]));
        before.erase(ids[k]);
        ids.erase(ids.begin() + static_cast<long>(k));
        for (const auto& [id, X] : before) {
          ASSERT_LT((world.world_pose(id).matrix() - X.matrix())
                        .cwiseAbs()
                        .maxCoeff(),
                    kTolerance);
        }
      }
      ASSERT_EQ(world.num_instances(), ids.size());
    }
  }
}

}  // namespace
}  // namespace semap

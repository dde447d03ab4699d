// SPDX-License-Identifier: Apache-2.0
// Tests for Model: joint motion, forward kinematics against independently
// composed transforms on random trees (seeded), Finalize()'s validation (code,
// message, and that a rejected model is unchanged), LinksBelowJoint, and the
// link bodies and rest geometry computed from shapes.
#include "core/model/model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

using test::ExpectError;
using test::Literal;
using ::testing::HasSubstr;

constexpr double kTol = 1e-9;
constexpr double kPi = 3.14159265358979323846;

Link MakeLink(const std::string& name) {
  Link link;
  link.name = name;
  return link;
}

Joint MakeJoint(const std::string& name, JointType type, int parent, int child,
                const Vec3& axis = Vec3::UnitZ()) {
  Joint joint;
  joint.name = name;
  joint.type = type;
  joint.parent_link = parent;
  joint.child_link = child;
  joint.axis = axis;
  return joint;
}

// base -> a -> b and base -> c (joint indices 0, 1, 2).
Model MakeSmallTree() {
  Model model;
  model.name = "small";
  model.links = {MakeLink("base"), MakeLink("a"), MakeLink("b"), MakeLink("c")};
  model.joints = {MakeJoint("j_a", JointType::kRevolute, 0, 1),
                  MakeJoint("j_b", JointType::kPrismatic, 1, 2),
                  MakeJoint("j_c", JointType::kFixed, 0, 3)};
  model.joints[0].has_limits = true;
  model.joints[0].lower = -1.0;
  model.joints[0].upper = 1.0;
  return model;
}

// Rotation by `angle` about unit `axis` with Rodrigues' formula (independent
// of Eigen::AngleAxis, which the implementation uses).
Mat3 Rodrigues(const Vec3& axis, double angle) {
  Mat3 K;
  K << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  return Mat3::Identity() + std::sin(angle) * K +
         (1.0 - std::cos(angle)) * K * K;
}

// The 4x4 homogeneous matrix of a joint's origin * motion(q).
Eigen::Matrix4d JointMatrix(const Joint& joint, double q) {
  Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
  const Vec3 axis = joint.axis.normalized();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      motion.block<3, 3>(0, 0) = Rodrigues(axis, q);
      break;
    case JointType::kPrismatic:
      motion.block<3, 1>(0, 3) = q * axis;
      break;
    case JointType::kFixed:
      break;
  }
  return joint.origin.matrix() * motion;
}

TEST(JointMotion, RevoluteRotatesAboutAxis) {
  const Joint joint = MakeJoint("j", JointType::kRevolute, 0, 1);
  const Transform X = Model::JointMotion(joint, kPi / 2);
  EXPECT_TRUE((X * Vec3::UnitX()).isApprox(Vec3::UnitY(), kTol));
  EXPECT_TRUE(X.translation().isZero(kTol));
}

TEST(JointMotion, ContinuousMatchesRevolute) {
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const Joint rev = MakeJoint("r", JointType::kRevolute, 0, 1, axis);
  const Joint cont = MakeJoint("c", JointType::kContinuous, 0, 1, axis);
  const Transform a = Model::JointMotion(rev, 0.7);
  const Transform b = Model::JointMotion(cont, 0.7);
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), kTol));
  EXPECT_TRUE(a.linear().isApprox(Rodrigues(axis, 0.7), kTol));
  // The axis itself is fixed by the rotation.
  EXPECT_TRUE((a * axis).isApprox(axis, kTol));
}

TEST(JointMotion, PrismaticTranslatesAlongAxis) {
  const Joint joint =
      MakeJoint("p", JointType::kPrismatic, 0, 1, Vec3(0, 1, 0));
  const Transform X = Model::JointMotion(joint, -0.25);
  EXPECT_TRUE(X.linear().isIdentity(kTol));
  EXPECT_TRUE(X.translation().isApprox(Vec3(0, -0.25, 0), kTol));
}

TEST(JointMotion, FixedIsIdentity) {
  const Joint joint = MakeJoint("f", JointType::kFixed, 0, 1);
  EXPECT_TRUE(Model::JointMotion(joint, 3.0).matrix().isIdentity(kTol));
}

TEST(Model, FindsLinksAndJointsByName) {
  Model model = MakeSmallTree();
  model.Finalize();
  EXPECT_EQ(model.FindLink("b"), 2);
  EXPECT_EQ(model.FindJoint("j_c"), 2);
  EXPECT_FALSE(model.FindLink("nope").has_value());
  EXPECT_FALSE(model.FindJoint("nope").has_value());
  EXPECT_EQ(model.num_movable_joints(), 2);
  EXPECT_EQ(model.num_triangles(), 0u);
  EXPECT_EQ(model.root_link, 0);
  EXPECT_EQ(model.parent_joint(0), -1);
  EXPECT_EQ(model.parent_joint(2), 1);
  EXPECT_FALSE(model.rest_geometry().has_value());  // no shapes at all
  EXPECT_STREQ(ToString(JointType::kContinuous), "continuous");
}

TEST(Model, FinalizeNormalisesAxes) {
  Model model = MakeSmallTree();
  model.joints[0].axis = Vec3(0, 0, 2);
  model.joints[1].axis = Vec3(3, 4, 0);
  model.Finalize();
  EXPECT_TRUE(model.joints[0].axis.isApprox(Vec3::UnitZ(), kTol));
  EXPECT_TRUE(model.joints[1].axis.isApprox(Vec3(0.6, 0.8, 0), kTol));
}

TEST(Model, RootNeedNotBeFirstLink) {
  Model model;
  model.name = "reordered";
  model.links = {MakeLink("tip"), MakeLink("mid"), MakeLink("root")};
  model.joints = {
      MakeJoint("j_tip", JointType::kPrismatic, 1, 0, Vec3::UnitX()),
      MakeJoint("j_mid", JointType::kPrismatic, 2, 1, Vec3::UnitX())};
  model.Finalize();
  EXPECT_EQ(model.root_link, 2);
  EXPECT_EQ(model.joint_order(), (std::vector<int>{1, 0}));
  const auto X = model.ForwardKinematics({{0, 1.0}, {1, 2.0}});
  EXPECT_TRUE(X[0].translation().isApprox(Vec3(3, 0, 0), kTol));
  EXPECT_TRUE(X[1].translation().isApprox(Vec3(2, 0, 0), kTol));
  EXPECT_TRUE(X[2].matrix().isIdentity(kTol));
}

// Random trees with random link order, origins, axes, joint types and
// positions: FK equals the product of origin * motion along each link's path
// from the root, composed here without the model.
TEST(Model, ForwardKinematicsEqualsComposedTransformsOnRandomTrees) {
  for (const unsigned seed : {1u, 2u, 3u, 17u, 2024u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> size_dist(1, 12);
    const int n = size_dist(rng);

    // Tree over logical nodes 0..n-1 (node i > 0 hangs below a node < i),
    // stored at shuffled link indices with shuffled joint order.
    std::vector<int> slot(n);
    std::iota(slot.begin(), slot.end(), 0);
    std::shuffle(slot.begin(), slot.end(), rng);
    Model model;
    model.name = "random";
    model.links.resize(n);
    for (int i = 0; i < n; ++i)
      model.links[slot[i]].name = "l" + std::to_string(i);
    const JointType types[] = {JointType::kFixed, JointType::kRevolute,
                               JointType::kContinuous, JointType::kPrismatic};
    std::vector<int> parent_node(n, -1);
    for (int i = 1; i < n; ++i) {
      parent_node[i] = std::uniform_int_distribution<int>(0, i - 1)(rng);
      Joint joint = MakeJoint("j" + std::to_string(i), types[rng() % 4],
                              slot[parent_node[i]], slot[i],
                              Vec3(unit(rng), unit(rng), unit(rng)) * 3.0);
      joint.origin = MakeTransformRpy(
          Vec3(unit(rng), unit(rng), unit(rng)),
          {kPi * unit(rng), kPi / 2 * unit(rng), kPi * unit(rng)});
      model.joints.push_back(joint);
    }
    std::shuffle(model.joints.begin(), model.joints.end(), rng);
    const Model unnormalised = model;  // the expectation normalises itself
    model.Finalize();
    EXPECT_EQ(model.root_link, slot[0]);

    for (int trial = 0; trial < 5; ++trial) {
      JointPositions q;
      for (size_t j = 0; j < model.joints.size(); ++j) {
        q[static_cast<int>(j)] = 2.0 * kPi * unit(rng);
      }
      const std::vector<Transform> X_ML = model.ForwardKinematics(q);
      ASSERT_EQ(X_ML.size(), static_cast<size_t>(n));
      for (int link = 0; link < n; ++link) {
        // Walk up from the link to the root, prepending each joint's matrix.
        Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
        int at = link;
        while (true) {
          auto it = std::find_if(
              unnormalised.joints.begin(), unnormalised.joints.end(),
              [&](const Joint& j) { return j.child_link == at; });
          if (it == unnormalised.joints.end()) break;
          const int j = static_cast<int>(it - unnormalised.joints.begin());
          const double position = it->is_movable() ? q.at(j) : 0.0;
          expected = JointMatrix(*it, position) * expected;
          at = it->parent_link;
        }
        EXPECT_EQ(at, slot[0]);
        EXPECT_TRUE(X_ML[link].matrix().isApprox(expected, 1e-9))
            << "link " << model.links[link].name << "\n"
            << X_ML[link].matrix() << "\nexpected\n"
            << expected;
      }
    }
    // Missing entries are zero: FK at {} is the product of the origins.
    const std::vector<Transform> rest = model.ForwardKinematics({});
    for (int j : model.joint_order()) {
      const Joint& joint = model.joints[j];
      EXPECT_TRUE(rest[joint.child_link].matrix().isApprox(
          (rest[joint.parent_link] * joint.origin).matrix(), 1e-9));
    }
  }
}

TEST(Model, ForwardKinematicsIgnoresFixedJointEntries) {
  Model model = MakeSmallTree();
  model.joints[2].origin.translation() = Vec3(0, 0, 1);
  model.Finalize();
  const auto X = model.ForwardKinematics({{2, 5.0}, {99, 1.0}});
  EXPECT_TRUE(X[3].translation().isApprox(Vec3(0, 0, 1), kTol));
}

TEST(Model, LinksBelowJoint) {
  Model model = MakeSmallTree();
  model.Finalize();
  EXPECT_EQ(model.LinksBelowJoint(0), (std::vector<int>{1, 2}));
  EXPECT_EQ(model.LinksBelowJoint(1), (std::vector<int>{2}));
  EXPECT_EQ(model.LinksBelowJoint(2), (std::vector<int>{3}));
  ExpectError([&] { model.LinksBelowJoint(3); }, ErrorCode::kUnknownJoint,
              "model \"small\"", Literal("joint index 3 is out of range"));
  ExpectError([&] { model.LinksBelowJoint(-1); }, ErrorCode::kUnknownJoint,
              "model \"small\"", "joint index -1 is out of range");
}

// Finalize must reject and leave the model as it was.
void ExpectFinalizeRejects(Model model, ErrorCode code,
                           const std::string& location,
                           const std::string& message_regex) {
  const Model before = model;
  ExpectError([&] { model.Finalize(); }, code, location, message_regex);
  EXPECT_TRUE(model.joint_order().empty());
  EXPECT_EQ(model.root_link, before.root_link);
  ASSERT_EQ(model.joints.size(), before.joints.size());
  for (size_t j = 0; j < model.joints.size(); ++j) {
    // Bitwise equal (NaN axes included): not normalised.
    EXPECT_EQ(std::memcmp(model.joints[j].axis.data(),
                          before.joints[j].axis.data(), sizeof(Vec3)),
              0)
        << model.joints[j].axis.transpose();
  }
  for (const Link& link : model.links) EXPECT_FALSE(link.body);
}

TEST(ModelFinalize, RejectsEmptyModel) {
  Model model;
  model.name = "empty";
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "model \"empty\"",
                        "no links");
}

TEST(ModelFinalize, RejectsCycleWithoutRoot) {
  Model model;
  model.name = "loop";
  model.links = {MakeLink("a"), MakeLink("b")};
  model.joints = {MakeJoint("ab", JointType::kFixed, 0, 1),
                  MakeJoint("ba", JointType::kFixed, 1, 0)};
  ExpectFinalizeRejects(model, ErrorCode::kCycle, "model \"loop\"",
                        "^no root link");
}

TEST(ModelFinalize, RejectsCycleBesideRoot) {
  Model model;
  model.name = "loop";
  model.links = {MakeLink("root"), MakeLink("a"), MakeLink("b")};
  model.joints = {MakeJoint("ab", JointType::kFixed, 1, 2),
                  MakeJoint("ba", JointType::kFixed, 2, 1)};
  ExpectFinalizeRejects(model, ErrorCode::kCycle, "link \"a\"", "cycle");
}

TEST(ModelFinalize, RejectsParentEqualToChild) {
  Model model = MakeSmallTree();
  model.joints[1].child_link = 1;
  ExpectFinalizeRejects(model, ErrorCode::kCycle, "joint \"j_b\"",
                        "the same link");
}

TEST(ModelFinalize, RejectsTwoRoots) {
  Model model = MakeSmallTree();
  model.links.push_back(MakeLink("island"));
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "model \"small\"",
                        Literal("2 root links (links that are no joint's "
                                "child): \"base\", \"island\""));
}

TEST(ModelFinalize, RejectsMissingLinks) {
  Model model = MakeSmallTree();
  model.joints[1].child_link = 7;
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "joint \"j_b\"",
                        "^child link index 7 is out of range");
  model = MakeSmallTree();
  model.joints[0].parent_link = -1;
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "joint \"j_a\"",
                        "^parent link index -1 is out of range");
}

TEST(ModelFinalize, RejectsLinkWithTwoParents) {
  Model model = MakeSmallTree();
  model.joints[2].child_link = 2;  // b is also below j_b
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "joint \"j_c\"",
                        "already the child of joint \"j_b\"");
}

TEST(ModelFinalize, RejectsDuplicateNames) {
  Model model = MakeSmallTree();
  model.links[3].name = "a";
  ExpectFinalizeRejects(model, ErrorCode::kDuplicateName, "link \"a\"",
                        "^link name \"a\" is defined twice");
  model = MakeSmallTree();
  model.joints[2].name = "j_a";
  ExpectFinalizeRejects(model, ErrorCode::kDuplicateName, "joint \"j_a\"",
                        "^joint name \"j_a\" is defined twice");
}

TEST(ModelFinalize, RejectsBadLimits) {
  Model model = MakeSmallTree();
  model.joints[0].lower = 2.0;
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "joint \"j_a\"",
                        "^lower limit 2 is above upper limit 1$");
  model = MakeSmallTree();
  model.joints[0].upper = std::nan("");
  ExpectFinalizeRejects(model, ErrorCode::kNotANumber, "joint \"j_a\"",
                        "not finite");
}

TEST(ModelFinalize, RejectsBadAxes) {
  Model model = MakeSmallTree();
  model.joints[1].axis = Vec3::Zero();
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "joint \"j_b\"",
                        Literal("axis [0, 0, 0] is zero"));
  model = MakeSmallTree();
  model.joints[0].axis = Vec3(0, std::nan(""), 1);
  ExpectFinalizeRejects(model, ErrorCode::kNotANumber, "joint \"j_a\"",
                        "^axis .* is not finite$");
  // A fixed joint's axis is unused: zero is accepted.
  model = MakeSmallTree();
  model.joints[2].axis = Vec3::Zero();
  EXPECT_NO_THROW(model.Finalize());
}

TEST(ModelFinalize, RejectsBadOrigin) {
  Model model = MakeSmallTree();
  model.joints[2].origin.linear() *= 2.0;
  ExpectFinalizeRejects(model, ErrorCode::kBadValue, "joint \"j_c\"", "origin");
}

TEST(ModelFinalize, MessageNamesSourceWhenKnown) {
  Model model = MakeSmallTree();
  model.source = "robots/small.urdf";
  model.joints[0].lower = 5.0;
  ExpectFinalizeRejects(model, ErrorCode::kBadValue,
                        "robots/small.urdf, joint \"j_a\"", "lower limit");
}

TEST(ModelFinalize, BadShapeNamesLink) {
  Model model = MakeSmallTree();
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = Vec3(1, -1, 1);
  model.links[2].shapes.push_back(box);
  ExpectError([&] { model.Finalize(); }, ErrorCode::kBadValue,
              "model \"small\", link \"b\", shape 0", "size");
}

Shape UnitBox(const Vec3& center) {
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = Vec3(1, 1, 1);
  box.origin.translation() = center;
  return box;
}

TEST(Model, FinalizeBuildsBodiesAndRestGeometry) {
  Model model = MakeSmallTree();
  model.joints[0].origin.translation() = Vec3(2, 0, 0);  // a at x = 2
  model.joints[1].origin.translation() = Vec3(0, 0, 1);  // b 1 above a
  model.links[0].shapes.push_back(UnitBox(Vec3::Zero()));
  model.links[2].shapes.push_back(UnitBox(Vec3::Zero()));
  model.links[2].shapes.push_back(UnitBox(Vec3(0, 1, 0)));
  model.Finalize();

  ASSERT_TRUE(model.links[0].body);
  ASSERT_TRUE(model.links[0].geometry.has_value());
  EXPECT_FALSE(model.links[1].body);  // no shapes, no body
  EXPECT_FALSE(model.links[1].geometry.has_value());
  ASSERT_TRUE(model.links[2].geometry.has_value());
  const size_t box_triangles = model.links[0].body->num_triangles();
  EXPECT_GE(box_triangles, 12u);
  EXPECT_EQ(model.links[2].body->num_triangles(), 2 * box_triangles);
  EXPECT_EQ(model.num_triangles(), 3 * box_triangles);

  // Link b's own set is in its frame: two boxes stacked along y.
  const Aabb3& b = model.links[2].geometry->aabb3;
  EXPECT_TRUE(b.min.isApprox(Vec3(-0.5, -0.5, -0.5), kTol));
  EXPECT_TRUE(b.max.isApprox(Vec3(0.5, 1.5, 0.5), kTol));

  // The rest geometry poses b at (2, 0, 1) and merges it with the base box.
  ASSERT_TRUE(model.rest_geometry().has_value());
  const GeometrySet& rest = *model.rest_geometry();
  EXPECT_TRUE(rest.position.isZero(kTol));
  EXPECT_TRUE(rest.aabb3.min.isApprox(Vec3(-0.5, -0.5, -0.5), kTol))
      << rest.aabb3.min.transpose();
  EXPECT_TRUE(rest.aabb3.max.isApprox(Vec3(2.5, 1.5, 1.5), kTol))
      << rest.aabb3.max.transpose();
}

TEST(Model, RestGeometryFollowsRotatedJointOrigins) {
  Model model;
  model.name = "arm";
  model.links = {MakeLink("base"), MakeLink("arm")};
  model.joints = {MakeJoint("j", JointType::kRevolute, 0, 1)};
  model.joints[0].origin = MakeTransformRpy(Vec3(0, 0, 1), {0, 0, kPi / 2});
  Shape bar = UnitBox(Vec3(1, 0, 0));
  bar.size = Vec3(2, 0.2, 0.2);  // along the arm's x, from 0 to 2
  model.links[1].shapes.push_back(bar);
  model.Finalize();
  ASSERT_TRUE(model.rest_geometry().has_value());
  // Yaw 90 degrees turns the arm's x into the model's y.
  const Aabb3& box = model.rest_geometry()->aabb3;
  EXPECT_TRUE(box.min.isApprox(Vec3(-0.1, 0, 0.9), 1e-9))
      << box.min.transpose();
  EXPECT_TRUE(box.max.isApprox(Vec3(0.1, 2, 1.1), 1e-9)) << box.max.transpose();
}

}  // namespace
}  // namespace semap

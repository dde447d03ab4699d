// SPDX-License-Identifier: Apache-2.0
// Model: an object description (paper 3.4) shared by all its instances —
// class name, links with their shapes in the link frame, joints forming a
// tree rooted at one base link, and the per-link geometry sets computed once.
// Forward kinematics maps joint positions to link poses in the model frame.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/pose.h"
#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh.h"

namespace semap {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };
const char* ToString(JointType type);

struct Link {
  std::string name;
  std::vector<Shape> shapes;  // collision geometry, in the link frame
  /** Union of the shapes' meshes in the link frame; empty if no shapes. */
  std::shared_ptr<const TriangleMesh> body;
  /** Geometry kinds of `body` in the link frame; absent if no shapes. */
  std::optional<GeometrySet> geometry;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  // index into Model::links
  int child_link = -1;
  Transform origin = Transform::Identity();  // X_parent_jointframe
  Vec3 axis = Vec3::UnitX();                 // unit, in the joint frame
  double lower = 0.0;                        // limits (revolute, prismatic)
  double upper = 0.0;
  bool has_limits = false;

  bool is_movable() const { return type != JointType::kFixed; }
};

/**
 * Joint position for each movable joint, by joint index into Model::joints.
 * Missing entries are 0.
 */
using JointPositions = std::unordered_map<int, double>;

class Model {
 public:
  // Copyable and movable value type.
  Model() = default;
  Model(const Model&) = default;
  Model& operator=(const Model&) = default;
  Model(Model&&) = default;
  Model& operator=(Model&&) = default;

  std::string name;
  std::string class_name;
  std::string source;  // URDF path or scene location, for messages
  std::vector<Link> links;
  std::vector<Joint> joints;
  int root_link = 0;
  /** Non-fatal import notes (dropped shapes, parser warnings), in order. */
  std::vector<std::string> warnings;

  std::optional<int> FindLink(const std::string& link_name) const;
  std::optional<int> FindJoint(const std::string& joint_name) const;
  int num_movable_joints() const;
  size_t num_triangles() const;

  /**
   * Checks the tree (one root, every link reached once, joint links in range,
   * unit axes, lower <= upper, unique names), then tessellates shapes into
   * link bodies and computes their geometry sets, the topological order and
   * the rest geometry. Call once after filling links and joints; non-zero
   * axes are normalised. On failure the model is left unchanged.
   * @throws Error kBadValue / kNotANumber / kCycle / kDuplicateName /
   * kBadMesh naming the model, link or joint.
   */
  void Finalize();

  /** Joint indices ordered so that each joint's parent link is posed first. */
  const std::vector<int>& joint_order() const { return joint_order_; }
  /** Joint whose child is link i, or -1 for the root. */
  int parent_joint(int link) const { return parent_joint_[link]; }
  /**
   * Links below joint j, j's child included, in ascending index order.
   * @throws Error kUnknownJoint when j is not a joint index.
   */
  std::vector<int> LinksBelowJoint(int joint) const;

  /**
   * X_ML for each link at the given configuration (root link at identity).
   * Entries of `q` for fixed joints or indices that are not joints are
   * ignored; positions are not clamped to the limits.
   * @pre Finalize() has succeeded and the positions are finite.
   */
  std::vector<Transform> ForwardKinematics(const JointPositions& q) const;

  /** The joint's motion: rotation about, or translation along, its axis. */
  static Transform JointMotion(const Joint& joint, double position);

  /** Whole-object geometry in the model frame at the zero configuration. */
  const std::optional<GeometrySet>& rest_geometry() const {
    return rest_geometry_;
  }

 private:
  std::vector<int> joint_order_;
  std::vector<int> parent_joint_;
  std::optional<GeometrySet> rest_geometry_;
};

}  // namespace semap

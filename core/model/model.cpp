// SPDX-License-Identifier: Apache-2.0
// Model validation and kinematics: Finalize() checks the link/joint tree and
// computes everything derived from it (link bodies and geometry sets, the
// topological joint order, the rest geometry) into locals before committing,
// so a model that fails validation is left as it was; forward kinematics
// composes X_M,child = X_M,parent * origin * motion(q) in that order.
#include "core/model/model.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "core/common/error.h"

namespace semap {
namespace {

// Axes shorter than this cannot be normalised.
constexpr double kMinAxisNorm = 1e-9;

std::string Quote(const std::string& s) {
  return "\"" + s + "\"";
}

// Where the model is: its source file when known, else its name.
std::string ModelLocation(const Model& model) {
  if (!model.source.empty()) return model.source;
  return "model " + Quote(model.name);
}

std::string LinkLocation(const Model& model, const std::string& link) {
  return ModelLocation(model) + ", link " + Quote(link);
}

std::string JointLocation(const Model& model, const std::string& joint) {
  return ModelLocation(model) + ", joint " + Quote(joint);
}

std::string FormatVec(const Vec3& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

// Name of a link index for messages, tolerant of bad indices.
std::string LinkName(const Model& model, int index) {
  if (index < 0 || index >= static_cast<int>(model.links.size())) {
    std::ostringstream os;  // not "#" + to_string: g++ 12 -Wrestrict noise
    os << "#" << index;
    return os.str();
  }
  return Quote(model.links[index].name);
}

}  // namespace

const char* ToString(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

std::optional<int> Model::FindLink(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> Model::FindJoint(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return std::nullopt;
}

int Model::num_movable_joints() const {
  return static_cast<int>(
      std::count_if(joints.begin(), joints.end(),
                    [](const Joint& j) { return j.is_movable(); }));
}

size_t Model::num_triangles() const {
  size_t n = 0;
  for (const Link& link : links) {
    if (link.body) n += link.body->num_triangles();
  }
  return n;
}

void Model::Finalize() {
  const int num_links = static_cast<int>(links.size());
  const int num_joints = static_cast<int>(joints.size());
  if (num_links == 0) {
    throw Error(ErrorCode::kBadValue, ModelLocation(*this),
                "the model has no links; at least one (the root) is needed");
  }

  // Unique names.
  {
    std::unordered_map<std::string, int> seen;
    for (int i = 0; i < num_links; ++i) {
      const std::string& n = links[i].name;
      if (n.empty()) {
        throw Error(ErrorCode::kBadValue,
                    ModelLocation(*this) + ", link #" + std::to_string(i),
                    "the link has an empty name");
      }
      if (auto [it, fresh] = seen.emplace(n, i); !fresh) {
        throw Error(ErrorCode::kDuplicateName, LinkLocation(*this, n),
                    "link name " + Quote(n) + " is defined twice (links #" +
                        std::to_string(it->second) + " and #" +
                        std::to_string(i) + ")");
      }
    }
    seen.clear();
    for (int j = 0; j < num_joints; ++j) {
      const std::string& n = joints[j].name;
      if (n.empty()) {
        throw Error(ErrorCode::kBadValue,
                    ModelLocation(*this) + ", joint #" + std::to_string(j),
                    "the joint has an empty name");
      }
      if (auto [it, fresh] = seen.emplace(n, j); !fresh) {
        throw Error(ErrorCode::kDuplicateName, JointLocation(*this, n),
                    "joint name " + Quote(n) + " is defined twice (joints #" +
                        std::to_string(it->second) + " and #" +
                        std::to_string(j) + ")");
      }
    }
  }

  // Per-joint checks; axes are normalised in a copy committed at the end.
  std::vector<Vec3> axes(num_joints);
  std::vector<int> parent_joint(num_links, -1);
  std::vector<std::vector<int>> child_joints(num_links);
  for (int j = 0; j < num_joints; ++j) {
    const Joint& joint = joints[j];
    const std::string where = JointLocation(*this, joint.name);
    for (const auto& [role, index] : {std::pair{"parent", joint.parent_link},
                                      std::pair{"child", joint.child_link}}) {
      if (index < 0 || index >= num_links) {
        throw Error(ErrorCode::kBadValue, where,
                    std::string(role) + " link index " + std::to_string(index) +
                        " is out of range (the model has " +
                        std::to_string(num_links) + " links)");
      }
    }
    if (joint.parent_link == joint.child_link) {
      throw Error(ErrorCode::kCycle, where,
                  "the joint's parent and child are the same link " +
                      LinkName(*this, joint.child_link));
    }
    if (!IsValidTransform(joint.origin)) {
      throw Error(ErrorCode::kBadValue, where,
                  "the joint origin is not a finite rigid transform");
    }
    if (!WithinCoordinateLimit(joint.origin.translation())) {
      throw Error(ErrorCode::kTooLarge, where,
                  "the joint origin " + FormatVec(joint.origin.translation()) +
                      " is beyond the coordinate limit of +-1e9 m");
    }
    const Vec3& axis = joint.axis;
    if (!axis.allFinite()) {
      if (joint.is_movable()) {
        throw Error(ErrorCode::kNotANumber, where,
                    "axis " + FormatVec(axis) + " is not finite");
      }
      axes[j] = Vec3::UnitX();
    } else if (axis.norm() < kMinAxisNorm) {
      if (joint.is_movable()) {
        throw Error(ErrorCode::kBadValue, where,
                    "axis " + FormatVec(axis) + " is zero; a " +
                        ToString(joint.type) + " joint needs a direction");
      }
      axes[j] = Vec3::UnitX();  // unused by fixed joints
    } else {
      axes[j] = axis.normalized();
    }
    if (joint.has_limits) {
      if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper)) {
        std::ostringstream os;
        os << "limits [" << joint.lower << ", " << joint.upper
           << "] are not finite";
        throw Error(ErrorCode::kNotANumber, where, os.str());
      }
      if (joint.lower > joint.upper) {
        std::ostringstream os;
        os << "lower limit " << joint.lower << " is above upper limit "
           << joint.upper;
        throw Error(ErrorCode::kBadValue, where, os.str());
      }
    }
    const int child = joint.child_link;
    if (parent_joint[child] != -1) {
      throw Error(ErrorCode::kBadValue, where,
                  "link " + LinkName(*this, child) +
                      " is already the child of joint " +
                      Quote(joints[parent_joint[child]].name) +
                      "; a link may have one parent joint only");
    }
    parent_joint[child] = j;
    child_joints[joint.parent_link].push_back(j);
  }

  // Exactly one root.
  std::vector<int> roots;
  for (int i = 0; i < num_links; ++i) {
    if (parent_joint[i] == -1) roots.push_back(i);
  }
  if (roots.empty()) {
    throw Error(ErrorCode::kCycle, ModelLocation(*this),
                "no root link: every link is the child of a joint, so the "
                "joints form a cycle");
  }
  if (roots.size() > 1) {
    std::string names;
    for (size_t r = 0; r < roots.size() && r < 5; ++r) {
      if (r) names += ", ";
      names += LinkName(*this, roots[r]);
    }
    if (roots.size() > 5) names += ", ...";
    throw Error(ErrorCode::kBadValue, ModelLocation(*this),
                std::to_string(roots.size()) +
                    " root links (links that are no joint's child): " + names +
                    "; a model needs exactly one root");
  }
  const int root = roots.front();

  // Topological order: joints in depth-first preorder from the root (so a
  // model whose links are numbered that way gets 0, 1, 2, ...). Links not
  // reached lie on a cycle: each has one parent, yet the chain never meets
  // the root.
  std::vector<int> order;
  order.reserve(num_joints);
  std::vector<char> reached(num_links, 0);
  reached[root] = 1;
  std::vector<int> stack(child_joints[root].rbegin(),
                         child_joints[root].rend());
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const int child = joints[j].child_link;
    reached[child] = 1;
    stack.insert(stack.end(), child_joints[child].rbegin(),
                 child_joints[child].rend());
  }
  for (int i = 0; i < num_links; ++i) {
    if (!reached[i]) {
      throw Error(ErrorCode::kCycle, LinkLocation(*this, links[i].name),
                  "the link is not connected to the root link " +
                      LinkName(*this, root) +
                      ": its chain of parent joints forms a cycle");
    }
  }

  // Bodies and geometry sets.
  std::vector<std::shared_ptr<const TriangleMesh>> bodies(num_links);
  std::vector<std::optional<GeometrySet>> sets(num_links);
  for (int i = 0; i < num_links; ++i) {
    const Link& link = links[i];
    if (link.shapes.empty()) continue;
    auto body = std::make_shared<TriangleMesh>();
    for (size_t s = 0; s < link.shapes.size(); ++s) {
      try {
        body->Append(Tessellate(link.shapes[s]), Transform::Identity());
      } catch (const Error& e) {
        throw Error(
            e.code(),
            LinkLocation(*this, link.name) + ", shape " + std::to_string(s),
            e.what());
      }
    }
    if (body->empty()) {
      throw Error(ErrorCode::kBadMesh, LinkLocation(*this, link.name),
                  "the link's shapes tessellate to an empty mesh");
    }
    try {
      sets[i] = ComputeGeometrySet(body);
    } catch (const Error& e) {
      throw Error(e.code(), LinkLocation(*this, link.name), e.what());
    }
    bodies[i] = std::move(body);
  }

  // Rest geometry: each link's set posed at the zero configuration. Joint
  // motion is the identity at zero, so the poses are products of origins.
  std::vector<Transform> X_ML(num_links, Transform::Identity());
  for (int j : order) {
    X_ML[joints[j].child_link] = X_ML[joints[j].parent_link] * joints[j].origin;
  }
  std::optional<GeometrySet> rest;
  try {
    std::vector<GeometrySet> posed;
    for (int i = 0; i < num_links; ++i) {
      if (sets[i]) posed.push_back(TransformGeometrySet(*sets[i], X_ML[i]));
    }
    if (!posed.empty()) {
      std::vector<const GeometrySet*> parts;
      parts.reserve(posed.size());
      for (const GeometrySet& set : posed) parts.push_back(&set);
      rest = MergeGeometrySets(parts, Vec3::Zero());
    }
  } catch (const Error& e) {
    throw Error(e.code(), ModelLocation(*this), e.what());
  }

  // Commit; nothing below can fail.
  for (int j = 0; j < num_joints; ++j) joints[j].axis = axes[j];
  for (int i = 0; i < num_links; ++i) {
    links[i].body = std::move(bodies[i]);
    links[i].geometry = std::move(sets[i]);
  }
  root_link = root;
  joint_order_ = std::move(order);
  parent_joint_ = std::move(parent_joint);
  rest_geometry_ = std::move(rest);
}

std::vector<int> Model::LinksBelowJoint(int joint) const {
  if (joint < 0 || joint >= static_cast<int>(joints.size())) {
    throw Error(ErrorCode::kUnknownJoint, ModelLocation(*this),
                "joint index " + std::to_string(joint) +
                    " is out of range (the model has " +
                    std::to_string(joints.size()) + " joints)");
  }
  const int num_links = static_cast<int>(links.size());
  std::vector<std::vector<int>> children(num_links);
  for (const Joint& j : joints) {
    if (j.parent_link >= 0 && j.parent_link < num_links) {
      children[j.parent_link].push_back(j.child_link);
    }
  }
  std::vector<int> below;
  std::vector<char> seen(num_links, 0);
  std::vector<int> stack{joints[joint].child_link};
  while (!stack.empty()) {
    const int link = stack.back();
    stack.pop_back();
    if (link < 0 || link >= num_links || seen[link]) continue;
    seen[link] = 1;
    below.push_back(link);
    for (int c : children[link]) stack.push_back(c);
  }
  std::sort(below.begin(), below.end());
  return below;
}

std::vector<Transform> Model::ForwardKinematics(const JointPositions& q) const {
  std::vector<Transform> X_ML(links.size(), Transform::Identity());
  for (int j : joint_order_) {
    const Joint& joint = joints[j];
    double position = 0.0;
    if (joint.is_movable()) {
      if (auto it = q.find(j); it != q.end()) position = it->second;
    }
    X_ML[joint.child_link] =
        X_ML[joint.parent_link] * joint.origin * JointMotion(joint, position);
  }
  return X_ML;
}

Transform Model::JointMotion(const Joint& joint, double position) {
  Transform X = Transform::Identity();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(position, joint.axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = position * joint.axis;
      break;
    case JointType::kFixed:
      break;
  }
  return X;
}

}  // namespace semap

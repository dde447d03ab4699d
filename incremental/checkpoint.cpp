// SPDX-License-Identifier: Apache-2.0
#include "incremental/checkpoint.h"

#include <algorithm>
#include <array>

#include <nlohmann/json.hpp>

#include "core/scene/scene_world.h"
#include "incremental/update_batch.h"

namespace semap::incremental {
namespace {

using nlohmann::json;

json MatrixJson(const Transform& X) {
  json m = json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m.push_back(X.matrix()(r, c));
  }
  return m;
}

Transform MatrixOf(const json& m, const std::string& where) {
  if (!m.is_array() || m.size() != 12) {
    throw Error(ErrorCode::kParse, where, "a pose must be 12 numbers");
  }
  Transform X = Transform::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const json& v = m[static_cast<size_t>(4 * r + c)];
      if (!v.is_number()) {
        throw Error(ErrorCode::kParse, where, "a pose must be 12 numbers");
      }
      X.matrix()(r, c) = v.get<double>();
    }
  }
  return X;
}

InstanceDesc Describe(const World& world, InstanceId id) {
  const Instance& inst = world.instance(id);
  const FrameTree& frames = world.frame_tree();
  const Model& model = world.model(inst.model());
  InstanceDesc d;
  d.name = inst.name();
  d.model = model.name;
  d.parent = frames.name(frames.parent(inst.frame()));
  d.pose = frames.relative_pose(inst.frame());
  d.pose_form = PoseForm::kQuat;
  const std::vector<double>& q = inst.joint_positions();
  for (size_t j = 0; j < q.size(); ++j) {
    if (model.joints[j].is_movable()) d.joints[model.joints[j].name] = q[j];
  }
  return d;
}

int Depth(const FrameTree& frames, FrameId f) {
  int depth = 0;
  while (!frames.is_root(f)) {
    f = frames.parent(f);
    ++depth;
  }
  return depth;
}

// Instance frames whose cached world pose differs from the composition of
// their parent's world pose and their relative pose, parents first.
std::vector<std::pair<std::string, Transform>> ExactWorldPoses(
    const World& world) {
  const FrameTree& frames = world.frame_tree();
  std::vector<std::pair<int, InstanceId>> ids;
  for (InstanceId id : world.instances()) {
    const FrameId f = world.instance(id).frame();
    const FrameId p = frames.parent(f);
    const Transform composed =
        frames.is_root(p) ? frames.relative_pose(f)
                          : Transform(frames.world_pose(p) *
                                      frames.relative_pose(f));
    if (composed.matrix() != frames.world_pose(f).matrix()) {
      ids.emplace_back(Depth(frames, f), id);
    }
  }
  std::stable_sort(ids.begin(), ids.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<std::string, Transform>> out;
  for (const auto& [depth, id] : ids) {
    out.emplace_back(world.instance(id).name(), world.world_pose(id));
  }
  return out;
}

const json& Field(const json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) {
    throw Error(ErrorCode::kParse, where,
                std::string("the checkpoint has no \"") + key + "\"");
  }
  return *it;
}

std::string Str(const json& j, const std::string& where) {
  if (!j.is_string()) {
    throw Error(ErrorCode::kParse, where, "a name must be a string");
  }
  return j.get<std::string>();
}

}  // namespace

Checkpoint TakeCheckpoint(const SceneDescription& base, const Engine& engine) {
  Checkpoint c;
  c.scene = base;
  c.scene.instances.clear();
  const World& world = engine.world();
  for (InstanceId id : world.instances()) {
    c.scene.instances.push_back(Describe(world, id));
  }
  c.scene.relations = engine.spec_descs();
  c.world_poses = ExactWorldPoses(world);
  c.resume = engine.Checkpoint();
  return c;
}

World RestoreWorld(const Checkpoint& checkpoint) {
  World world = BuildWorld(checkpoint.scene);
  for (const auto& [name, X_WI] : checkpoint.world_poses) {
    const std::optional<InstanceId> id = world.FindInstance(name);
    if (!id) {
      throw Error(ErrorCode::kUnknownFrame, "checkpoint world_poses",
                  "no instance named \"" + name + "\"");
    }
    world.RestoreWorldPose(world.instance(*id).frame(), X_WI);
  }
  return world;
}

std::string CheckpointToJson(const Checkpoint& checkpoint) {
  json j;
  j["checkpoint"] = 1;
  j["seq"] = checkpoint.resume.seq;
  json& instances = j["instances"] = json::array();
  for (const InstanceDesc& d : checkpoint.scene.instances) {
    json i;
    i["name"] = d.name;
    i["model"] = d.model;
    i["parent"] = d.parent;
    i["pose"] = MatrixJson(d.pose);
    i["joints"] = json::object();
    for (const auto& [name, q] : d.joints) i["joints"][name] = q;
    instances.push_back(std::move(i));
  }
  json& relations = j["relations"] = json::array();
  for (const RelationSpecDesc& r : checkpoint.scene.relations) {
    relations.push_back(json::parse(RelationToJson(r)));
  }
  json& poses = j["world_poses"] = json::array();
  for (const auto& [name, X] : checkpoint.world_poses) {
    poses.push_back(json::array({name, MatrixJson(X)}));
  }
  json& facts = j["facts"] = json::array();
  for (const ChangeLine& f : checkpoint.resume.facts) {
    facts.push_back(json::array(
        {f.rel, f.subject, f.object,
         f.value ? json(*f.value) : json(nullptr), f.label}));
  }
  return j.dump();
}

Checkpoint CheckpointFromJson(const std::string& text,
                              const SceneDescription& base,
                              const std::string& where) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("checkpoint", 0) != 1) {
    throw Error(ErrorCode::kParse, where, "not a semap checkpoint document");
  }
  Checkpoint c;
  c.scene = base;
  c.scene.instances.clear();
  c.scene.relations.clear();
  const json& seq = Field(j, "seq", where);
  if (!seq.is_number_unsigned()) {
    throw Error(ErrorCode::kParse, where, "seq must be a count");
  }
  c.resume.seq = seq.get<uint64_t>();
  for (const json& i : Field(j, "instances", where)) {
    InstanceDesc d;
    d.name = Str(Field(i, "name", where), where);
    d.model = Str(Field(i, "model", where), where);
    d.parent = Str(Field(i, "parent", where), where);
    d.pose = MatrixOf(Field(i, "pose", where), where + " instance " + d.name);
    d.pose_form = PoseForm::kQuat;
    for (const auto& [name, q] : Field(i, "joints", where).items()) {
      if (!q.is_number()) {
        throw Error(ErrorCode::kParse, where, "a joint value must be a number");
      }
      d.joints[name] = q.get<double>();
    }
    c.scene.instances.push_back(std::move(d));
  }
  for (const json& r : Field(j, "relations", where)) {
    Expected<RelationSpecDesc> desc = ParseRelationJson(r.dump(), where);
    if (!desc) throw Error(desc.errors().front());
    c.scene.relations.push_back(std::move(*desc));
  }
  for (const json& p : Field(j, "world_poses", where)) {
    if (!p.is_array() || p.size() != 2) {
      throw Error(ErrorCode::kParse, where, "a world pose is [name, pose]");
    }
    c.world_poses.emplace_back(Str(p[0], where), MatrixOf(p[1], where));
  }
  for (const json& f : Field(j, "facts", where)) {
    if (!f.is_array() || f.size() != 5 || !(f[3].is_number() || f[3].is_null())) {
      throw Error(ErrorCode::kParse, where,
                  "a fact is [rel, subject, object, value, label]");
    }
    ChangeLine l;
    l.seq = c.resume.seq;
    l.rel = Str(f[0], where);
    l.subject = Str(f[1], where);
    l.object = Str(f[2], where);
    if (f[3].is_number()) l.value = f[3].get<double>();
    l.label = Str(f[4], where);
    c.resume.facts.push_back(std::move(l));
  }
  return c;
}

}  // namespace semap::incremental

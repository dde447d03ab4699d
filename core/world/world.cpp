// SPDX-License-Identifier: Apache-2.0
// World: model library, instance slots and their frames, joint updates that
// touch only the link frames below the changed joints, removal that keeps
// attached objects in place, and the version-checked world geometry cache.
#include "core/world/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace semap {

namespace {

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool HasLimits(const Joint& j) {
  return j.has_limits &&
         (j.type == JointType::kRevolute || j.type == JointType::kPrismatic);
}

Transform LinkPose(const Joint& joint, double q) {
  return joint.origin * Model::JointMotion(joint, q);
}

}  // namespace

World::World() = default;
World::~World() = default;

void World::Reserve(size_t num_instances) {
  frames_.Reserve(num_instances + 1);
  instances_.reserve(num_instances);
  generation_.reserve(num_instances);
  alive_.reserve(num_instances);
  caches_.reserve(num_instances);
  frame_owner_.reserve(num_instances + 1);
}

// ---- Models --------------------------------------------------------------

Expected<ModelId> World::AddModel(Model model) {
  const std::string location = "AddModel(" + Quoted(model.name) + ")";
  if (model.name.empty()) {
    return ErrorInfo{ErrorCode::kBadValue, location,
                     "a model name must not be empty"};
  }
  if (model_index_.count(model.name) != 0) {
    return ErrorInfo{ErrorCode::kDuplicateName, location,
                     "a model named " + Quoted(model.name) +
                         " is already in the library"};
  }
  if (model.links.empty()) {
    return ErrorInfo{ErrorCode::kBadValue, location, "the model has no links"};
  }
  // Finalize() fills the joint order and every link's geometry; without it
  // the model cannot be used.
  bool finalized = model.joint_order().size() == model.joints.size();
  for (const Link& link : model.links) {
    if (!link.shapes.empty() && !link.geometry) finalized = false;
  }
  const int num_links = static_cast<int>(model.links.size());
  if (model.root_link < 0 || model.root_link >= num_links) finalized = false;
  for (const Joint& j : model.joints) {
    if (j.parent_link < 0 || j.parent_link >= num_links || j.child_link < 0 ||
        j.child_link >= num_links) {
      finalized = false;
    }
  }
  if (!finalized) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "model " + Quoted(model.name) +
                         " was not finalized; call Model::Finalize() first"};
  }

  ModelEntry entry;
  entry.joint_of_child.assign(num_links, -1);
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j) {
    entry.joint_of_child[model.joints[j].child_link] = j;
  }
  entry.link_order.push_back(model.root_link);
  for (int j : model.joint_order()) {
    entry.link_order.push_back(model.joints[j].child_link);
  }
  for (const Link& link : model.links) {
    if (link.geometry) entry.has_geometry = true;
  }
  if (!model.class_name.empty()) taxonomy_.EnsureClass(model.class_name);
  const uint32_t index = static_cast<uint32_t>(models_.size());
  model_index_.emplace(model.name, index);
  entry.model = std::make_unique<const Model>(std::move(model));
  models_.push_back(std::move(entry));
  return ModelId::FromIndex(index, 0);
}

std::optional<ModelId> World::FindModel(const std::string& name) const {
  auto it = model_index_.find(name);
  if (it == model_index_.end()) return std::nullopt;
  return ModelId::FromIndex(it->second, 0);
}

const Model& World::model(ModelId id) const {
  SEMAP_DEMAND(id.is_valid() && id.index() < models_.size());
  return *models_[id.index()].model;
}

// ---- Frames --------------------------------------------------------------

void World::SetOwner(FrameId frame, uint32_t instance) {
  if (frame_owner_.size() <= frame.index()) {
    frame_owner_.resize(frame.index() + 1, kNone);
  }
  frame_owner_[frame.index()] = instance;
}

std::optional<InstanceId> World::instance_of(FrameId frame) const {
  if (!frames_.contains(frame) || frame.index() >= frame_owner_.size()) {
    return std::nullopt;
  }
  const uint32_t owner = frame_owner_[frame.index()];
  if (owner == kNone) return std::nullopt;
  return InstanceId::FromIndex(owner, generation_[owner]);
}

Expected<void> World::CheckMovableFrame(FrameId frame,
                                        const std::string& location) const {
  if (!frames_.contains(frame)) {
    return ErrorInfo{ErrorCode::kUnknownFrame, location,
                     "the frame id does not exist (stale or invalid)"};
  }
  if (frames_.is_root(frame)) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "the root frame \"map\" cannot be moved"};
  }
  if (auto owner = instance_of(frame)) {
    const Instance& inst = instances_[owner->index()];
    if (inst.frame_ != frame) {
      return ErrorInfo{ErrorCode::kInvalidState, location,
                       "frame " + Quoted(frames_.name(frame)) +
                           " is a link frame of instance " +
                           Quoted(inst.name_) +
                           "; it follows its joint (use SetJointPositions, "
                           "or move the instance frame)"};
    }
  }
  return {};
}

Expected<FrameId> World::AddFrame(const std::string& name, FrameId parent,
                                  const Transform& X_PF) {
  auto added = frames_.AddFrame(name, parent, X_PF);
  if (added) SetOwner(*added, kNone);
  return added;
}

Expected<void> World::RemoveFrame(FrameId frame) {
  const std::string location =
      frames_.contains(frame) ? "RemoveFrame(" + Quoted(frames_.name(frame)) +
                                    ")"
                              : std::string("RemoveFrame");
  if (!frames_.contains(frame)) {
    return ErrorInfo{ErrorCode::kUnknownFrame, location,
                     "the frame id does not exist (stale or invalid)"};
  }
  if (frames_.is_root(frame)) {
    return ErrorInfo{ErrorCode::kInvalidState, location,
                     "the root frame \"map\" cannot be removed"};
  }
  for (FrameId f : frames_.Subtree(frame)) {
    if (auto owner = instance_of(f)) {
      return ErrorInfo{
          ErrorCode::kInvalidState, location,
          "frame " + Quoted(frames_.name(f)) + " belongs to instance " +
              Quoted(instances_[owner->index()].name_) +
              "; remove the instance or move it out of the subtree first"};
    }
  }
  auto removed = frames_.RemoveSubtree(frame);
  SEMAP_DEMAND(removed.has_value());
  return {};
}

Expected<void> World::SetPose(FrameId frame, const Transform& X_PF) {
  const std::string location =
      frames_.contains(frame) ? "SetPose(" + Quoted(frames_.name(frame)) + ")"
                              : std::string("SetPose");
  if (auto ok = CheckMovableFrame(frame, location); !ok) return ok;
  return frames_.SetRelativePose(frame, X_PF);
}

Expected<void> World::SetWorldPose(FrameId frame, const Transform& X_WF) {
  const std::string location =
      frames_.contains(frame)
          ? "SetWorldPose(" + Quoted(frames_.name(frame)) + ")"
          : std::string("SetWorldPose");
  if (auto ok = CheckMovableFrame(frame, location); !ok) return ok;
  return frames_.SetWorldPose(frame, X_WF);
}

void World::RestoreWorldPose(FrameId frame, const Transform& X_WF) {
  frames_.RestoreWorldPose(frame, X_WF);
}

Expected<void> World::SetPose(InstanceId instance, const Transform& X_PI) {
  if (auto ok = CheckInstance(instance, "SetPose"); !ok) return ok;
  return frames_.SetRelativePose(instances_[instance.index()].frame_, X_PI);
}

Expected<void> World::SetWorldPose(InstanceId instance,
                                   const Transform& X_WI) {
  if (auto ok = CheckInstance(instance, "SetWorldPose"); !ok) return ok;
  return frames_.SetWorldPose(instances_[instance.index()].frame_, X_WI);
}

Expected<void> World::Reparent(FrameId frame, FrameId new_parent,
                               KeepPose keep) {
  const std::string location =
      frames_.contains(frame) ? "Reparent(" + Quoted(frames_.name(frame)) + ")"
                              : std::string("Reparent");
  if (auto ok = CheckMovableFrame(frame, location); !ok) return ok;
  return frames_.Reparent(frame, new_parent, keep);
}

Expected<void> World::Reparent(InstanceId instance, FrameId new_parent,
                               KeepPose keep) {
  if (auto ok = CheckInstance(instance, "Reparent"); !ok) return ok;
  return frames_.Reparent(instances_[instance.index()].frame_, new_parent,
                          keep);
}

// ---- Instances -----------------------------------------------------------

bool World::contains(InstanceId id) const {
  return id.is_valid() && id.index() < alive_.size() && alive_[id.index()] &&
         generation_[id.index()] == id.generation();
}

Expected<void> World::CheckInstance(InstanceId id,
                                    const std::string& location) const {
  if (contains(id)) return {};
  std::ostringstream os;
  os << "instance id " << id << " does not exist";
  if (id.is_valid() && id.index() < alive_.size()) {
    os << " (stale: slot " << id.index() << " is "
       << (alive_[id.index()] ? "now generation " : "free, generation ")
       << generation_[id.index()] << ")";
  }
  return ErrorInfo{ErrorCode::kUnknownInstance, location, os.str()};
}

const Instance& World::instance(InstanceId id) const {
  SEMAP_DEMAND(contains(id));
  return instances_[id.index()];
}

std::optional<InstanceId> World::FindInstance(const std::string& name) const {
  const auto f = frames_.Find(name);
  if (!f) return std::nullopt;
  const auto owner = instance_of(*f);
  if (!owner || instances_[owner->index()].frame_ != *f) return std::nullopt;
  return owner;
}

void World::ValidateJoints(const Model& model, const JointValues& joints,
                           const std::string& location,
                           std::vector<ErrorInfo>* errors,
                           std::vector<double>* q,
                           std::vector<int>* changed) const {
  for (const auto& [name, value] : joints) {
    const std::optional<int> j = model.FindJoint(name);
    if (!j) {
      std::string known;
      for (const Joint& joint : model.joints) {
        if (!joint.is_movable()) continue;
        known += (known.empty() ? "" : ", ") + Quoted(joint.name);
      }
      errors->push_back(
          {ErrorCode::kUnknownJoint, location,
           "model " + Quoted(model.name) + " has no joint " + Quoted(name) +
               " (movable joints: " + (known.empty() ? "none" : known) +
               ")"});
      continue;
    }
    const Joint& joint = model.joints[*j];
    if (!std::isfinite(value)) {
      errors->push_back({ErrorCode::kNotANumber, location,
                         "joint " + Quoted(name) + ": position " + Num(value) +
                             " is not a finite number"});
      continue;
    }
    if (!joint.is_movable()) {
      errors->push_back({ErrorCode::kBadValue, location,
                         "joint " + Quoted(name) +
                             " is fixed and takes no position (got " +
                             Num(value) + ")"});
      continue;
    }
    if (HasLimits(joint) && (value < joint.lower || value > joint.upper)) {
      errors->push_back({ErrorCode::kBadValue, location,
                         "joint " + Quoted(name) + ": position " + Num(value) +
                             " is outside the limits [" + Num(joint.lower) +
                             ", " + Num(joint.upper) + "]"});
      continue;
    }
    // The link pose must stay a valid transform (huge prismatic values).
    if (auto ok = FrameTree::CheckTransform(LinkPose(joint, value),
                                            location + ", joint " +
                                                Quoted(name));
        !ok) {
      errors->push_back(ok.errors().front());
      continue;
    }
    if ((*q)[*j] != value) {
      (*q)[*j] = value;
      changed->push_back(*j);
    }
  }
  std::sort(changed->begin(), changed->end());
}

Expected<InstanceId> World::AddInstance(const std::string& name,
                                        ModelId model_id, FrameId parent,
                                        const Transform& X_PI,
                                        const JointValues& joints) {
  const std::string location = "AddInstance(" + Quoted(name) + ")";
  std::vector<ErrorInfo> errors;
  if (name.empty()) {
    errors.push_back({ErrorCode::kBadValue, location,
                      "an instance name must not be empty"});
  } else if (frames_.Find(name)) {
    errors.push_back({ErrorCode::kDuplicateName, location,
                      "a frame named " + Quoted(name) +
                          " already exists (instance names are frame "
                          "names)"});
  }
  if (!frames_.contains(parent)) {
    errors.push_back({ErrorCode::kUnknownFrame, location,
                      "the parent frame id does not exist (stale or "
                      "invalid)"});
  }
  if (auto ok = FrameTree::CheckTransform(X_PI, location); !ok) {
    errors.push_back(ok.errors().front());
  }
  if (!model_id.is_valid() || model_id.index() >= models_.size()) {
    std::ostringstream os;
    os << "model id " << model_id << " is not in the library ("
       << models_.size() << " models)";
    errors.push_back({ErrorCode::kUnknownModel, location, os.str()});
    return errors;
  }
  const ModelEntry& entry = models_[model_id.index()];
  const Model& model = *entry.model;
  const int num_links = static_cast<int>(model.links.size());
  if (!name.empty()) {
    for (int l = 0; l < num_links; ++l) {
      if (l == model.root_link) continue;
      const std::string link_name = name + "/" + model.links[l].name;
      if (frames_.Find(link_name)) {
        errors.push_back({ErrorCode::kDuplicateName, location,
                          "link frame " + Quoted(link_name) +
                              " would clash with an existing frame"});
      }
    }
  }
  // Defaults: 0 clamped into the limits.
  std::vector<double> q(model.joints.size(), 0.0);
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    if (HasLimits(joint)) q[j] = std::clamp(0.0, joint.lower, joint.upper);
  }
  std::vector<int> changed;
  ValidateJoints(model, joints, location, &errors, &q, &changed);
  if (!errors.empty()) return errors;

  // Commit; nothing below can fail.
  uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    slot = static_cast<uint32_t>(instances_.size());
    instances_.emplace_back();
    generation_.push_back(0);
    alive_.push_back(0);
    caches_.emplace_back();
  }
  Instance& inst = instances_[slot];
  inst.name_ = name;
  inst.model_ = model_id;
  inst.q_ = std::move(q);
  inst.derived_.clear();
  auto frame = frames_.AddFrame(name, parent, X_PI);
  SEMAP_DEMAND(frame.has_value());
  inst.frame_ = *frame;
  SetOwner(*frame, slot);
  inst.link_frames_.clear();
  if (num_links > 1) {
    inst.link_frames_.assign(num_links, FrameId());
    inst.link_frames_[model.root_link] = *frame;
    for (int j : model.joint_order()) {
      const Joint& joint = model.joints[j];
      auto link = frames_.AddFrame(
          name + "/" + model.links[joint.child_link].name,
          inst.link_frames_[joint.parent_link], LinkPose(joint, inst.q_[j]));
      SEMAP_DEMAND(link.has_value());
      inst.link_frames_[joint.child_link] = *link;
      SetOwner(*link, slot);
    }
  }
  alive_[slot] = 1;
  ++num_instances_;
  return InstanceId::FromIndex(slot, generation_[slot]);
}

Expected<bool> World::SetDerivedClass(InstanceId id, const std::string& cls,
                                      bool member) {
  if (auto ok = CheckInstance(id, "SetDerivedClass"); !ok) return ok.errors();
  const std::optional<int> c = taxonomy_.Find(cls);
  if (!c) {
    return ErrorInfo{ErrorCode::kUnknownClass, "SetDerivedClass",
                     "no class named " + Quoted(cls) + " in the taxonomy"};
  }
  std::vector<int>& derived = instances_[id.index()].derived_;
  const auto at = std::lower_bound(derived.begin(), derived.end(), *c);
  const bool present = at != derived.end() && *at == *c;
  if (present == member) return false;
  if (member) {
    derived.insert(at, *c);
  } else {
    derived.erase(at);
  }
  return true;
}

bool World::IsA(InstanceId id, int cls) const {
  const Instance& inst = instance(id);
  const std::optional<int> own =
      taxonomy_.Find(models_[inst.model_.index()].model->class_name);
  if (own && taxonomy_.IsA(*own, cls)) return true;
  for (int d : inst.derived_) {
    if (taxonomy_.IsA(d, cls)) return true;
  }
  return false;
}

bool World::IsA(InstanceId id, const std::string& cls) const {
  const std::optional<int> c = taxonomy_.Find(cls);
  return c && IsA(id, *c);
}

Expected<void> World::RemoveInstance(InstanceId id) {
  if (auto ok = CheckInstance(id, "RemoveInstance"); !ok) return ok;
  const uint32_t slot = id.index();
  Instance& inst = instances_[slot];
  const FrameId parent = frames_.parent(inst.frame_);
  // Frames attached below the instance that are not its own move to its
  // parent, keeping their world pose.
  std::vector<FrameId> own =
      inst.link_frames_.empty() ? std::vector<FrameId>{inst.frame_}
                                : inst.link_frames_;
  std::vector<FrameId> foreign;
  for (FrameId f : own) {
    for (FrameId c : frames_.children(f)) {
      const auto owner = instance_of(c);
      if (!owner || owner->index() != slot) foreign.push_back(c);
    }
  }
  for (FrameId c : foreign) {
    auto moved = frames_.Reparent(c, parent, KeepPose::kWorld);
    SEMAP_DEMAND(moved.has_value());
  }
  auto removed = frames_.RemoveSubtree(inst.frame_);
  SEMAP_DEMAND(removed.has_value());
  for (FrameId f : *removed) frame_owner_[f.index()] = kNone;
  inst = Instance();
  caches_[slot].reset();
  alive_[slot] = 0;
  ++generation_[slot];
  // A wrapped generation could alias an old id: retire the slot.
  if (generation_[slot] != 0) free_slots_.push_back(slot);
  --num_instances_;
  return {};
}

Expected<void> World::SetJointPositions(InstanceId id,
                                        const JointValues& joints) {
  if (auto ok = CheckInstance(id, "SetJointPositions"); !ok) return ok;
  Instance& inst = instances_[id.index()];
  const Model& model = *models_[inst.model_.index()].model;
  const std::string location = "SetJointPositions(" + Quoted(inst.name_) + ")";
  std::vector<ErrorInfo> errors;
  std::vector<double> q = inst.q_;
  std::vector<int> changed;
  ValidateJoints(model, joints, location, &errors, &q, &changed);
  if (!errors.empty()) return errors;
  inst.q_ = std::move(q);
  for (int j : changed) {
    const Joint& joint = model.joints[j];
    auto ok = frames_.SetRelativePose(inst.link_frames_[joint.child_link],
                                      LinkPose(joint, inst.q_[j]));
    SEMAP_DEMAND(ok.has_value());
  }
  return {};
}

const Transform& World::world_pose(InstanceId id) const {
  SEMAP_DEMAND(contains(id));
  return frames_.world_pose(instances_[id.index()].frame_);
}

uint64_t World::geometry_version(InstanceId id) const {
  SEMAP_DEMAND(contains(id));
  const Instance& inst = instances_[id.index()];
  uint64_t v = frames_.world_version(inst.frame_);
  for (FrameId f : inst.link_frames_) {
    v = std::max(v, frames_.world_version(f));
  }
  return v;
}

// ---- Geometry cache ------------------------------------------------------

World::GeometryCache& World::cache(uint32_t index) const {
  auto& c = caches_[index];
  if (!c) c = std::make_unique<GeometryCache>();
  return *c;
}

const GeometrySet* World::link_geometry(InstanceId id, int link) const {
  SEMAP_DEMAND(contains(id));
  const Instance& inst = instances_[id.index()];
  const Model& model = *models_[inst.model_.index()].model;
  SEMAP_DEMAND(link >= 0 && link < static_cast<int>(model.links.size()));
  if (!model.links[link].geometry) return nullptr;
  if (inst.link_frames_.empty()) return geometry(id);  // single link
  GeometryCache& c = cache(id.index());
  if (c.links.empty()) {
    c.links.resize(model.links.size());
    c.link_versions.assign(model.links.size(), 0);
  }
  const FrameId f = inst.link_frames_[link];
  const uint64_t version = frames_.world_version(f);
  if (!c.links[link] || c.link_versions[link] != version) {
    c.links[link] =
        TransformGeometrySet(*model.links[link].geometry, frames_.world_pose(f));
    c.link_versions[link] = version;
  }
  return &*c.links[link];
}

const GeometrySet& World::LocalGeometry(const Instance& inst,
                                        const ModelEntry& entry,
                                        GeometryCache& c) const {
  const Model& model = *entry.model;
  if (model.num_movable_joints() == 0) return *model.rest_geometry();
  if (c.local && c.local_q == inst.q_) return *c.local;
  if (auto it = entry.local_by_q.find(inst.q_); it != entry.local_by_q.end()) {
    c.local = it->second;
    c.local_q = inst.q_;
    return *c.local;
  }
  JointPositions q;
  for (size_t j = 0; j < inst.q_.size(); ++j) {
    q[static_cast<int>(j)] = inst.q_[j];
  }
  const std::vector<Transform> X_IL = model.ForwardKinematics(q);
  std::vector<GeometrySet> mapped;
  mapped.reserve(entry.link_order.size());
  for (int l : entry.link_order) {
    if (model.links[l].geometry) {
      mapped.push_back(TransformGeometrySet(*model.links[l].geometry, X_IL[l]));
    }
  }
  std::vector<const GeometrySet*> parts;
  for (const GeometrySet& g : mapped) parts.push_back(&g);
  c.local = std::make_shared<const GeometrySet>(
      MergeGeometrySets(parts, Vec3::Zero()));
  c.local_q = inst.q_;
  if (entry.local_by_q.size() >= kMaxSharedConfigurations) {
    entry.local_by_q.clear();
  }
  entry.local_by_q.emplace(inst.q_, c.local);
  return *c.local;
}

const GeometrySet* World::geometry(InstanceId id) const {
  SEMAP_DEMAND(contains(id));
  const Instance& inst = instances_[id.index()];
  const ModelEntry& entry = models_[inst.model_.index()];
  if (!entry.has_geometry) return nullptr;
  const Model& model = *entry.model;
  const uint64_t version = geometry_version(id);
  GeometryCache& c = cache(id.index());
  if (c.whole && c.whole_version == version) return &*c.whole;
  if (inst.link_frames_.empty()) {
    c.whole = TransformGeometrySet(*model.links[model.root_link].geometry,
                                   frames_.world_pose(inst.frame_));
  } else {
    c.whole = TransformGeometrySet(LocalGeometry(inst, entry, c),
                                   frames_.world_pose(inst.frame_));
  }
  c.whole_version = version;
  return &*c.whole;
}

}  // namespace semap

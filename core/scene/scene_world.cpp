// SPDX-License-Identifier: Apache-2.0
// BuildWorld: scene description to World, instances in parent-first order.
#include "core/scene/scene_world.h"

#include <string>
#include <unordered_map>
#include <vector>

namespace semap {
namespace {

[[noreturn]] void Throw(const SceneDescription& scene, const std::string& where,
                        const std::vector<ErrorInfo>& errors) {
  ErrorInfo first = errors.front();
  first.location = scene.source + " " + where +
                   (first.location.empty() ? "" : " (" + first.location + ")");
  throw Error(first);
}

// Instance indices ordered so that an instance whose parent is another
// instance (or one of its link frames, "name/link") comes after it.
std::vector<size_t> ParentFirstOrder(const SceneDescription& scene) {
  std::unordered_map<std::string, size_t> by_name;
  by_name.reserve(scene.instances.size());
  for (size_t i = 0; i < scene.instances.size(); ++i) {
    by_name.emplace(scene.instances[i].name, i);
  }
  auto owner = [&](const std::string& frame) -> std::optional<size_t> {
    auto it = by_name.find(frame);
    if (it == by_name.end()) {
      const size_t slash = frame.find('/');
      if (slash == std::string::npos) return std::nullopt;
      it = by_name.find(frame.substr(0, slash));
      if (it == by_name.end()) return std::nullopt;
    }
    return it->second;
  };
  std::vector<size_t> order;
  order.reserve(scene.instances.size());
  std::vector<char> state(scene.instances.size(), 0);  // 0 new, 1 open, 2 done
  std::vector<size_t> stack;
  for (size_t root = 0; root < scene.instances.size(); ++root) {
    if (state[root] != 0) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const size_t i = stack.back();
      if (state[i] == 2) {
        stack.pop_back();
        continue;
      }
      const auto parent = owner(scene.instances[i].parent);
      if (state[i] == 0 && parent && *parent != i && state[*parent] == 0) {
        state[i] = 1;
        stack.push_back(*parent);
        continue;
      }
      if (parent && state[*parent] == 1 && *parent != i && state[i] == 0) {
        throw Error(ErrorCode::kCycle, scene.source,
                    "instance \"" + scene.instances[i].name +
                        "\" is in a cycle of parent frames");
      }
      state[i] = 2;
      order.push_back(i);
      stack.pop_back();
    }
  }
  return order;
}

}  // namespace

void PopulateWorld(const SceneDescription& scene, World& world) {
  if (scene.geodetic_origin) world.set_geodetic_origin(scene.geodetic_origin);
  for (const TaxonomyEntry& entry : scene.taxonomy) {
    auto added = world.taxonomy().AddClass(entry.class_name, entry.parent);
    if (!added) Throw(scene, "taxonomy." + entry.class_name, added.errors());
  }
  std::vector<ModelId> model_ids;
  for (const Model& model : scene.models) {
    auto id = world.AddModel(model);
    if (!id) Throw(scene, "model \"" + model.name + "\"", id.errors());
    model_ids.push_back(*id);
  }
  // Derived classes with no taxonomy entry are roots, so specs select them.
  for (const std::string& cls : RuleHeadClasses(scene.rules)) {
    world.taxonomy().EnsureClass(cls);
  }
  world.Reserve(world.num_instances() + scene.instances.size());
  for (size_t i : ParentFirstOrder(scene)) {
    const InstanceDesc& desc = scene.instances[i];
    const std::string where = "instance \"" + desc.name + "\"";
    const auto model = world.FindModel(desc.model);
    if (!model) {
      throw Error(ErrorCode::kUnknownModel, scene.source + " " + where,
                  "model \"" + desc.model + "\" is not defined");
    }
    const auto parent = world.frame_tree().Find(desc.parent);
    if (!parent) {
      throw Error(ErrorCode::kUnknownFrame, scene.source + " " + where,
                  "parent frame \"" + desc.parent + "\" is not defined");
    }
    auto id = world.AddInstance(desc.name, *model, *parent, desc.pose,
                                JointValues(desc.joints.begin(),
                                            desc.joints.end()));
    if (!id) Throw(scene, where, id.errors());
  }
}

World BuildWorld(const SceneDescription& scene) {
  World world;
  PopulateWorld(scene, world);
  return world;
}

}  // namespace semap

// SPDX-License-Identifier: Apache-2.0
// The link pass: once a scene is decoded, checks its names and cross
// references in four passes (taxonomy, instances, parents, relations), each
// error naming the source line the decoder recorded and the element.
#include "core/scene/scene_internal.h"

#include <cctype>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace semap::internal {

namespace {

// Pass 1, taxonomy: known parents, no cycles. Fills `classes` (class ->
// entry index).
void LinkTaxonomy(const Context& ctx, const Decoded& d,
                  std::unordered_map<std::string, size_t>& classes) {
  const SceneDescription& s = d.scene;
  const Path root;
  const Path tax = root.Key("taxonomy");
  for (size_t i = 0; i < s.taxonomy.size(); ++i) {
    classes.emplace(s.taxonomy[i].class_name, i);  // duplicates: builder
  }
  for (size_t i = 0; i < s.taxonomy.size(); ++i) {
    const TaxonomyEntry& e = s.taxonomy[i];
    const Path cp = tax.Key(e.class_name);
    if (!e.parent.empty() && !classes.count(e.parent)) {
      Fail(ErrorCode::kUnknownClass, ctx, d.taxonomy_lines[i], cp,
           "class " + Quote(e.class_name) + " has parent " + Quote(e.parent) +
               ", which the taxonomy does not define");
    }
  }
  for (size_t i = 0; i < s.taxonomy.size(); ++i) {
    // Walk up; a chain longer than the taxonomy is a cycle.
    size_t steps = 0;
    std::string c = s.taxonomy[i].class_name;
    while (true) {
      const std::string& parent = s.taxonomy[classes[c]].parent;
      if (parent.empty()) break;
      if (parent == s.taxonomy[i].class_name || ++steps > s.taxonomy.size()) {
        Fail(ErrorCode::kCycle, ctx, d.taxonomy_lines[i],
             tax.Key(s.taxonomy[i].class_name),
             "class " + Quote(s.taxonomy[i].class_name) +
                 " is its own ancestor");
      }
      c = parent;
    }
  }
}

// Pass 2, instances: unique names, known models and joints, positions
// within limits. Fills `instances` (name -> index).
void LinkInstances(const Context& ctx, const Decoded& d,
                   std::unordered_map<std::string_view, uint32_t>& instances) {
  const SceneDescription& s = d.scene;
  const Path root;
  instances.reserve(s.instances.size());
  std::unordered_map<std::string, size_t> models;
  for (size_t i = 0; i < s.models.size(); ++i) models.emplace(s.models[i].name, i);
  const Path ip = root.Key("instances");
  for (size_t i = 0; i < s.instances.size(); ++i) {
    const InstanceDesc& inst = s.instances[i];
    const InstanceLines& lines = d.instance_lines[i];
    const Path p = ip.Index(i);
    if (inst.name == kMapFrame) {
      Fail(ErrorCode::kDuplicateName, ctx, lines.entry, p.Key("name"),
           "instance name \"map\" is taken by the root frame");
    }
    auto [it, inserted] =
        instances.emplace(std::string_view(inst.name), static_cast<uint32_t>(i));
    if (!inserted) {
      Fail(ErrorCode::kDuplicateName, ctx, lines.entry, p.Key("name"),
           "instance " + Quote(inst.name) + " is already defined by instances[" +
               std::to_string(it->second) + "]");
    }
    auto m = models.find(inst.model);
    if (m == models.end()) {
      Fail(ErrorCode::kUnknownModel, ctx, lines.model, p.Key("model"),
           "instance " + Quote(inst.name) + " uses model " + Quote(inst.model) +
               ", which the scene does not define");
    }
    const Model& model = s.models[m->second];
    const Path jp = p.Key("joints");
    for (const auto& [joint_name, q] : inst.joints) {
      const auto j = model.FindJoint(joint_name);
      if (!j) {
        Fail(ErrorCode::kUnknownJoint, ctx, lines.joints, jp.Key(joint_name),
             "model " + Quote(model.name) + " has no joint " +
                 Quote(joint_name));
      }
      const Joint& joint = model.joints[*j];
      if (!joint.is_movable()) {
        Fail(ErrorCode::kBadValue, ctx, lines.joints, jp.Key(joint_name),
             "joint " + Quote(joint_name) + " of model " + Quote(model.name) +
                 " is fixed and takes no position");
      }
      if (joint.has_limits && (q < joint.lower || q > joint.upper)) {
        Fail(ErrorCode::kBadValue, ctx, lines.joints, jp.Key(joint_name),
             "position " + FormatDouble(q) + " of joint " + Quote(joint_name) +
                 " is outside its limits [" + FormatDouble(joint.lower) +
                 ", " + FormatDouble(joint.upper) + "]");
      }
    }
  }
}

// The instance owning a link frame "instance/link" (a link of its model
// other than the root link, whose frame is the instance's own), or end().
std::unordered_map<std::string_view, uint32_t>::const_iterator FindLinkOwner(
    const SceneDescription& s,
    const std::unordered_map<std::string_view, uint32_t>& instances,
    const std::string& frame) {
  const size_t slash = frame.find('/');
  if (slash == std::string::npos) return instances.end();
  auto it = instances.find(std::string_view(frame).substr(0, slash));
  if (it == instances.end()) return it;
  const auto model = s.FindModel(s.instances[it->second].model);
  if (!model) return instances.end();
  const Model& m = s.models[*model];
  const auto link = m.FindLink(frame.substr(slash + 1));
  if (!link || *link == m.root_link) return instances.end();
  return it;
}

// Pass 3, parents: the map, another instance or one of its link frames,
// and no loops.
void LinkParents(const Context& ctx, const Decoded& d,
                 const std::unordered_map<std::string_view, uint32_t>& instances) {
  const SceneDescription& s = d.scene;
  const Path root;
  const Path ip = root.Key("instances");
  constexpr uint32_t kMap = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> parent(s.instances.size(), kMap);
  for (size_t i = 0; i < s.instances.size(); ++i) {
    const InstanceDesc& inst = s.instances[i];
    if (inst.parent == kMapFrame) continue;
    auto it = instances.find(inst.parent);
    const int line = d.instance_lines[i].parent > 0 ? d.instance_lines[i].parent
                                                    : d.instance_lines[i].entry;
    if (it == instances.end()) it = FindLinkOwner(s, instances, inst.parent);
    if (it == instances.end()) {
      Fail(ErrorCode::kUnknownFrame, ctx, line, ip.Index(i).Key("parent"),
           "parent frame " + Quote(inst.parent) + " of instance " +
               Quote(inst.name) +
               " is neither \"map\", an instance nor an instance's link "
               "frame (\"instance/link\")");
    }
    parent[i] = it->second;
  }
  // 0 = unvisited, 1 = on the current walk, 2 = reaches the map.
  std::vector<uint8_t> state(s.instances.size(), 0);
  std::vector<uint32_t> walk;
  for (size_t start = 0; start < s.instances.size(); ++start) {
    walk.clear();
    uint32_t v = static_cast<uint32_t>(start);
    while (v != kMap && state[v] == 0) {
      state[v] = 1;
      walk.push_back(v);
      v = parent[v];
    }
    if (v != kMap && state[v] == 1) {
      std::string chain;
      for (uint32_t k = v;;) {
        chain += s.instances[k].name + " -> ";
        k = parent[k];
        if (k == v) break;
      }
      chain += s.instances[v].name;
      const int line = d.instance_lines[v].parent > 0
                           ? d.instance_lines[v].parent
                           : d.instance_lines[v].entry;
      Fail(ErrorCode::kCycle, ctx, line, ip.Index(v).Key("parent"),
           "parent chain loops: " + chain);
    }
    for (uint32_t w : walk) state[w] = 2;
  }
}

// Pass 4, relations: the classes and instance names they select exist.
void LinkRelations(const Context& ctx, const Decoded& d,
                   const std::unordered_map<std::string, size_t>& classes,
                   const std::unordered_map<std::string_view, uint32_t>& instances) {
  const SceneDescription& s = d.scene;
  const Path root;
  std::unordered_set<std::string> model_classes;
  for (const Model& m : s.models) model_classes.insert(m.class_name);
  for (const std::string& c : RuleHeadClasses(s.rules)) model_classes.insert(c);
  const Path rp = root.Key("relations");
  for (size_t i = 0; i < s.relations.size(); ++i) {
    const RelationSpecDesc& spec = s.relations[i];
    const Path p = rp.Index(i);
    const std::pair<const SelectorDesc*, std::string_view> sides[] = {
        {&spec.subject, "subject"}, {&spec.object, "object"}};
    for (const auto& [sel, key] : sides) {
      const Path sp = p.Key(key);
      if (sel->by_class() && !classes.count(sel->class_name) &&
          !model_classes.count(sel->class_name)) {
        Fail(ErrorCode::kUnknownClass, ctx, d.relation_lines[i],
             sp.Key("class"),
             "relation " + Quote(spec.name) + " names class " +
                 Quote(sel->class_name) +
                 ", which neither the taxonomy, a model nor a rule defines");
      }
      for (size_t k = 0; k < sel->names.size(); ++k) {
        if (!instances.count(sel->names[k])) {
          Fail(ErrorCode::kUnknownInstance, ctx, d.relation_lines[i],
               sp.Key("names").Index(k),
               "relation " + Quote(spec.name) + " names instance " +
                   Quote(sel->names[k]) + ", which the scene does not define");
        }
      }
    }
  }
}

}  // namespace

void LinkScene(const Context& ctx, Decoded& d) {
  std::unordered_map<std::string, size_t> classes;
  std::unordered_map<std::string_view, uint32_t> instances;
  LinkTaxonomy(ctx, d, classes);
  LinkInstances(ctx, d, instances);
  LinkParents(ctx, d, instances);
  LinkRelations(ctx, d, classes, instances);
}

}  // namespace semap::internal

namespace semap {

std::vector<std::string> RuleHeadClasses(const std::vector<std::string>& rules) {
  std::set<std::string> out;
  for (const std::string& rule : rules) {
    const size_t arrow = rule.find(":-");
    const std::string head = rule.substr(0, arrow);
    const size_t open = head.find('(');
    const size_t close = head.find(')', open == std::string::npos ? 0 : open);
    if (open == std::string::npos || close == std::string::npos ||
        head.find(',', open) < close) {
      continue;  // not unary (or not a rule: rules/ reports it)
    }
    size_t a = 0, b = open;
    while (a < b && std::isspace(static_cast<unsigned char>(head[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(head[b - 1]))) --b;
    if (a < b) out.insert(head.substr(a, b - a));
  }
  return {out.begin(), out.end()};
}

}  // namespace semap

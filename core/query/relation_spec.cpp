// SPDX-License-Identifier: Apache-2.0
// Spec compilation, selectors, brute-force grounding and change lines.
#include "core/query/relation_spec.h"

#include "core/query/spec_params.h"

#include <algorithm>
#include <charconv>
#include <tuple>

#include <nlohmann/json.hpp>

namespace semap {
namespace {

Selector CompileSelector(const SelectorDesc& desc, TestKind test,
                         bool per_link, const World& world,
                         const std::string& where) {
  Selector side;
  side.class_name = desc.class_name;
  side.names = desc.names;
  side.geometry = desc.geometry.value_or(DefaultGeometry(test));
  side.per_link = per_link;
  if (!side.class_name.empty() &&
      !world.taxonomy().Find(side.class_name).has_value()) {
    throw Error(ErrorCode::kUnknownClass, where,
                "class \"" + side.class_name + "\" is not in the taxonomy");
  }
  std::sort(side.names.begin(), side.names.end());
  return side;
}

}  // namespace

GeometryKind DefaultGeometry(TestKind test) {
  return GetTestInfo(test).default_kind;
}

bool Selector::Matches(const World& world, InstanceId id) const {
  const Instance& inst = world.instance(id);
  if (!class_name.empty()) {
    return world.IsA(id, class_name);
  }
  return std::binary_search(names.begin(), names.end(), inst.name());
}

RelationSpec CompileSpec(const RelationSpecDesc& desc, const World& world) {
  const std::string where = "relation \"" + desc.name + "\"";
  const std::optional<TestKind> test = ParseTestKind(desc.test);
  if (!test) {
    throw Error(ErrorCode::kBadValue, where, UnknownTestMessage(desc.test));
  }
  RelationSpec spec;
  spec.name = desc.name;
  spec.test = *test;
  const bool per_link = desc.per_link.value_or(false);
  spec.subject = CompileSelector(desc.subject, *test, per_link, world, where);
  spec.object = CompileSelector(desc.object, *test, per_link, world, where);
  const std::vector<ErrorInfo> errors = CheckSpecDesc(desc, where);
  if (!errors.empty()) throw Error(errors.front());
  spec.params = ToTestParams(desc);
  spec.hysteresis_enter = desc.hysteresis_enter.value_or(0.0);
  spec.hysteresis_exit = desc.hysteresis_exit.value_or(0.0);
  spec.threshold = desc.threshold;
  spec.bind = desc.bind.value_or(false);
  return spec;
}

std::string PartyName(const World& world, const Party& party) {
  const Instance& inst = world.instance(party.instance);
  if (party.link < 0) return inst.name();
  return inst.name() + "/" +
         world.model(inst.model()).links[party.link].name;
}

Operand MakeOperand(const World& world, const Party& party,
                    const Selector& side) {
  Operand op;
  op.kind = side.geometry;
  op.set = party.link < 0 ? world.geometry(party.instance)
                          : world.link_geometry(party.instance, party.link);
  return op;
}

std::vector<Party> SideParties(const World& world, const Selector& side) {
  std::vector<std::pair<std::string, Party>> named;
  for (InstanceId id : world.instances()) {
    if (!side.Matches(world, id)) continue;
    const Model& model = world.model(world.instance(id).model());
    if (!side.per_link || model.links.size() == 1) {
      if (world.geometry(id) != nullptr) {
        named.push_back({world.instance(id).name(), Party{id, -1}});
      }
      continue;
    }
    for (size_t l = 0; l < model.links.size(); ++l) {
      if (!model.links[l].geometry) continue;
      const Party p{id, static_cast<int>(l)};
      named.push_back({PartyName(world, p), p});
    }
  }
  std::sort(named.begin(), named.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Party> parties;
  parties.reserve(named.size());
  for (auto& [name, p] : named) parties.push_back(p);
  return parties;
}

std::vector<PairFact> GroundBruteForce(const World& world,
                                       const RelationSpec& spec) {
  const std::vector<Party> subjects = SideParties(world, spec.subject);
  const std::vector<Party> objects = SideParties(world, spec.object);
  std::vector<PairFact> facts;
  for (const Party& s : subjects) {
    const Operand so = MakeOperand(world, s, spec.subject);
    for (const Party& o : objects) {
      if (s.instance == o.instance) continue;
      const Operand oo = MakeOperand(world, o, spec.object);
      const TestOutcome out = Evaluate(spec.test, spec.params, so, oo);
      if (out.holds) facts.push_back({s, o, out.value, out.label});
    }
  }
  return facts;
}

std::string FormatChangeLine(const ChangeLine& line) {
  nlohmann::ordered_json j;
  j["seq"] = line.seq;
  j["op"] = std::string(1, line.op);
  j["rel"] = line.rel;
  j["subject"] = line.subject;
  if (!line.object.empty()) j["object"] = line.object;
  if (line.value) j["value"] = *line.value;
  if (!line.label.empty()) j["label"] = line.label;
  return j.dump();
}

bool ChangeLineLess(const ChangeLine& a, const ChangeLine& b) {
  return std::tie(a.op, a.rel, a.subject, a.object) <
         std::tie(b.op, b.rel, b.subject, b.object);
}

}  // namespace semap

// SPDX-License-Identifier: Apache-2.0
// FactStore and the hysteresis fact rule.
#include "incremental/fact_store.h"

#include <algorithm>
#include <set>
#include <utility>

namespace semap::incremental {
namespace {

const std::vector<uint32_t>& Empty() {
  static const std::vector<uint32_t> kEmpty;
  return kEmpty;
}

}  // namespace

const FactData* FactStore::Find(uint32_t s, uint32_t o) const {
  auto it = facts_.find(Key(s, o));
  return it == facts_.end() ? nullptr : &it->second;
}

FactData* FactStore::Find(uint32_t s, uint32_t o) {
  auto it = facts_.find(Key(s, o));
  return it == facts_.end() ? nullptr : &it->second;
}

FactData& FactStore::Insert(uint32_t s, uint32_t o, FactData data) {
  auto [it, inserted] = facts_.emplace(Key(s, o), std::move(data));
  SEMAP_DEMAND(inserted);
  if (objects_of_.size() <= s) objects_of_.resize(s + 1);
  if (subjects_of_.size() <= o) subjects_of_.resize(o + 1);
  objects_of_[s].push_back(o);
  subjects_of_[o].push_back(s);
  return it->second;
}

void FactStore::Unlink(std::vector<uint32_t>& list, uint32_t x) {
  auto it = std::find(list.begin(), list.end(), x);
  SEMAP_DEMAND(it != list.end());
  *it = list.back();
  list.pop_back();
}

bool FactStore::Erase(uint32_t s, uint32_t o) {
  if (facts_.erase(Key(s, o)) == 0) return false;
  Unlink(objects_of_[s], o);
  Unlink(subjects_of_[o], s);
  return true;
}

const std::vector<uint32_t>& FactStore::objects_of(uint32_t s) const {
  return s < objects_of_.size() ? objects_of_[s] : Empty();
}

const std::vector<uint32_t>& FactStore::subjects_of(uint32_t o) const {
  return o < subjects_of_.size() ? subjects_of_[o] : Empty();
}

void FactStore::Clear() {
  facts_.clear();
  objects_of_.clear();
  subjects_of_.clear();
}

bool HasHysteresisBound(const RelationSpec& spec) {
  switch (spec.test) {
    case TestKind::kWithinRange:
    case TestKind::kFullyWithinRange:
    case TestKind::kOn:
      return true;
    case TestKind::kMinDistance:
    case TestKind::kMaxDistance:
    case TestKind::kShortestLine:
      return spec.params.range.has_value();
    default:
      return false;
  }
}

double WidestBound(const RelationSpec& spec) {
  const double bound = spec.test == TestKind::kOn
                           ? spec.params.gap
                           : spec.params.range.value_or(0.0);
  return bound + std::max(0.0, spec.hysteresis_exit);
}

TestOutcome EvaluateFact(const RelationSpec& spec, const Operand& subject,
                         const Operand& object, bool held) {
  if (!HasHysteresisBound(spec) ||
      (spec.hysteresis_enter == 0.0 && spec.hysteresis_exit == 0.0)) {
    return Evaluate(spec.test, spec.params, subject, object);
  }
  TestParams p = spec.params;
  double& bound = spec.test == TestKind::kOn ? p.gap : *p.range;
  bound += held ? spec.hysteresis_exit : -spec.hysteresis_enter;
  if (bound < 0.0) return {};
  return Evaluate(spec.test, p, subject, object);
}

std::vector<PairFact> GroundBruteForce(const World& world,
                                       const RelationSpec& spec,
                                       const std::vector<PairFact>& previous) {
  std::set<std::pair<Party, Party>> held;
  for (const PairFact& f : previous) held.insert({f.subject, f.object});
  const std::vector<Party> subjects = SideParties(world, spec.subject);
  const std::vector<Party> objects = SideParties(world, spec.object);
  std::vector<PairFact> facts;
  for (const Party& s : subjects) {
    const Operand so = MakeOperand(world, s, spec.subject);
    for (const Party& o : objects) {
      if (s.instance == o.instance) continue;
      const Operand oo = MakeOperand(world, o, spec.object);
      const TestOutcome out =
          EvaluateFact(spec, so, oo, held.count({s, o}) != 0);
      if (out.holds) facts.push_back({s, o, out.value, out.label});
    }
  }
  return facts;
}

}  // namespace semap::incremental

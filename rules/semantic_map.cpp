// SPDX-License-Identifier: Apache-2.0
// SemanticMap and the glue between change lines and the rule evaluator.
#include "rules/semantic_map.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <tuple>
#include <utility>
#include <variant>

#include "core/query/query.h"
#include "core/scene/scene_world.h"
#include "core/spatial/test_catalogue.h"

namespace semap::rules {
namespace {

using incremental::ChangeSet;
using incremental::Engine;
using incremental::UpdateBatch;

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// The taxonomy the rules see: the scene's classes and its models' classes.
Schema SceneSchema(const SceneDescription& scene) {
  Schema schema;
  for (const TaxonomyEntry& e : scene.taxonomy) {
    schema.taxonomy[e.class_name] = e.parent;
  }
  for (const Model& m : scene.models) {
    schema.taxonomy.emplace(m.class_name, "");
  }
  for (const RelationSpecDesc& r : scene.relations) {
    schema.relations.push_back(r.name);
  }
  return schema;
}

// `test on, subject aabb3d, object aabb3d` for a spec's facts.
std::string SpecText(const RelationSpec& spec) {
  return std::string("test ") + ToString(spec.test) + ", subject " +
         ToString(spec.subject.geometry) + ", object " +
         ToString(spec.object.geometry);
}

// Adds each spatial leaf's test and geometry kinds to its line.
void AnnotateSpatial(const Engine& engine, Explanation& e) {
  if (e.kind == Explanation::Kind::kBase) {
    if (const RelationSpec* spec = engine.FindSpec(e.pred)) {
      const std::string generic = " (relation fact)";
      const size_t at = e.text.rfind(generic);
      if (at != std::string::npos && at + generic.size() == e.text.size()) {
        e.text.erase(at);
      }
      e.text += " (" + SpecText(*spec) + ")";
    }
  }
  for (Explanation& child : e.children) AnnotateSpatial(engine, child);
}

// An edge of the spec graph: `from` selects `cls`, whose members `rules`
// derive from the facts of spec `to`.
struct SpecEdge {
  size_t to = 0;
  std::string cls;
  std::vector<int> rules;
};

std::vector<std::vector<SpecEdge>> SpecGraph(
    const Program& program, const std::vector<SpecClasses>& specs) {
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < specs.size(); ++i) index[specs[i].name] = i;
  std::map<std::string, std::vector<MemberSource>> sources;
  std::vector<std::vector<SpecEdge>> edges(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    for (const std::string* cls :
         {&specs[i].subject_class, &specs[i].object_class}) {
      if (cls->empty()) continue;
      auto [it, fresh] = sources.try_emplace(*cls);
      if (fresh) it->second = program.MemberSources(*cls);
      std::map<size_t, std::vector<int>> rules_by_spec;
      for (const MemberSource& m : it->second) {
        for (const auto& [pred, neg] : m.reads) {
          (void)neg;
          auto at = index.find(pred);
          if (at != index.end()) rules_by_spec[at->second].push_back(m.rule);
        }
      }
      for (auto& [to, rules] : rules_by_spec) {
        edges[i].push_back({to, *cls, std::move(rules)});
      }
    }
  }
  return edges;
}

// Depth first; on reaching a spec on the current path, `cycle` holds the
// edges from it back to itself.
bool FindCycle(const std::vector<std::vector<SpecEdge>>& edges, size_t at,
               std::vector<int>& state, std::vector<const SpecEdge*>& path,
               std::vector<size_t>& from, std::vector<const SpecEdge*>* cycle,
               size_t* start) {
  state[at] = 1;
  for (const SpecEdge& e : edges[at]) {
    path.push_back(&e);
    from.push_back(at);
    if (state[e.to] == 1) {
      size_t k = 0;
      while (from[k] != e.to) ++k;
      cycle->assign(path.begin() + static_cast<std::ptrdiff_t>(k), path.end());
      *start = e.to;
      return true;
    }
    if (state[e.to] == 0 &&
        FindCycle(edges, e.to, state, path, from, cycle, start)) {
      return true;
    }
    path.pop_back();
    from.pop_back();
  }
  state[at] = 2;
  return false;
}

}  // namespace

SpecClasses ToSpecClasses(const RelationSpecDesc& desc, std::string location) {
  return {desc.name, desc.subject.class_name, desc.object.class_name,
          std::move(location)};
}

bool HasDerivedMembers(const Program& program, const std::string& cls) {
  return !cls.empty() && !program.MemberSources(cls).empty();
}

bool SelectsDerivedClass(const SceneDescription& scene,
                         const ParsedQuery& query) {
  return SelectsDerivedClass(CompileSceneRules(scene), query);
}

bool SelectsDerivedClass(const std::optional<Program>& program,
                         const ParsedQuery& query) {
  if (!program) return false;
  if (const auto* pairs = std::get_if<Query>(&query)) {
    return HasDerivedMembers(*program, pairs->subject.class_name) ||
           HasDerivedMembers(*program, pairs->object.class_name);
  }
  return HasDerivedMembers(*program,
                           std::get<NearestQuery>(query).subject.class_name);
}

void CheckSpecCycles(const Program& program,
                     const std::vector<SpecClasses>& specs) {
  const std::vector<std::vector<SpecEdge>> edges = SpecGraph(program, specs);
  std::vector<int> state(specs.size(), 0);
  for (size_t i = 0; i < specs.size(); ++i) {
    if (state[i] != 0) continue;
    std::vector<const SpecEdge*> path, cycle;
    std::vector<size_t> from;
    size_t start = 0;
    if (!FindCycle(edges, i, state, path, from, &cycle, &start)) continue;
    std::string text;
    size_t cur = start;
    for (const SpecEdge* e : cycle) {
      text += (text.empty() ? "" : "; ") + std::string("relation \"") +
              specs[cur].name + "\" selects class \"" + e->cls +
              "\", which ";
      for (size_t r = 0; r < e->rules.size(); ++r) {
        text += (r ? ", " : "") + program.rule_location(e->rules[r]);
      }
      text += " derive from the facts of \"" + specs[e->to].name + "\"";
      cur = e->to;
    }
    throw Error(ErrorCode::kCycle, specs[start].location,
                text + ": a spec's parties may not depend on its own facts");
  }
}

std::optional<Program> CompileSceneRules(const SceneDescription& scene) {
  if (scene.rules.empty()) return std::nullopt;
  std::vector<RuleText> rules;
  for (size_t i = 0; i < scene.rules.size(); ++i) {
    const int line = i < scene.rule_lines.size() ? scene.rule_lines[i] : 0;
    std::string location = scene.source;
    if (line > 0) location.append(":").append(std::to_string(line));
    location.append(" rules[").append(std::to_string(i)).append("]");
    rules.push_back({scene.rules[i], std::move(location)});
  }
  Program program = Compile(rules, SceneSchema(scene));
  std::vector<SpecClasses> specs;
  for (size_t i = 0; i < scene.relations.size(); ++i) {
    specs.push_back(ToSpecClasses(
        scene.relations[i],
        scene.source + " relations[" + std::to_string(i) + "]"));
  }
  CheckSpecCycles(program, specs);
  return program;
}

void AddInstances(const World& world, Evaluator& evaluator) {
  for (InstanceId id : world.instances()) {
    const Instance& inst = world.instance(id);
    evaluator.AddInstance(inst.name(), world.model(inst.model()).class_name);
  }
}

std::set<std::string> RelationsRead(const Program& program) {
  const std::vector<std::string> used = program.relations_used();
  return {used.begin(), used.end()};
}

BaseChange ToBaseChange(const ChangeLine& line) {
  BaseChange c;
  c.op = line.op == '+'   ? BaseChange::kAdd
         : line.op == '-' ? BaseChange::kRemove
                          : BaseChange::kChange;
  c.rel = line.rel;
  c.subject = line.subject;
  c.object = line.object;
  if (line.value) {
    c.value = *line.value;
  } else if (!line.label.empty()) {
    c.value = line.label;
  }
  return c;
}

ChangeLine ToChangeLine(const DerivedChange& change, uint64_t seq) {
  ChangeLine l;
  l.seq = seq;
  l.op = change.op;
  l.rel = change.rel;
  l.subject = change.subject;
  l.object = change.object;
  return l;
}

FactName ParseFactName(const std::string& text) {
  const size_t open = text.find('(');
  const size_t close = text.rfind(')');
  auto bad = [&]() -> FactName {
    throw Error(ErrorCode::kParse, "fact",
                "expected pred(a) or pred(a, b), got \"" + text + "\"");
  };
  if (open == std::string::npos || close == std::string::npos || close < open ||
      !Trim(text.substr(close + 1)).empty()) {
    return bad();
  }
  FactName f;
  f.pred = Trim(text.substr(0, open));
  const std::string args = text.substr(open + 1, close - open - 1);
  const size_t comma = args.find(',');
  f.subject = Trim(args.substr(0, comma));
  if (comma != std::string::npos) f.object = Trim(args.substr(comma + 1));
  auto unquote = [](std::string& s) {
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
      s.pop_back();
      s.erase(s.begin());
    }
  };
  unquote(f.subject);
  unquote(f.object);
  if (f.pred.empty() || f.subject.empty() ||
      (comma != std::string::npos && (f.object.empty() ||
                                      f.object.find(',') != std::string::npos))) {
    return bad();
  }
  return f;
}

// ---------------------------------------------------------------------------

class SemanticMap::Impl {
 public:
  Impl(World world, const SceneDescription& scene,
       const incremental::ResumePoint& resume = incremental::ResumePoint()) {
    std::optional<Program> program = CompileSceneRules(scene);
    if (!program) {
      engine_.emplace(std::move(world), scene.relations,
                      incremental::RoundHook(), resume);
      return;
    }
    read_ = RelationsRead(*program);
    // Derived classes with no taxonomy parent become classes of the world,
    // so specs and queries can select them.
    for (const std::string& cls : program->derived_classes()) {
      world.taxonomy().EnsureClass(cls);
    }
    evaluator_.emplace(std::move(*program));
    AddInstances(world, *evaluator_);
    engine_.emplace(std::move(world), scene.relations,
                    [this](const std::vector<ChangeLine>& lines,
                           const std::vector<ChangeLine>& values) {
                      return Round(lines, values);
                    },
                    resume);
    // Only what the rules read reaches them: the other specs' changes and
    // values stay out of the evaluator (Why answers those from the engine).
    for (const std::string& name : read_) engine_->WatchValues(name);
    derived_.clear();
  }

  ChangeSet InitialGrounding() const {
    ChangeSet cs = engine_->InitialGrounding();
    if (!evaluator_) return cs;
    for (ChangeLine& l : DerivedFacts()) cs.changes.push_back(std::move(l));
    std::sort(cs.changes.begin(), cs.changes.end(), ChangeLineLess);
    return cs;
  }

  Expected<ChangeSet> Apply(const UpdateBatch& batch) {
    Expected<ChangeSet> r = Prepare(batch);
    if (r) Commit();
    return r;
  }

  void Commit() { engine_->Commit(); }

  void Abort() {
    engine_->Abort();
    // The rules saw the aborted batch: they start again from the restored
    // facts.
    if (evaluator_ && rounds_ran_) RebuildEvaluator();
  }

  Expected<ChangeSet> Prepare(const UpdateBatch& batch) {
    rounds_ran_ = false;
    if (!evaluator_) return engine_->Prepare(batch);
    if (auto refused = CheckNewSpecs(batch); !refused) return refused.errors();
    batch_ = &batch;
    derived_.clear();
    Expected<ChangeSet> r =
        engine_->Prepare(batch, [this](const std::vector<ChangeLine>& lines,
                                       const std::vector<ChangeLine>& values) {
          return Round(lines, values);
        });
    batch_ = nullptr;
    if (!r) {
      // The engine rolled the batch back after the rules had seen some of
      // its rounds: the rules start again from the restored facts.
      if (rounds_ran_) RebuildEvaluator();
      derived_.clear();
      return r;
    }
    ChangeSet& cs = r.value();
    for (const auto& [key, net] : derived_) {
      if (net == 0) continue;
      cs.changes.push_back(ToChangeLine(
          DerivedChange{net > 0 ? '+' : '-', std::get<0>(key), std::get<1>(key),
                        std::get<2>(key)},
          cs.seq));
    }
    derived_.clear();
    std::sort(cs.changes.begin(), cs.changes.end(), ChangeLineLess);
    return r;
  }

  std::vector<ChangeLine> DerivedFacts() const {
    std::vector<ChangeLine> out;
    if (!evaluator_) return out;
    const Program& p = evaluator_->program();
    for (const std::string& cls : p.derived_classes()) {
      for (const auto& [s, o] : evaluator_->Facts(cls)) {
        out.push_back(ToChangeLine(DerivedChange{'+', cls, s, o}, 0));
      }
    }
    for (const std::string& rel : p.derived_relations()) {
      for (const auto& [s, o] : evaluator_->Facts(rel)) {
        out.push_back(ToChangeLine(DerivedChange{'+', rel, s, o}, 0));
      }
    }
    std::sort(out.begin(), out.end(), ChangeLineLess);
    return out;
  }

  Explanation Why(const FactName& f) const {
    const bool is_spec = engine_->FindSpec(f.pred) != nullptr;
    const bool is_class = engine_->world().taxonomy().Contains(f.pred);
    const bool is_derived = evaluator_ && evaluator_->program().IsDerived(f.pred);
    if (!is_spec && !is_class && !is_derived) {
      throw Error(ErrorCode::kUnknownRelation, "fact",
                  "no relation, class or derived predicate named \"" + f.pred +
                      "\"");
    }
    if (evaluator_ && (!is_spec || read_.count(f.pred))) {
      Explanation e = evaluator_->Explain(f.pred, f.subject, f.object);
      AnnotateSpatial(*engine_, e);
      return e;
    }
    return ExplainSpatial(f, is_class);
  }

  const Engine& engine() const { return *engine_; }
  const std::optional<Evaluator>& evaluator() const { return evaluator_; }

 private:
  // One grounding round of the engine: the rules take its changes (and, in
  // a batch's first round, its instances: first in, last out, as their
  // facts refer to them) and return the derived-class changes.
  std::vector<incremental::ClassChange> Round(
      const std::vector<ChangeLine>& lines,
      const std::vector<ChangeLine>& values) {
    rounds_ran_ = true;
    std::vector<std::string> removed;
    if (batch_ != nullptr) {
      AddBatchInstances(*batch_, &removed);
      batch_ = nullptr;
    }
    Feed(lines);
    Feed(values);
    for (const std::string& name : removed) evaluator_->RemoveInstance(name);
    std::vector<incremental::ClassChange> classes;
    for (const DerivedChange& d : evaluator_->Commit()) {
      int& net = derived_[{d.rel, d.subject, d.object}];
      net += d.op == '+' ? 1 : -1;
      if (d.object.empty()) classes.push_back({d.subject, d.rel, d.op == '+'});
    }
    return classes;
  }

  // Brings the evaluator's instances to the world's for the names the batch
  // added or removed: new ones (and ones re-added with another model class)
  // now, gone ones in `removed` for after their facts.
  void AddBatchInstances(const UpdateBatch& batch,
                         std::vector<std::string>* removed) {
    const World& world = engine_->world();
    std::set<std::string> names;
    for (const incremental::Update& u : batch.updates) {
      if (const auto* a = std::get_if<incremental::AddUpdate>(&u.op)) {
        names.insert(a->name);
      } else if (const auto* rm = std::get_if<incremental::RemoveUpdate>(&u.op)) {
        names.insert(rm->name);
      }
    }
    for (const std::string& name : names) {
      const std::optional<std::string> before = evaluator_->BaseClass(name);
      const std::optional<InstanceId> id = world.FindInstance(name);
      const std::optional<std::string> after =
          id ? std::optional<std::string>(
                   world.model(world.instance(*id).model()).class_name)
             : std::nullopt;
      if (before == after) continue;
      if (!after) {
        removed->push_back(name);
        continue;
      }
      if (before) evaluator_->RemoveInstance(name);
      evaluator_->AddInstance(name, *after);
    }
  }

  // CheckSpecCycles over the specs as they would be after the batch.
  Expected<void> CheckNewSpecs(const UpdateBatch& batch) const {
    std::vector<SpecClasses> specs;
    std::set<std::string> gone;
    for (const incremental::Update& u : batch.updates) {
      if (const auto* r = std::get_if<incremental::RemoveRelationUpdate>(&u.op)) {
        gone.insert(r->name);
      }
    }
    bool any_new = false;
    for (size_t i = 0; i < batch.updates.size(); ++i) {
      const incremental::Update& u = batch.updates[i];
      if (const auto* a = std::get_if<incremental::AddRelationUpdate>(&u.op)) {
        any_new = true;
        gone.insert(a->spec.name);
        const std::string where =
            u.line > 0 ? "update line " + std::to_string(u.line)
                       : "update " + std::to_string(i + 1);
        specs.push_back(ToSpecClasses(a->spec, where + ", add_relation"));
      }
    }
    if (!any_new) return {};
    for (const std::string& name : engine_->spec_names()) {
      if (gone.count(name)) continue;
      const RelationSpec& spec = *engine_->FindSpec(name);
      specs.push_back({name, spec.subject.class_name, spec.object.class_name,
                       "relation \"" + name + "\""});
    }
    try {
      CheckSpecCycles(evaluator_->program(), specs);
    } catch (const Error& e) {
      return e.info();
    }
    return {};
  }

  // A fresh evaluator over the engine's current instances and facts.
  void RebuildEvaluator() {
    Program program = evaluator_->program();
    evaluator_.emplace(std::move(program));
    AddInstances(engine_->world(), *evaluator_);
    Feed(engine_->InitialGrounding().changes);
    (void)evaluator_->Commit();
  }

  // The lines of the relations the rules read, as base changes.
  void Feed(const std::vector<ChangeLine>& lines) {
    for (const ChangeLine& l : lines) {
      if (read_.count(l.rel)) evaluator_->Apply(ToBaseChange(l));
    }
  }

  // A spec's fact or a class membership, from the engine (no rules, or a
  // spec the rules do not read).
  Explanation ExplainSpatial(const FactName& f, bool is_class) const {
    Explanation e;
    e.pred = f.pred;
    e.subject = f.subject;
    e.object = f.object;
    const World& world = engine_->world();
    if (is_class) {
      e.kind = Explanation::Kind::kClass;
      const auto id = world.FindInstance(f.subject);
      const std::string cls =
          id ? world.model(world.instance(*id).model()).class_name : "";
      e.holds = id && world.taxonomy().IsA(cls, f.pred);
      e.text = f.pred + "(" + f.subject + ")" +
               (e.holds ? ": model class " + cls
                        : (id ? " does not hold (model class " + cls + ")"
                              : " does not hold (no such instance)"));
      return e;
    }
    e.kind = Explanation::Kind::kBase;
    const RelationSpec& spec = *engine_->FindSpec(f.pred);
    const std::string name = f.pred + "(" + f.subject + ", " + f.object + ")";
    e.text = name + " does not hold (" + SpecText(spec) + ")";
    const std::vector<PairFact> facts = engine_->Facts(f.pred).value();
    for (const PairFact& p : facts) {
      if (PartyName(world, p.subject) != f.subject ||
          PartyName(world, p.object) != f.object) {
        continue;
      }
      e.holds = true;
      if (p.value) e.value = *p.value;
      if (!p.label.empty()) e.value = p.label;
      e.text = name + " (" + SpecText(spec) + ")";
      if (p.value) e.text += ", value " + FormatNumber(*p.value);
      if (!p.label.empty()) e.text += ", label " + p.label;
    }
    return e;
  }

  std::optional<Evaluator> evaluator_;
  std::set<std::string> read_;  // relations the rules read
  std::optional<Engine> engine_;
  // During Apply: the batch, until its first round took its instances.
  const UpdateBatch* batch_ = nullptr;
  bool rounds_ran_ = false;  // during Apply: the rules saw a round
  // The derived changes of the rounds so far, netted: +1 added, -1 removed.
  std::map<std::tuple<std::string, std::string, std::string>, int> derived_;
};

SemanticMap::SemanticMap(const SceneDescription& scene)
    : impl_(std::make_unique<Impl>(BuildWorld(scene), scene)) {}
SemanticMap::SemanticMap(World world, const SceneDescription& scene)
    : impl_(std::make_unique<Impl>(std::move(world), scene)) {}
SemanticMap::SemanticMap(const incremental::Checkpoint& checkpoint)
    : impl_(std::make_unique<Impl>(incremental::RestoreWorld(checkpoint),
                                   checkpoint.scene, checkpoint.resume)) {}
SemanticMap::SemanticMap(SemanticMap&&) noexcept = default;
SemanticMap& SemanticMap::operator=(SemanticMap&&) noexcept = default;
SemanticMap::~SemanticMap() = default;

ChangeSet SemanticMap::InitialGrounding() const { return impl_->InitialGrounding(); }

Expected<ChangeSet> SemanticMap::Apply(const UpdateBatch& batch) {
  return impl_->Apply(batch);
}
Expected<ChangeSet> SemanticMap::Prepare(const UpdateBatch& batch) {
  return impl_->Prepare(batch);
}
void SemanticMap::Commit() { impl_->Commit(); }
void SemanticMap::Abort() { impl_->Abort(); }

const Engine& SemanticMap::engine() const { return impl_->engine(); }
bool SemanticMap::has_rules() const { return impl_->evaluator().has_value(); }
const Evaluator& SemanticMap::evaluator() const { return *impl_->evaluator(); }
std::vector<ChangeLine> SemanticMap::DerivedFacts() const {
  return impl_->DerivedFacts();
}
Explanation SemanticMap::Why(const FactName& fact) const { return impl_->Why(fact); }

}  // namespace semap::rules

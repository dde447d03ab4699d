// SPDX-License-Identifier: Apache-2.0
// SemanticMap and the glue between change lines and the rule evaluator.
#include "rules/semantic_map.h"

#include <algorithm>
#include <cctype>
#include <set>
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

}  // namespace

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
  return Compile(rules, SceneSchema(scene));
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
  Impl(World world, const SceneDescription& scene)
      : engine_(std::move(world), scene.relations) {
    std::optional<Program> program = CompileSceneRules(scene);
    if (!program) return;
    read_ = RelationsRead(*program);
    evaluator_.emplace(std::move(*program));
    // Only what the rules read reaches them: the other specs' changes and
    // values stay out of the evaluator (Why answers those from the engine).
    for (const std::string& name : read_) engine_.WatchValues(name);
    AddInstances(engine_.world(), *evaluator_);
    Feed(engine_.InitialGrounding().changes);
    (void)evaluator_->Commit();
  }

  ChangeSet InitialGrounding() const {
    ChangeSet cs = engine_.InitialGrounding();
    if (!evaluator_) return cs;
    for (ChangeLine& l : DerivedFacts()) cs.changes.push_back(std::move(l));
    std::sort(cs.changes.begin(), cs.changes.end(), ChangeLineLess);
    return cs;
  }

  Expected<ChangeSet> Apply(const UpdateBatch& batch) {
    Expected<ChangeSet> r = engine_.Apply(batch);
    if (!r || !evaluator_) return r;
    ChangeSet& cs = r.value();
    // Instances first in, last out: their facts refer to them.
    std::vector<std::string> removed;
    for (const incremental::Update& u : batch.updates) {
      if (const auto* a = std::get_if<incremental::AddUpdate>(&u.op)) {
        const auto id = engine_.world().FindInstance(a->name);
        if (id) {
          const Instance& inst = engine_.world().instance(*id);
          evaluator_->AddInstance(
              inst.name(), engine_.world().model(inst.model()).class_name);
        }
      } else if (const auto* rm = std::get_if<incremental::RemoveUpdate>(&u.op)) {
        removed.push_back(rm->name);
      }
    }
    Feed(cs.changes);
    Feed(cs.values);
    for (const std::string& name : removed) {
      // Removed and re-added under the same name in one batch: keep it.
      if (!engine_.world().FindInstance(name)) evaluator_->RemoveInstance(name);
    }
    for (const DerivedChange& d : evaluator_->Commit()) {
      cs.changes.push_back(ToChangeLine(d, cs.seq));
    }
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
    const bool is_spec = engine_.FindSpec(f.pred) != nullptr;
    const bool is_class = engine_.world().taxonomy().Contains(f.pred);
    const bool is_derived = evaluator_ && evaluator_->program().IsDerived(f.pred);
    if (!is_spec && !is_class && !is_derived) {
      throw Error(ErrorCode::kUnknownRelation, "fact",
                  "no relation, class or derived predicate named \"" + f.pred +
                      "\"");
    }
    if (evaluator_ && (!is_spec || read_.count(f.pred))) {
      Explanation e = evaluator_->Explain(f.pred, f.subject, f.object);
      AnnotateSpatial(engine_, e);
      return e;
    }
    return ExplainSpatial(f, is_class);
  }

  const Engine& engine() const { return engine_; }
  const std::optional<Evaluator>& evaluator() const { return evaluator_; }

 private:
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
    const World& world = engine_.world();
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
    const RelationSpec& spec = *engine_.FindSpec(f.pred);
    const std::string name = f.pred + "(" + f.subject + ", " + f.object + ")";
    e.text = name + " does not hold (" + SpecText(spec) + ")";
    const std::vector<PairFact> facts = engine_.Facts(f.pred).value();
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

  Engine engine_;
  std::optional<Evaluator> evaluator_;
  std::set<std::string> read_;  // relations the rules read
};

SemanticMap::SemanticMap(const SceneDescription& scene)
    : impl_(std::make_unique<Impl>(BuildWorld(scene), scene)) {}
SemanticMap::SemanticMap(World world, const SceneDescription& scene)
    : impl_(std::make_unique<Impl>(std::move(world), scene)) {}
SemanticMap::SemanticMap(SemanticMap&&) noexcept = default;
SemanticMap& SemanticMap::operator=(SemanticMap&&) noexcept = default;
SemanticMap::~SemanticMap() = default;

ChangeSet SemanticMap::InitialGrounding() const { return impl_->InitialGrounding(); }

Expected<ChangeSet> SemanticMap::Apply(const UpdateBatch& batch) {
  return impl_->Apply(batch);
}

const Engine& SemanticMap::engine() const { return impl_->engine(); }
bool SemanticMap::has_rules() const { return impl_->evaluator().has_value(); }
const Evaluator& SemanticMap::evaluator() const { return *impl_->evaluator(); }
std::vector<ChangeLine> SemanticMap::DerivedFacts() const {
  return impl_->DerivedFacts();
}
Explanation SemanticMap::Why(const FactName& fact) const { return impl_->Why(fact); }

}  // namespace semap::rules

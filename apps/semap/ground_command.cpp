// SPDX-License-Identifier: Apache-2.0
// `semap ground`: the initial grounding of a scene's relation specs, and the
// facts its rules derive from them, as change-stream lines, sorted so that
// two runs give the same bytes.
#include "apps/semap/ground_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "apps/semap/check_command.h"
#include "core/common/error.h"
#include "core/query/query.h"
#include "rules/semantic_map.h"

namespace semap::apps {
namespace {

struct GroundArgs {
  std::string file;
  std::vector<std::string> specs;
  InputOptions input;
};

// The compiled specs named by --spec (all when none is named), in file order.
std::vector<const RelationSpec*> SelectSpecs(
    const LoadedInput& input, const std::vector<std::string>& names) {
  std::vector<const RelationSpec*> out;
  if (names.empty()) {
    for (const RelationSpec& spec : input.specs) out.push_back(&spec);
    return out;
  }
  const std::set<std::string> wanted(names.begin(), names.end());
  for (const std::string& name : wanted) {
    const bool found = std::any_of(
        input.specs.begin(), input.specs.end(),
        [&](const RelationSpec& spec) { return spec.name == name; });
    if (!found) {
      std::string known;
      for (const RelationSpec& spec : input.specs) {
        known += (known.empty() ? "" : ", ") + spec.name;
      }
      throw Error(ErrorCode::kUnknownRelation, input.path + " --spec",
                  "relation \"" + name + "\" is not defined in the scene" +
                      (known.empty() ? std::string(" (it has no relations)")
                                     : " (relations: " + known + ")"));
    }
  }
  for (const RelationSpec& spec : input.specs) {
    if (wanted.count(spec.name)) out.push_back(&spec);
  }
  return out;
}

// The facts the scene's rules derive from the grounded facts `lines`.
void AppendDerivedFacts(const LoadedInput& input, rules::Program program,
                        Progress* progress, std::vector<ChangeLine>* lines) {
  progress->Phase("evaluating the rules");
  const std::set<std::string> read = rules::RelationsRead(program);
  rules::Evaluator evaluator(std::move(program));
  rules::AddInstances(input.world, evaluator);
  for (const ChangeLine& line : *lines) {
    if (read.count(line.rel)) evaluator.Apply(rules::ToBaseChange(line));
  }
  for (const rules::DerivedChange& d : evaluator.Commit()) {
    lines->push_back(rules::ToChangeLine(d, 0));
  }
}

// Whether some spec selects a class the rules give members to: its parties
// then come from the rules, in rounds (rules::SemanticMap).
bool SelectsDerivedClasses(const LoadedInput& input,
                           const rules::Program& program) {
  return std::any_of(input.specs.begin(), input.specs.end(),
                     [&](const RelationSpec& spec) {
                       return rules::HasDerivedMembers(
                                  program, spec.subject.class_name) ||
                              rules::HasDerivedMembers(
                                  program, spec.object.class_name);
                     });
}

// The specs' facts, one culled query per spec (no spec selects a derived
// class).
std::vector<ChangeLine> GroundByQueries(
    const LoadedInput& input, const std::vector<const RelationSpec*>& specs,
    Progress* progress) {
  std::vector<ChangeLine> lines;
  for (size_t i = 0; i < specs.size(); ++i) {
    progress->Phase("grounding " + specs[i]->name);
    progress->Count(i, specs.size());
    std::vector<ChangeLine> more = InitialChangeLines(input.world, {specs[i]});
    lines.insert(lines.end(), std::make_move_iterator(more.begin()),
                 std::make_move_iterator(more.end()));
  }
  return lines;
}

// The engine and the rules together; only the selected specs' lines, and
// the derived facts when every spec is selected.
std::vector<ChangeLine> GroundWithRules(
    LoadedInput& input, const std::vector<const RelationSpec*>& specs,
    bool all, Progress* progress) {
  progress->Phase("grounding with the rules");
  const rules::SemanticMap map(std::move(input.world), input.scene);
  std::set<std::string> wanted;
  for (const RelationSpec* spec : specs) wanted.insert(spec->name);
  std::vector<ChangeLine> lines;
  for (ChangeLine& l : map.InitialGrounding().changes) {
    if (wanted.count(l.rel) || (all && map.evaluator().program().IsDerived(l.rel))) {
      lines.push_back(std::move(l));
    }
  }
  return lines;
}

int RunGround(const GroundArgs& args) {
  Progress progress("ground");
  return RunReportingErrors("ground", args.file, &progress, [&] {
    LoadedInput input = LoadInput(args.file, args.input, &progress);
    const std::vector<const RelationSpec*> specs =
        SelectSpecs(input, args.specs);
    std::optional<rules::Program> program =
        rules::CompileSceneRules(input.scene);
    std::vector<ChangeLine> lines;
    if (program && SelectsDerivedClasses(input, *program)) {
      lines = GroundWithRules(input, specs, args.specs.empty(), &progress);
    } else {
      lines = GroundByQueries(input, specs, &progress);
      if (program && args.specs.empty()) {
        AppendDerivedFacts(input, std::move(*program), &progress, &lines);
      }
    }
    std::sort(lines.begin(), lines.end(), ChangeLineLess);
    progress.Clear();
    std::string out;
    for (const ChangeLine& line : lines) {
      out += FormatChangeLine(line);
      out += '\n';
      if (out.size() > (1u << 20)) {
        std::fwrite(out.data(), 1, out.size(), stdout);
        out.clear();
      }
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    FlushStdout("facts");
    return kExitOk;
  });
}

}  // namespace

std::vector<PairFact> GroundSpec(const World& world, const RelationSpec& spec) {
  // The culled one-shot query; tests/core/query_test.cpp checks that it
  // gives the same facts as GroundBruteForce.
  Query query;
  query.test = spec.test;
  query.params = spec.params;
  query.subject = spec.subject;
  query.object = spec.object;
  return RunQuery(world, query);
}

std::vector<ChangeLine> InitialChangeLines(
    const World& world, const std::vector<const RelationSpec*>& specs) {
  std::vector<ChangeLine> lines;
  for (const RelationSpec* spec : specs) {
    for (PairFact& fact : GroundSpec(world, *spec)) {
      ChangeLine line;
      line.seq = 0;
      line.op = '+';
      line.rel = spec->name;
      line.subject = PartyName(world, fact.subject);
      line.object = PartyName(world, fact.object);
      line.value = fact.value;
      line.label = std::move(fact.label);
      lines.push_back(std::move(line));
    }
  }
  std::sort(lines.begin(), lines.end(), ChangeLineLess);
  return lines;
}

void AddGroundCommand(CLI::App& app) {
  auto args = std::make_shared<GroundArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ground",
      "Print every fact of the scene's relation specs, and the facts its "
      "rules derive, as change-stream lines (seq 0, all +)");
  cmd->add_option("SCENE", args->file, "Scene file (or URDF)")->required();
  cmd->add_option("--spec", args->specs,
                  "Only this relation spec (repeatable; default: all specs "
                  "and the derived facts)")
      ->type_name("NAME");
  AddInputOptions(*cmd, &args->input);
  cmd->callback([args] {
    const int status = RunGround(*args);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps

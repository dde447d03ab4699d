// SPDX-License-Identifier: Apache-2.0
// `semap why`: loads the scene into a SemanticMap, applies the update
// stream, and prints SemanticMap::Why as an indented tree or, with --json,
// as one JSON object. Exit 0 when the fact holds, 1 when it does not, 2 for
// bad input (one line on stderr).
#include "apps/semap/why_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/semap/check_command.h"
#include "apps/semap/replay_command.h"
#include "core/common/error.h"
#include "core/scene/scene.h"
#include "rules/semantic_map.h"

namespace semap::apps {
namespace {

constexpr int kExitDoesNotHold = 1;

struct WhyArgs {
  std::vector<std::string> positional;  // SCENE [UPDATES] FACT
  bool json = false;
};

int RunWhy(const WhyArgs& args) {
  const std::string& scene_path = args.positional.front();
  const std::string& fact_text = args.positional.back();
  const rules::FactName fact = rules::ParseFactName(fact_text);
  rules::SemanticMap map(LoadScene(scene_path));
  if (args.positional.size() == 3) {
    const std::string& updates = args.positional[1];
    auto batches = ReadUpdateStream(updates);
    if (!batches) throw Error(batches.errors().front());
    for (const incremental::UpdateBatch& batch : *batches) {
      auto result = map.Apply(batch);
      if (!result) {
        const ErrorInfo& e = result.errors().front();
        throw Error(e.code, updates + ": " + e.location, e.message);
      }
    }
  }
  const rules::Explanation e = map.Why(fact);
  const std::string out = args.json ? e.ToJson() + "\n" : e.ToText();
  std::fwrite(out.data(), 1, out.size(), stdout);
  FlushStdout("explanation");
  return e.holds ? kExitOk : kExitDoesNotHold;
}

}  // namespace

void AddWhyCommand(CLI::App& app) {
  auto args = std::make_shared<WhyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "why",
      "Explain a fact (Office(room_4), in_room(mug_2, room_4)) after the "
      "updates: the rules and the spatial facts it rests on; exit 1 when it "
      "does not hold");
  cmd->add_option("SCENE [UPDATES] FACT", args->positional,
                  "Scene file, optional update stream (JSON Lines), the fact")
      ->required()
      ->expected(2, 3);
  cmd->add_flag("--json", args->json, "One JSON object instead of a tree");
  cmd->callback([args] {
    const int status = RunReportingErrors(
        "why", args->positional.front(), nullptr, [&] { return RunWhy(*args); });
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps

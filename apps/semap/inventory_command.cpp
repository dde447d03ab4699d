// SPDX-License-Identifier: Apache-2.0
// `semap inventory`: loads the scene, grounds it, applies the update stream
// (every batch must be accepted) and prints FRAME's subtree depth-first:
// a table of frame, depth, instance and class, or JSON lines. An unknown
// frame is bad input (exit 2, one line).
#include "apps/semap/inventory_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/semap/check_command.h"
#include "apps/semap/replay_command.h"
#include "core/common/error.h"
#include "core/query/inventory.h"
#include "core/query/query.h"

namespace semap::apps {
namespace {

struct InventoryArgs {
  std::string scene;
  std::string frame;
  std::string updates;
  bool json = false;
  bool links = false;
  InputOptions input;
};

std::string ClassOf(const World& world, const InventoryEntry& e) {
  if (!e.instance) return "";
  return world.model(world.instance(*e.instance).model()).class_name;
}

std::string JsonLine(const World& world, const InventoryEntry& e) {
  const FrameTree& tree = world.frame_tree();
  std::string line = "{\"frame\":" + JsonQuote(tree.name(e.frame)) +
                     ",\"depth\":" + std::to_string(e.depth);
  if (e.depth > 0) line += ",\"parent\":" + JsonQuote(tree.name(tree.parent(e.frame)));
  if (e.instance) {
    line += ",\"instance\":" + JsonQuote(world.instance(*e.instance).name()) +
            ",\"class\":" + JsonQuote(ClassOf(world, e));
  }
  if (e.is_link) line += ",\"link\":true";
  return line + "}\n";
}

std::string TextLine(const World& world, const InventoryEntry& e) {
  std::string line(static_cast<size_t>(2 * e.depth), ' ');
  line += world.frame_tree().name(e.frame);
  const std::string cls = ClassOf(world, e);
  if (e.is_link) {
    line += "  (link of " + world.instance(*e.instance).name() + ")";
  } else if (!cls.empty()) {
    line += "  " + cls;
  }
  return line + "\n";
}

int RunInventory(const InventoryArgs& args) {
  Progress progress("inventory");
  return RunReportingErrors("inventory", args.scene, &progress, [&] {
    rules::SemanticMap map =
        LoadAndApply(args.scene, args.updates, args.input, progress);
    const World& world = map.engine().world();
    const std::optional<FrameId> frame = world.frame_tree().Find(args.frame);
    if (!frame) {
      throw Error(ErrorCode::kUnknownFrame, "FRAME",
                  "no frame named \"" + args.frame + "\"");
    }
    std::string out;
    for (const InventoryEntry& e : Inventory(world, *frame, args.links)) {
      out += args.json ? JsonLine(world, e) : TextLine(world, e);
    }
    progress.Clear();
    std::fwrite(out.data(), 1, out.size(), stdout);
    FlushStdout("inventory");
    return kExitOk;
  });
}

}  // namespace

void AddInventoryCommand(CLI::App& app) {
  auto args = std::make_shared<InventoryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "inventory",
      "What a frame carries: its subtree in the frame tree, depth-first, "
      "after the grounding (bind) and an optional update stream");
  cmd->add_option("SCENE", args->scene, "Scene file")->required();
  cmd->add_option("FRAME", args->frame, "Frame or instance name")->required();
  cmd->add_option("UPDATES", args->updates,
                  "Update stream (JSON Lines) applied first");
  cmd->add_flag("--json", args->json, "JSON lines instead of a table");
  cmd->add_flag("--links", args->links, "List link frames too");
  AddInputOptions(*cmd, &args->input);
  cmd->callback([args] {
    const int status = RunInventory(*args);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps

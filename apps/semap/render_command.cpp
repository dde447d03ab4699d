// SPDX-License-Identifier: Apache-2.0
// `semap render`: loads the scene, applies the update stream when one is
// given (every batch must be accepted, as `semap export` requires), and
// writes the SVG floor plan of web/floor_plan.h. Nothing is written unless
// all of it succeeded; every failure is one line on stderr and exit 2.
#include "apps/semap/render_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/semap/check_command.h"
#include "apps/semap/replay_command.h"
#include "rules/semantic_map.h"
#include "web/floor_plan.h"

namespace semap::apps {
namespace {

struct RenderArgs {
  std::string scene;
  std::string updates;
  std::string svg;
  InputOptions input;
};

int RunRender(const RenderArgs& args) {
  Progress progress("render");
  return RunReportingErrors("render", args.scene, &progress, [&] {
    rules::SemanticMap map =
        LoadAndApply(args.scene, args.updates, args.input, progress);
    progress.Phase("drawing");
    const std::string svg =
        web::RenderSvg(web::MakeFloorPlan(map.engine().world()));
    progress.Clear();
    WriteOutputFile(svg, args.svg);
    return kExitOk;
  });
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw the floor plan (every footprint, coloured by class) as SVG, "
      "optionally after an update stream");
  cmd->add_option("SCENE", args->scene, "Scene file (or URDF)")->required();
  cmd->add_option("UPDATES", args->updates,
                  "Update stream (JSON Lines) applied before drawing");
  cmd->add_option("--svg", args->svg, "Output SVG file ('-': standard output)")
      ->type_name("FILE")
      ->required();
  AddInputOptions(*cmd, &args->input);
  cmd->callback([args] {
    const int status = RunRender(*args);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
